// Statics with joints (analytic, grade A), through the program and its result files: two closed
// forms that the solver-level tests (tests/solvers/joint_statics_test.cpp) check through the
// library, here on models written as YAML and run by `flexdyn run`.
//
// 1. A beam simply supported by revolute joints to the ground at both ends (axes normal to the
//    plane of bending), a small central load P. The mid-span deflection of the linear
//    Timoshenko beam is
//      w = P L^3 / (48 EI) + P L / (4 k G A)
//    (Timoshenko & Gere, Mechanics of Materials, the simply supported beam with a central load,
//    and its shear deflection; GA2 = GA3 = k G A in the model). Linear elements with one-point
//    integration converge at order 2: such an element of length l has the nodal stiffness of
//    the exact Timoshenko element with the shear flexibility 1 / (k G A) less l^2 / (12 EI)
//    (the residual bending flexibility of MacNeal, Computers & Structures 8 (1978) 175-183),
//    so each half span, a cantilever of length L/2 under P/2, deflects less by
//    (P/2) (L/2) l^2 / (12 EI): the error of n elements is -P L^3 / (48 EI) / n^2, the bending
//    part over n^2. Two meshes (n and 2n elements) give the observed order and, by Richardson
//    extrapolation, the mesh-independent deflection, which must be the closed form. The
//    joints' forces (joints.csv) are P/2 each by symmetry and statics, with no moment (pins).
//    The load is small enough that the axial force from the stretching of the pinned span
//    (second order in w) changes w by less than 1e-14 relative.
// 2. A hinge with a torsion spring k (revolute joint to the ground, `spring: {stiffness: k}`)
//    carrying a very stiff bar of length L, a dead load P at its tip normal to the bar at rest.
//    The moment balance about the hinge at the rotation theta is
//      k theta = P L cos(theta)
//    (statics of a rigid body, e.g. Meriam & Kraige, Engineering Mechanics: Statics, moment
//    equilibrium), solved here by Newton at every load factor; the joint's coordinate q, the
//    bar's direction, its force (-P on the bar) and its moment (the spring's -k theta about
//    the axis) come from joints.csv and nodes.csv at every load step.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

#include "joints_helpers.hpp"

