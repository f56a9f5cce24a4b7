// A straight cantilever rolled up by an end moment: REFERENCE.md section 2 (grade A).
// M = 2 pi n EI / L bends it into n full circles: pure bending, curvature M / EI, no axial or
// shear force. With the relative kinematics a chord keeps its length l0 and the node frames
// turn by phi = M l0 / EI per element, so the nodes lie on the exact regular polygon of side l0
// (a circle of radius rho = l0 / (2 sin(phi / 2)) through the root), the tip is back at the root
// and its frame back at the identity. The case drives the rotation parameters through 180
// degrees and beyond, n times.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "verification/verification_helpers.hpp"

namespace flexdyn::verification {
namespace {

struct RollUp {
  int turns = 1;
  int elements = 10;
  double length = 1.0;
  double ei = 2.0;
  double moment = 0.0;  // 0: 2 pi turns EI / L
  // Axial and shear stiffness do not enter the exact answer (REFERENCE.md 2); they set the
  // stiffness ratio the solvers see: EA L^2 / EI = 5e3 by default.
  double ea = 1.0e4;
  int steps = 1;
  std::string solver = "newton";
  std::string parameters = "rodrigues";
  int max_iterations = 100;
  std::string tolerance = "1.0e-12";
};

double moment_of(const RollUp& c) {
  return c.moment != 0.0 ? c.moment : 2.0 * M_PI * c.turns * c.ei / c.length;
}

std::string roll_up_yaml(const RollUp& c) {
  std::ostringstream y;
  y << "title: roll-up, " << c.turns << " turns\n"
    << "analysis: {type: static, steps: " << c.steps << ", solver: " << c.solver
    << ", max_iterations: " << c.max_iterations << ", tolerance: " << c.tolerance << "}\n"
    << "rotations: {parameters: " << c.parameters << "}\n"
    << "sections:\n  - {id: s, EA: " << num(c.ea) << ", GA2: " << num(c.ea)
    << ", GA3: " << num(c.ea) << ", GJ: " << num(c.ei) << ", EI2: " << num(c.ei)
    << ", EI3: " << num(c.ei) << "}\n"
    << "nodes:\n  - {id: root, position: [0, 0, 0]}\n"
    << "  - {id: tip, position: [" << num(c.length) << ", 0, 0]}\n"
    << "members:\n  - {id: m, section: s, from: root, to: tip, elements: " << c.elements
    << "}\n"  // e2 defaults to global z: bending about section axis 2 (EI2)
    << "supports:\n  - {node: root, fix: all}\n"
    << "loads:\n  - {node: tip, moment: [0, 0, " << num(moment_of(c)) << "]}\n"
    << "output: {vtk: false}\n";
  return y.str();
}

/// Largest distance of a node from the exact polygon: node k at rho (sin k phi, 1 - cos k phi).
double polygon_error(const StaticRun& run, const RollUp& c) {
  const double l0 = c.length / c.elements;
  const double phi = moment_of(c) * l0 / c.ei;
  const double rho = l0 / (2.0 * std::sin(phi / 2.0));
  double worst = 0.0;
  for (int k = 0; k <= c.elements; ++k) {
    const std::string id = k == 0 ? "root" : k == c.elements ? "tip" : "m/" + std::to_string(k);
    const Vec3 exact(rho * std::sin(k * phi), rho * (1.0 - std::cos(k * phi)), 0.0);
    worst = std::max(worst, (run.position(id) - exact).norm());
  }
  return worst;
}

// With tolerance 1e-12 on the scaled residual, the end moment is in balance to 1e-12 of M, so
// the tip turns by less than 1e-12 x 2 pi n rad too much or too little (2e-11 for n = 3) and
// moves by as much times L; 1e-10 L (and 1e-10 in the rotation matrix) leaves a factor 5.
constexpr double kPositionTolerance = 1e-10;  // of L
constexpr double kRotationTolerance = 1e-10;

void expect_closed(const StaticRun& run, const RollUp& c, const std::string& what) {
  ASSERT_TRUE(run.report.ok) << what << ": " << run.report.message;
  const double tip = run.position("tip").norm() / c.length;
  const double frame = (run.rotation("tip") - Mat3::Identity()).norm();
  const double polygon = polygon_error(run, c) / c.length;
  std::printf("  %-34s tip %.1e L, |R - I| %.1e, polygon %.1e L; %d iterations, %d cuts, %.2f s\n",
              what.c_str(), tip, frame, polygon, run.iterations(), run.report.cuts, run.seconds);
  EXPECT_LT(tip, kPositionTolerance) << what;
  EXPECT_LT(frame, kRotationTolerance) << what;
  EXPECT_LT(polygon, kPositionTolerance) << what;
}

TEST(RollUp, NewtonClosesOneTwoAndThreeCirclesInOneLoadStep) {
  for (int turns : {1, 2, 3}) {
    RollUp c;
    c.turns = turns;
    c.elements = 10 * turns;
    expect_closed(solve_yaml(roll_up_yaml(c), "roll_up.yaml"), c,
                  "newton, " + std::to_string(turns) + " turns, 1 step");
  }
}

// Levenberg-Marquardt re-bases its rotation parameters after every load increment, so no node
// may turn by about 180 degrees within one increment: the tip turns 2 pi per turn, hence at
// least 3 increments per turn (with 2 the stepping cuts the first increment twice, to a quarter
// turn; measured in docs/verification.md). 4 steps per turn: the tip turns 90 degrees per
// increment.
constexpr int kLmStepsPerTurn = 4;

TEST(RollUp, LevenbergMarquardtClosesCirclesWithEachParameterKind) {
  // 1, 2 and 3 turns at the default stiffness ratio EA L^2 / EI = 5e3, with the default
  // max_iterations: its iteration count follows Newton's (docs/statics.md), whatever the ratio.
  for (const std::string parameters : {"rodrigues", "euler", "switching"})
    for (int turns : {1, 2, 3}) {
      RollUp c;
      c.turns = turns;
      c.elements = 10 * turns;
      c.steps = kLmStepsPerTurn * turns;
      c.solver = "levenberg-marquardt";
      c.parameters = parameters;
      expect_closed(solve_yaml(roll_up_yaml(c), "roll_up.yaml"), c,
                    "LM " + parameters + ", " + std::to_string(turns) + " turns");
    }
}

TEST(RollUp, LevenbergMarquardtClosesACircleOfAStiffBeam) {
  RollUp c;
  c.ea = 1.0e6;  // EA L^2 / EI = 5e5, a hundred times the default
  c.steps = 2 * kLmStepsPerTurn;
  c.solver = "levenberg-marquardt";
  expect_closed(solve_yaml(roll_up_yaml(c), "roll_up.yaml"), c, "LM rodrigues, 1 turn, stiff");
}

// `switching` with Levenberg-Marquardt: each node's unknowns are its total Rodrigues vector,
// switched to four Euler parameters beyond 120 degrees and back below 90 between increments.
// Through two turns every node past the first 120 degrees of turn switches, most of them
// several times; summary.json counts them.
TEST(RollUp, LevenbergMarquardtSwitchesParametersThroughTwoTurns) {
  RollUp c;
  c.turns = 2;
  c.elements = 20;
  c.steps = 2 * kLmStepsPerTurn;
  c.solver = "levenberg-marquardt";
  c.parameters = "switching";
  const StaticRun run = solve_yaml(roll_up_yaml(c), "roll_up_switching.yaml");
  expect_closed(run, c, "LM switching, 2 turns");
  // node k turns by 4 pi k / 20 in all: the 17 nodes beyond 120 degrees switch at least once,
  // and those that pass 270 degrees (k >= 8) switch back
  std::printf("  parameter switches %d\n", run.report.parameter_switches);
  EXPECT_GE(run.report.parameter_switches, 17 + 13);
}

// Simo & Vu-Quoc 1986 (REFERENCE.md 2): M = 8 pi, L = 1, EI = 2 (two full turns) with 5 linear
// elements in ONE load step, converged in 2 Newton iterations. Each element turns by 144
// degrees: the nodes lie on a regular pentagram. Default convergence tolerance (1e-10).
TEST(RollUp, SimoVuQuocTwoTurnsFiveElementsOneStep) {
  // They report 2 iterations; flexdyn's exact tangent should match it. Allow 4 for a different
  // stopping test (1e-10 on the scaled residual).
  constexpr int kMaxIterations = 4;
  // Newton stops at a scaled residual of 1e-10 after its last iteration: the moment error
  // 1e-10 M turns the tip by 1e-10 x 4 pi rad; 1e-8 L and 1e-8 leave room.
  constexpr double kTolerance = 1e-8;
  RollUp c;
  c.turns = 2;
  c.elements = 5;
  c.moment = 8.0 * M_PI;
  c.tolerance = "1.0e-10";
  const StaticRun run = solve_yaml(roll_up_yaml(c), "simo_vu_quoc.yaml");
  ASSERT_TRUE(run.report.ok) << run.report.message;
  std::printf("  Newton iterations %d (Simo & Vu-Quoc: 2); tip %.1e L; polygon %.1e L\n",
              run.iterations(), run.position("tip").norm(), polygon_error(run, c));
  EXPECT_LE(run.iterations(), kMaxIterations);
  EXPECT_EQ(run.report.cuts, 0);
  EXPECT_LT(run.position("tip").norm() / c.length, kTolerance);
  EXPECT_LT((run.rotation("tip") - Mat3::Identity()).norm(), kTolerance);
  EXPECT_LT(polygon_error(run, c) / c.length, kTolerance);
}

}  // namespace
}  // namespace flexdyn::verification
