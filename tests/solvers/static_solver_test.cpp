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