namespace flexdyn::joints_verification {
namespace {

// ---------------------------------------------------------------------------------------------
// 1. The simply supported beam

constexpr double kSpan = 1.0, kEA = 1e6, kKGA = 1e5, kGJ = 1e3, kEI = 1e3, kLoad = 1e-4;
constexpr int kCoarse = 32, kFine = 64;

/// The beam along x on pins `left` (x = 0) and `right` (x = L), revolute joints to the ground
/// about z; the load -P along y at `mid` (x = L/2), between members `a` and `b` of n/2 elements
/// each. Section axes e2 = y: bending about E3 = z (EI3), shear along E2 = y (GA2).
std::string pinned_beam_yaml(int elements) {
  std::ostringstream y;
  y << "title: beam simply supported by revolute joints, central load, " << elements
    << " elements\n"
    << "analysis: {type: static, steps: 1, tolerance: 1.0e-12}\n"
    << "sections:\n"
    << "  - {id: s, EA: " << num(kEA) << ", GA2: " << num(kKGA) << ", GA3: " << num(kKGA)
    << ", GJ: " << num(kGJ) << ", EI2: " << num(kEI) << ", EI3: " << num(kEI) << "}\n"
    << "nodes:\n"
    << "  - {id: left, position: [0, 0, 0]}\n"
    << "  - {id: mid, position: [" << num(kSpan / 2) << ", 0, 0]}\n"
    << "  - {id: right, position: [" << num(kSpan) << ", 0, 0]}\n"
    << "members:\n"
    << "  - {id: a, section: s, from: left, to: mid, elements: " << elements / 2
    << ", e2: [0, 1, 0]}\n"
    << "  - {id: b, section: s, from: mid, to: right, elements: " << elements / 2
    << ", e2: [0, 1, 0]}\n"
    << "joints:\n"
    << "  - {id: left, type: revolute, nodes: [left, ground], axis: [0, 0, 1]}\n"
    << "  - {id: right, type: revolute, nodes: [right, ground], axis: [0, 0, 1]}\n"
    << "loads:\n"
    << "  - {node: mid, force: [0, " << num(-kLoad) << ", 0]}\n"
    << "output: {elements: none, vtk: false}\n";
  return y.str();
}

/// Timoshenko & Gere: bending and shear parts of the mid-span deflection.
double bending_deflection() {
  return kLoad * std::pow(kSpan, 3) / (48.0 * kEI);
}
double timoshenko_deflection() {
  return bending_deflection() + kLoad * kSpan / (4.0 * kKGA);
}

struct BeamRun {
  double deflection = std::nan("");  // -uy of `mid` at full load
  Vec3 force[2], moment[2];          // joints.csv, `left` and `right`, at full load
};

BeamRun run_beam(int elements) {
  const JointRun r =
      run_and_read(pinned_beam_yaml(elements), "joints_statics_beam_" + std::to_string(elements));
  BeamRun out;
  EXPECT_EQ(r.run.exit_code, 0) << r.run.stderr_text;
  if (r.run.exit_code != 0) return out;
  out.deflection = -r.nodes.values("uy", "mid").back();
  const char* joints[] = {"left", "right"};
  for (int j = 0; j < 2; ++j) {
    const auto at = [&](const char* c) { return r.joints.values(c, joints[j]).back(); };
    out.force[j] = Vec3(at("Fx"), at("Fy"), at("Fz"));
    out.moment[j] = Vec3(at("Mx"), at("My"), at("Mz"));
  }
  return out;
}

TEST(JointsStatics, PinnedBeamConvergesToTimoshenkoAndEachPinCarriesHalfTheLoad) {
  const BeamRun coarse = run_beam(kCoarse), fine = run_beam(kFine);
  const double w = timoshenko_deflection();
  const double e_coarse = coarse.deflection / w - 1.0, e_fine = fine.deflection / w - 1.0;
  const double order = std::log2(e_coarse / e_fine);
  const double extrapolated = fine.deflection + (fine.deflection - coarse.deflection) / 3.0;
  std::printf(
      "[measured] pinned beam, mid-span deflection: %d elements %.10e (%.2e), %d elements "
      "%.10e (%.2e), closed form %.10e (shear %.1f %%); observed order %.4f; extrapolated "
      "%.2e relative; pins Fy %.10e, %.10e (P/2 = %.10e), Fx %.1e\n",
      kCoarse, coarse.deflection, e_coarse, kFine, fine.deflection, e_fine, w,
      100.0 * (1.0 - bending_deflection() / w), order, extrapolated / w - 1.0, fine.force[0].y(),
      fine.force[1].y(), kLoad / 2, fine.force[0].x());
  // The discretisation error of the fine mesh is the bending part over n^2 (2.1e-4 of w at 64
  // elements): 1 / n^2 of the whole deflection bounds it, and sees a missing shear term (10.7 %
  // of w here) or a wrong stiffness.
  EXPECT_LT(std::abs(e_fine), 1.0 / (kFine * kFine));
  // The error is the bending part over n^2 exactly (linear elasticity, nodal values): what is
  // left is Newton's tolerance (1e-12) and the pins' axial force (1e-14), so the error matches
  // that prediction and the extrapolation is the closed form to within 1e-10 of w; the observed
  // order is 2 to within 1e-6 (its noise is that of the errors, 1e-12 of w, over the errors,
  // 2e-4 of w: 1e-8).
  constexpr double kLinearRoundOff = 1e-10, kOrderTolerance = 1e-6;
  for (const auto& [run, n] : {std::pair{&coarse, kCoarse}, std::pair{&fine, kFine}}) {
    const double predicted = -bending_deflection() / (n * n);
    EXPECT_NEAR((run->deflection - w) / w, predicted / w, kLinearRoundOff) << n;
  }
  EXPECT_NEAR(order, 2.0, kOrderTolerance);
  EXPECT_NEAR(extrapolated / w, 1.0, kLinearRoundOff);
  // Each pin carries P/2 upwards (statics and symmetry), the force of the joint on the beam;
  // no moment at a pin, and the axial forces balance. Newton stops at a scaled residual of
  // 1e-12: 1e-9 of P bounds the reactions' error.
  constexpr double kReactionTolerance = 1e-9;
  for (const BeamRun* run : {&coarse, &fine})
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(run->force[j].y() / kLoad, 0.5, kReactionTolerance) << j;
      EXPECT_LT(std::abs(run->force[j].z()) / kLoad, kReactionTolerance) << j;
      EXPECT_LT(run->moment[j].norm() / (kLoad * kSpan), kReactionTolerance) << j;
    }
  EXPECT_LT(std::abs(fine.force[0].x() + fine.force[1].x()) / kLoad, kReactionTolerance);
}

// ---------------------------------------------------------------------------------------------
// 2. The hinge with a torsion spring

constexpr double kSpring = 2.0, kTipLoad = 3.0, kBar = 1.0, kStiff = 1e12;
constexpr int kSteps = 4;

/// The bar along x from the hinge `hinge` at the origin (revolute joint to the ground about z,
/// torsion spring k) to `tip`, 4 elements of stiffness 1e12; the dead load +P along y at `tip`.
std::string spring_hinge_yaml() {
  std::ostringstream y;
  y << "title: stiff bar on a hinge with a torsion spring, dead tip load\n"
    << "analysis: {type: static, steps: " << kSteps << ", tolerance: 1.0e-12}\n"
    << "sections:\n"
    << "  - {id: stiff, EA: " << num(kStiff) << ", GA2: " << num(kStiff) << ", GA3: " << num(kStiff)
    << ", GJ: " << num(kStiff) << ", EI2: " << num(kStiff) << ", EI3: " << num(kStiff) << "}\n"
    << "nodes:\n"
    << "  - {id: root, position: [0, 0, 0]}\n"
    << "  - {id: tip, position: [" << num(kBar) << ", 0, 0]}\n"
    << "members:\n"
    << "  - {id: bar, section: stiff, from: root, to: tip, elements: 4}\n"
    << "joints:\n"
    << "  - {id: hinge, type: revolute, nodes: [root, ground], axis: [0, 0, 1], spring: "
       "{stiffness: "
    << num(kSpring) << "}}\n"
    << "loads:\n"
    << "  - {node: tip, force: [0, " << num(kTipLoad) << ", 0]}\n"
    << "output: {elements: none, vtk: false}\n";
  return y.str();
}

/// The root of k theta = f P L cos(theta) by Newton from theta = 0 (the left side grows, the
/// right falls on [0, pi/2]: one root, Newton converges monotonically after the first step).
double spring_angle(double factor) {
  const double m = factor * kTipLoad * kBar;
  double theta = 0.0;
  for (int it = 0; it < 50; ++it) {
    const double step = (kSpring * theta - m * std::cos(theta)) / (kSpring + m * std::sin(theta));
    theta -= step;
    if (std::abs(step) < 1e-16) break;
  }
  return theta;
}

TEST(JointsStatics, TorsionSpringHingeFollowsItsClosedFormAtEveryLoadStep) {
  const JointRun r = run_and_read(spring_hinge_yaml(), "joints_statics_spring_hinge");
  ASSERT_EQ(r.run.exit_code, 0) << r.run.stderr_text;
  const auto factors = r.joints.values("time", "hinge");
  const auto q = r.joints.values("q", "hinge");
  const auto x = r.nodes.values("x", "tip"), yy = r.nodes.values("y", "tip");
  const auto z = r.nodes.values("z", "tip");
  ASSERT_EQ(factors.size(), static_cast<std::size_t>(kSteps) + 1);
  ASSERT_EQ(x.size(), factors.size());
  double angle = 0.0, coordinate = 0.0, length = 0.0, force = 0.0, moment = 0.0;
  for (std::size_t k = 0; k < factors.size(); ++k) {
    const double f = factors[k], theta = spring_angle(f);
    const auto at = [&](const char* c) { return r.joints.values(c, "hinge")[k]; };
    const Vec3 expected_force(0.0, -f * kTipLoad, 0.0), expected_moment(0.0, 0.0, -kSpring * theta);
    angle = std::max(angle, std::abs(std::atan2(yy[k], x[k]) - theta));
    coordinate = std::max(coordinate, std::abs(q[k] - theta));
    length = std::max(length, std::abs(Vec3(x[k], yy[k], z[k]).norm() - kBar) / kBar);
    force = std::max(force, (Vec3(at("Fx"), at("Fy"), at("Fz")) - expected_force).norm());
    moment = std::max(moment, (Vec3(at("Mx"), at("My"), at("Mz")) - expected_moment).norm());
  }
  const double theta = spring_angle(1.0);
  std::printf(
      "[measured] spring hinge, %d load steps: at full load theta %.12f (closed form %.12f), q "
      "%.12f, Mz %.12f (-k theta %.12f); largest differences: tip angle %.1e rad, q %.1e rad, "
      "bar length %.1e L, force %.1e P, moment %.1e P L\n",
      kSteps, std::atan2(yy.back(), x.back()), theta, q.back(),
      r.joints.values("Mz", "hinge").back(), -kSpring * theta, angle, coordinate, length,
      force / kTipLoad, moment / (kTipLoad * kBar));
  // the load turns the bar far (about 52 degrees): a large rotation, not the linear limit
  EXPECT_GT(q.back(), 0.9);
  // The bar's flexibility turns its tip by P L^2 / (2 EI) ~ 1.5e-12 rad and Newton stops at a
  // scaled residual of 1e-12: 1e-9 rad bounds both with room and sees a spring of the wrong
  // stiffness or a load that follows the bar (k theta = P L: 1.5 rad instead of 0.915).
  constexpr double kAngleTolerance = 1e-9;
  EXPECT_LT(angle, kAngleTolerance);
  EXPECT_LT(coordinate, kAngleTolerance);
  // the bar keeps its length (EA = 1e12): the joint point stays at the hinge
  EXPECT_LT(length, kAngleTolerance);
  // the joint's force balances the load and its moment is the spring's, to the same accuracy
  constexpr double kReactionTolerance = 1e-8;
  EXPECT_LT(force / kTipLoad, kReactionTolerance);
  EXPECT_LT(moment / (kTipLoad * kBar), kReactionTolerance);
}

}  // namespace
}  // namespace flexdyn::joints_verification
