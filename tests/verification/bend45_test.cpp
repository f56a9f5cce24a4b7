// The 45-degree bend under an out-of-plane tip load (Bathe & Bolourchi 1979; the paper's
// Example 1): REFERENCE.md section 1. Mesh convergence toward the spectral result (grade B),
// the nine-element example against the published values (grade C), agreement of the two
// element kinematics, of Newton and Levenberg-Marquardt, of Rodrigues and Euler parameters, and
// invariance under a rotation of the whole problem.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "verification/verification_helpers.hpp"

namespace flexdyn::verification {
namespace {

/// REFERENCE.md 1, grade B: tip position at P = 600 from one high-order Legendre spectral
/// element (kynema-fmb docs, testing/curved), with the data of kSpectralSection.
const Vec3 kSpectralTip(15.5685, 47.0647, 53.5776);

/// REFERENCE.md 1: converged meshes of two-node elements land about 0.3 % of the tip
/// displacement away from the spectral value, so it is a check at the 1 % level; the mesh study
/// below carries the tight checks.
constexpr double kSpectralTolerance = 0.01;

/// One-point Gauss integration of a two-node element: O(h^2) error in the tip position.
constexpr double kOrderLow = 1.7, kOrderHigh = 2.3;

/// Roache's safety factor for a grid convergence index from three meshes with the observed
/// order: a Richardson error estimate times 1.25 bounds the true discretisation error.
constexpr double kGciSafetyFactor = 1.25;

/// |x - x_ref| / |x_ref - x_0|: a distance relative to the reference tip displacement.
double relative_to_displacement(const Vec3& x, const Vec3& reference) {
  return (x - reference).norm() / (reference - bend_tip0()).norm();
}

std::string show(const Vec3& v) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "(%.6f, %.6f, %.6f)", v.x(), v.y(), v.z());
  return buffer;
}

/// The tip at P = 600 for 8, 16, 32, 64, 128 elements (spectral data, REFERENCE frame).
std::vector<Vec3> mesh_study(const std::string& kinematics, const std::vector<int>& meshes) {
  std::vector<Vec3> tips;
  for (int n : meshes) {
    BendCase c;
    c.elements = n;
    c.kinematics = kinematics;
    const StaticRun run = solve_bend(c);
    tips.push_back(run.position("tip"));
    std::printf("  %-8s %3d elements: tip %s, %d iterations, %.2f s\n", kinematics.c_str(), n,
                show(tips.back()).c_str(), run.iterations(), run.seconds);
  }
  return tips;
}

// REFERENCE.md 1 (grade B for the limit, the order from the element's one-point rule).
TEST(Bend45, ConvergesAtSecondOrderTowardTheSpectralResult) {
  const std::vector<int> meshes = {8, 16, 32, 64, 128};
  const std::vector<Vec3> tip = mesh_study("relative", meshes);

  // observed order from every three successive meshes
  for (std::size_t k = 0; k + 2 < tip.size(); ++k) {
    const double p = observed_order(tip[k], tip[k + 1], tip[k + 2]);
    std::printf("  order from %d/%d/%d elements: %.4f\n", meshes[k], meshes[k + 1], meshes[k + 2],
                p);
    EXPECT_GE(p, kOrderLow) << meshes[k];
    EXPECT_LE(p, kOrderHigh) << meshes[k];
  }

  // The limit, extrapolated from the finest pair with the finest observed order.
  const double p_fine = observed_order(tip[2], tip[3], tip[4]);
  const Vec3 limit = richardson(tip[3], tip[4], p_fine);
  // The 64-element error estimated from the coarser meshes 16/32/64 alone must bound, with
  // the safety factor, its distance to that limit: the error really falls as predicted.
  const double p_coarse = observed_order(tip[1], tip[2], tip[3]);
  const double estimate_64 = richardson_error(tip[2], tip[3], p_coarse);
  const double distance_64 = (tip[3] - limit).norm();
  std::printf("  limit %s; 64 elements: distance %.3e, estimate %.3e\n", show(limit).c_str(),
              distance_64, estimate_64);
  EXPECT_LE(distance_64, kGciSafetyFactor * estimate_64);

  // Every mesh and the limit agree with the spectral element at the 1 % level.
  for (std::size_t k = 0; k < tip.size(); ++k)
    EXPECT_LT(relative_to_displacement(tip[k], kSpectralTip), kSpectralTolerance) << meshes[k];
  const double limit_error = relative_to_displacement(limit, kSpectralTip);
  std::printf("  limit vs spectral: %.3f %% of the tip displacement\n", 100 * limit_error);
  EXPECT_LT(limit_error, kSpectralTolerance);
}

