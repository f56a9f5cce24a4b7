#include "flexdyn/solvers/static_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "flexdyn/rotations/so3.hpp"
#include "support/model_builders.hpp"

namespace flexdyn::solvers {
namespace {

using testing::section_of;
using testing::straight_cantilever;
using testing::tip_load;

StaticSettings newton(int steps) {
  StaticSettings s;
  s.steps = steps;
  return s;
}

system::Poses solve(const model::Model& m, const StaticSettings& s, StaticReport* out = nullptr) {
  const system::Structure structure(m);
  system::Poses poses = structure.initial_poses();
  const StaticReport report = solve_static(structure, s, poses, nullptr);
  EXPECT_TRUE(report.ok) << report.message;
  if (out != nullptr) *out = report;
  return poses;
}

/// End moment M = 2 pi n EI / L rolls a cantilever into n full circles (REFERENCE.md 2, grade A):
/// pure bending, so with the relative kinematics the nodes lie on the exact circle and the
/// tip returns to the root.
TEST(StaticRollUp, OneAndTwoFullCircles) {
  const double ei = 2.0, length = 1.0;
  for (int turns : {1, 2}) {
    model::Model m = straight_cantilever(10 * turns, length, section_of(1e4, 1e4, 1e2, ei));
    const double moment = 2.0 * M_PI * turns * ei / length;
    m.loads.push_back(tip_load(10 * turns, {0, 0, 0}, {0, 0, moment}));
    const system::Poses p = solve(m, newton(4 * turns));
    const auto& tip = p.x.back();
    EXPECT_LT(tip.norm(), 1e-10) << turns << " turns: tip at " << tip.transpose();
    // tip rotation n * 2 pi about z: the frame is back to the identity
    EXPECT_LT((p.r.back() - model::Mat3::Identity()).norm(), 1e-10);
    // Pure bending with gamma = 0: every chord keeps its length l0 and turns by the same
    // angle, so the nodes lie on the regular polygon of side l0 with 10 sides per turn;
    // node 5 is diametrically opposite the root at 2 rho = l0 / sin(pi / 10), along y.
    const double l0 = length / (10 * turns);
    EXPECT_NEAR(p.x[5].y(), l0 / std::sin(M_PI / 10), 1e-12);
    EXPECT_NEAR(p.x[5].x(), 0.0, 1e-12);
  }
}

}  // namespace
}  // namespace flexdyn::solvers

namespace flexdyn::solvers {
namespace {

/// Newton and Levenberg-Marquardt solve the same equations: a cantilever under a combined tip
/// force and moment out of its plane (large 3D deflection), in 4 steps, agree to the tolerance.
TEST(StaticSolvers, NewtonAndLevenbergMarquardtAgree) {
  model::Model m = testing::straight_cantilever(8, 10.0, testing::section_of(1e6, 5e5, 1e3, 1e3));
  m.loads.push_back(testing::tip_load(8, {0, 20.0, 10.0}, {5.0, 0, 0}));
  for (auto kind : {model::RotationParameters::kRodrigues, model::RotationParameters::kEuler}) {
    StaticSettings s;
    s.steps = 8;
    s.tolerance = 1e-10;
    const system::Poses pn = solve(m, s);
    s.solver = model::StaticSolver::kLevenbergMarquardt;
    s.parameters = kind;
    StaticReport lm_report;
    const system::Poses pl = solve(m, s, &lm_report);
    ASSERT_TRUE(lm_report.ok) << lm_report.message;
    EXPECT_GT((pn.x.back() - m.nodes.back().position).norm(), 3.0);  // a large deflection
    for (std::size_t n = 0; n < pn.x.size(); ++n) {
      // residual 1e-10 of the load, stiffness ratio: positions agree to ~1e-8 of the length
      EXPECT_LT((pn.x[n] - pl.x[n]).norm(), 1e-7) << "node " << n;
      EXPECT_LT((pn.r[n] - pl.r[n]).norm(), 1e-8) << "node " << n;
    }
  }
}

/// Newton converges quadratically with the exact tangent: in the last iterations of a load step
/// the residual falls like r_{k+1} ~ C r_k^2.
TEST(StaticSolvers, NewtonConvergesQuadratically) {
  // a soft axis (EA = 1e4) keeps the round-off floor of the residual near 1e-14 relative
  model::Model m = testing::straight_cantilever(10, 10.0, testing::section_of(1e4, 5e3, 1e3, 1e3));
  m.loads.push_back(testing::tip_load(10, {0, 8.0, 4.0}, {0, 0, 0}));
  const system::Structure structure(m);
  system::Poses poses = structure.initial_poses();
  StaticSettings s;
  s.tolerance = 1e-15;  // below round-off: iterate until the correction is at round-off
  const IncrementReport inc = newton_solve(structure, 1.0, s, poses);
  ASSERT_TRUE(inc.converged) << inc.reason;
  const auto& r = inc.residuals;
  ASSERT_GE(r.size(), 4u);
  // Quadratic convergence: rho_{k+1} <= C rho_k^2 with rho = r / r_0 and C of order one. A
  // linearly converging method (rate q) would give rho_{k+1} = q rho_k, far above C rho_k^2
  // once rho_k < 1e-3. Pairs whose second residual is at round-off (1e-12) are skipped.
  constexpr double kQuadraticConstant = 100.0;
  int checked = 0;
  for (std::size_t k = 0; k + 1 < r.size(); ++k) {
    const double rho = r[k] / r[0], rho_next = r[k + 1] / r[0];
    if (rho < 1e-3 && rho_next > 1e-12) {
      EXPECT_LT(rho_next, kQuadraticConstant * rho * rho) << "iteration " << k;
      ++checked;
    }
  }
  EXPECT_LE(inc.iterations, 10);
  EXPECT_GE(checked, 1);
}

}  // namespace
}  // namespace flexdyn::solvers

namespace flexdyn::solvers {
namespace {

/// The paper's kinematics cannot pass 180 degrees of nodal rotation (total Rodrigues vectors):
/// a roll-up to one full circle must fail and say why, not return a wrong shape.
TEST(StaticSolvers, PaperKinematicsStopsAtItsRotationLimit) {
  model::Model m = testing::straight_cantilever(10, 1.0, testing::section_of(1e4, 1e4, 1e2, 2.0));
  m.kinematics = model::Kinematics::kPaper;
  m.loads.push_back(testing::tip_load(10, {0, 0, 0}, {0, 0, 2.0 * M_PI * 2.0}));
  const system::Structure structure(m);
  system::Poses poses = structure.initial_poses();
  StaticSettings s;
  s.steps = 4;
  const StaticReport report = solve_static(structure, s, poses, nullptr);
  EXPECT_FALSE(report.ok);
  EXPECT_NE(report.message.find("limited to 170 degrees"), std::string::npos) << report.message;
  EXPECT_GE(report.converged_steps, 1);  // a quarter turn is within the limit
}

}  // namespace
}  // namespace flexdyn::solvers