// docs/statics.md: both kinematics converge to the same answer. Both are two-node, one-point
// elements, O(h^2) accurate, so their difference must fall like h^2 too.
TEST(Bend45, PaperAndRelativeKinematicsConvergeToTheSameLimit) {
  // Both differ from the limit by C h^2 with different C: their difference falls by 4 per
  // halving. A factor 3 (order 1.58) still rules out first-order or no convergence.
  constexpr double kMinimumReduction = 3.0;
  const std::vector<int> meshes = {8, 16, 32, 64};
  const std::vector<Vec3> relative = mesh_study("relative", meshes);
  const std::vector<Vec3> paper = mesh_study("paper", meshes);
  for (std::size_t k = 0; k + 1 < meshes.size(); ++k) {
    const double d_coarse = (relative[k] - paper[k]).norm();
    const double d_fine = (relative[k + 1] - paper[k + 1]).norm();
    std::printf("  |relative - paper|: %3d elements %.3e, %3d elements %.3e\n", meshes[k], d_coarse,
                meshes[k + 1], d_fine);
    EXPECT_GT(d_coarse / d_fine, kMinimumReduction) << meshes[k];
  }
  // The two extrapolated limits coincide to the size of the extrapolation error of either.
  const double p_rel = observed_order(relative[1], relative[2], relative[3]);
  const double p_pap = observed_order(paper[1], paper[2], paper[3]);
  const Vec3 limit_rel = richardson(relative[2], relative[3], p_rel);
  const Vec3 limit_pap = richardson(paper[2], paper[3], p_pap);
  const double bound = kGciSafetyFactor * (richardson_error(relative[2], relative[3], p_rel) +
                                           richardson_error(paper[2], paper[3], p_pap));
  std::printf("  limits: relative %s, paper %s (orders %.3f, %.3f)\n", show(limit_rel).c_str(),
              show(limit_pap).c_str(), p_rel, p_pap);
  EXPECT_LT((limit_rel - limit_pap).norm(), bound);
}

// REFERENCE.md 1, grade C: Simo & Vu-Quoc 1986 (8 linear elements) at P = 300 and 600, Bathe &
// Bolourchi 1979 at P = 600. The nine-element example is the paper's model (GA = G A with no
// shear factor, GJ = 7.03e5) in the paper's frame; the published values come from their own
// discretisations (Simo & Vu-Quoc: 8 elements; Bathe & Bolourchi: their beam elements) and are
// quoted to about 3 figures, so they are a check of the physics at the 1.5 % level, not of the
// discretisation (the mesh study above is).
constexpr double kPublishedTolerance = 0.015;

StaticRun run_example() {
  return solve(read_model(read_text(std::string(FLEXDYN_SOURCE_DIR) + "/examples/bend45.yaml"),
                          "examples/bend45.yaml"));
}

TEST(Bend45, NineElementExampleMatchesPublishedValues) {
  const StaticRun run = run_example();
  ASSERT_TRUE(run.report.ok);
  ASSERT_EQ(run.model->elements.size(), 9u);
  struct Published {
    double load;
    Vec3 tip;
    const char* source;
  };
  const Published published[] = {
      {300, {22.33, 58.84, 40.08}, "Simo & Vu-Quoc 1986"},
      {600, {15.79, 47.23, 53.37}, "Simo & Vu-Quoc 1986"},
      {600, {15.9, 47.2, 53.4}, "Bathe & Bolourchi 1979"},
  };
  for (const auto& p : published) {
    const Vec3 tip = paper_to_reference_frame(run.position_at(p.load / 600.0, "tip"));
    const double error = relative_to_displacement(tip, p.tip);
    std::printf("  P = %.0f: flexdyn %s, %s %s: %.2f %%\n", p.load, show(tip).c_str(), p.source,
                show(p.tip).c_str(), 100 * error);
    EXPECT_LT(error, kPublishedTolerance) << p.source << " at P = " << p.load;
  }
}

// Newton and Levenberg-Marquardt solve the same equations, and Rodrigues and Euler parameters
// describe the same rotations (MODEL_FORMAT.md: "both must give the same answer within solver
// tolerance"): the nine-element example (paper data), every node.
TEST(Bend45, NewtonAndLevenbergMarquardtAndBothParametersAgree) {
  // Every solver stops at a scaled residual of 1e-10 (of the 600 load); the bend's compliance
  // of about 0.1 length per unit load turns that into position errors near 1e-8 absolute
  // (1e-10 of R); 1e-7 R leaves room for the conditioning of the stiff axial mode.
  constexpr double kPositionTolerance = 1e-7 * kBendRadius;
  constexpr double kRotationTolerance = 1e-8;
  BendCase c;
  c.elements = 9;
  c.section = kPaperSection;
  c.steps = 6;
  const StaticRun newton = solve_bend(c);
  c.solver = "levenberg-marquardt";
  const StaticRun lm_rodrigues = solve_bend(c);
  c.parameters = "euler";
  const StaticRun lm_euler = solve_bend(c);
  std::printf(
      "  Newton: %d iterations, %.3f s; LM rodrigues: %d iterations, %.2f s, %d cuts; "
      "LM euler: %d iterations, %.2f s, %d cuts\n",
      newton.iterations(), newton.seconds, lm_rodrigues.iterations(), lm_rodrigues.seconds,
      lm_rodrigues.report.cuts, lm_euler.iterations(), lm_euler.seconds, lm_euler.report.cuts);
  ASSERT_TRUE(newton.report.ok && lm_rodrigues.report.ok && lm_euler.report.ok);
  for (std::size_t n = 0; n < newton.poses.x.size(); ++n) {
    EXPECT_LT((newton.poses.x[n] - lm_rodrigues.poses.x[n]).norm(), kPositionTolerance) << n;
    EXPECT_LT((lm_euler.poses.x[n] - lm_rodrigues.poses.x[n]).norm(), kPositionTolerance) << n;
    EXPECT_LT((newton.poses.r[n] - lm_rodrigues.poses.r[n]).norm(), kRotationTolerance) << n;
    EXPECT_LT((lm_euler.poses.r[n] - lm_rodrigues.poses.r[n]).norm(), kRotationTolerance) << n;
  }
}

// Objectivity of the whole model: the bend turned by a rotation Q (positions, arc centre, load
// and e2 turned) deflects into Q times the answer. The rotation from the initial to the current
// orientation of every node turns into Q (R R0^T) Q^T.
TEST(Bend45, TurnedModelGivesTheTurnedAnswer) {
  // Both solutions stop at a scaled residual of 1e-10, which moves the tip by about 1e-10 of
  // its distance from the origin; 1e-9 relative leaves a factor 10 for conditioning.
  constexpr double kRelativeTolerance = 1e-9;
  const Mat3 q = Eigen::AngleAxisd(2.1, Vec3(1, -2, 3).normalized()).toRotationMatrix();
  for (const std::string kinematics : {"relative", "paper"}) {
    BendCase c;
    c.elements = 9;
    c.kinematics = kinematics;
    const StaticRun plain = solve_bend(c);
    c.rotation = q;
    const StaticRun turned = solve_bend(c);
    ASSERT_TRUE(plain.report.ok && turned.report.ok);
    const Vec3 expected = q * plain.position("tip");
    const double error = (turned.position("tip") - expected).norm() / expected.norm();
    std::printf("  %s: |x_turned - Q x| / |x| = %.2e\n", kinematics.c_str(), error);
    EXPECT_LT(error, kRelativeTolerance) << kinematics;
    for (const auto& id : {"tip", "bend/4"}) {
      const int n = plain.node(id);
      const Mat3 turn_plain = plain.poses.r[n] * plain.model->nodes[n].orientation.transpose();
      const Mat3 turn_turned = turned.poses.r[n] * turned.model->nodes[n].orientation.transpose();
      EXPECT_LT((turn_turned - q * turn_plain * q.transpose()).norm(), kRelativeTolerance)
          << kinematics << " node " << id;
    }
  }
}

}  // namespace
}  // namespace flexdyn::verification
