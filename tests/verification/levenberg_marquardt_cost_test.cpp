// Levenberg-Marquardt (the paper's static method) costs about as many iterations as Newton on
// stiff beams under large rotation, whatever the stiffness ratio EA L^2 / EI: the 45-degree bend
// (paper data), a cantilever rolled up into one full circle at two stiffness ratios, and the
// post-buckled elastica, for both rotation parameterisations. Before the exact Jacobian and the
// Newton-correction merit (docs/statics.md) the same runs took 3186 iterations (bend) and did
// not finish in 10 minutes (roll-up).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "verification/verification_helpers.hpp"

namespace flexdyn::verification {
namespace {

// Measured (docs/statics.md): LM needs 0.7 to 2.4 times Newton's iterations on these cases. A
// trust region that creeps along the curved valley of |r|^2 needs 10 to 1000 times as many.
constexpr double kIterationFactor = 3.0;
// `switching` solves for total Rodrigues vectors up to 120 degrees (|phi| up to 3.5, where
// C(phi) is far more curved than near 0) and for four Euler parameters with a normalisation
// equation beyond: measured 0.8 to 3.3 times Newton's iterations.
constexpr double kSwitchingIterationFactor = 4.0;

struct Case {
  std::string name;
  std::string yaml;  // with SOLVER and PARAMETERS placeholders
  std::string node;  // compared between the solvers
  double length;     // the model's size, for the position tolerance
};

std::string with(std::string yaml, const std::string& solver, const std::string& parameters) {
  yaml.replace(yaml.find("SOLVER"), 6, solver);
  yaml.replace(yaml.find("PARAMETERS"), 10, parameters);
  return yaml;
}

/// A cantilever along x, clamped at the root, a tip load; `steps` load steps with the default
/// max_iterations (100) and tolerance (1e-10).
std::string cantilever(double length, double ea, double ei, int elements, int steps,
                       const std::string& load) {
  std::ostringstream y;
  y << "analysis: {type: static, steps: " << steps << ", solver: SOLVER}\n"
    << "rotations: {parameters: PARAMETERS}\n"
    << "sections:\n  - {id: s, EA: " << num(ea) << ", GA2: " << num(ea) << ", GA3: " << num(ea)
    << ", GJ: " << num(ei) << ", EI2: " << num(ei) << ", EI3: " << num(ei) << "}\n"
    << "nodes:\n  - {id: root, position: [0, 0, 0]}\n"
    << "  - {id: tip, position: [" << num(length) << ", 0, 0]}\n"
    << "members:\n  - {id: m, section: s, from: root, to: tip, elements: " << elements << "}\n"
    << "supports:\n  - {node: root, fix: all}\n"
    << "loads:\n  - {node: tip, " << load << "}\n"
    << "output: {vtk: false}\n";
  return y.str();
}

std::vector<Case> cases() {
  std::vector<Case> out;
  BendCase bend;  // the paper's Example 1: 9 elements, its section, 6 load steps
  bend.elements = 9;
  bend.section = kPaperSection;
  bend.steps = 6;
  bend.solver = "SOLVER";
  bend.parameters = "PARAMETERS";
  out.push_back({"bend 9 elements, 6 steps", bend_yaml(bend), "tip", kBendRadius});
  // one full turn, M = 2 pi EI / L, 8 steps: EA L^2 / EI = 1e6 and 1e7
  const double turn = 2.0 * M_PI * 100.0 / 10.0;
  for (double ea : {1.0e6, 1.0e7})
    out.push_back({"roll-up EA L^2/EI " + num(ea * 100.0 / 100.0),
                   cantilever(10.0, ea, 100.0, 16, 8, "moment: [0, 0, " + num(turn) + "]"), "m/8",
                   10.0});
  // the elastica past buckling: P = 2 P_cr (P_cr = pi^2 EI / (4 L^2)), inclined by 0.01 rad
  const double p = 2.0 * M_PI * M_PI / 4.0;
  out.push_back(
      {"elastica P = 2 P_cr",
       cantilever(1.0, 1.0e6, 1.0, 32, 20,
                  "force: [" + num(-p * std::cos(0.01)) + ", " + num(p * std::sin(0.01)) + ", 0]"),
       "tip", 1.0});
  return out;
}

TEST(LevenbergMarquardtCost, IterationsComparableToNewtonsOnStiffBeams) {
  for (const Case& c : cases())
    for (const std::string parameters : {"rodrigues", "euler", "switching"}) {
      const StaticRun newton = solve_yaml(with(c.yaml, "newton", parameters), "newton.yaml");
      const StaticRun lm = solve_yaml(with(c.yaml, "levenberg-marquardt", parameters), "lm.yaml");
      ASSERT_TRUE(newton.report.ok) << c.name << ": " << newton.report.message;
      ASSERT_TRUE(lm.report.ok) << c.name << " " << parameters << ": " << lm.report.message;
      const double distance = (lm.position(c.node) - newton.position(c.node)).norm() / c.length;
      std::printf("  %-28s %-9s Newton %3d, LM %3d iterations (%d cuts); %s %.1e L apart\n",
                  c.name.c_str(), parameters.c_str(), newton.iterations(), lm.iterations(),
                  lm.report.cuts, c.node.c_str(), distance);
      const double factor =
          parameters == "switching" ? kSwitchingIterationFactor : kIterationFactor;
      EXPECT_LE(lm.iterations(), factor * newton.iterations()) << c.name << parameters;
      EXPECT_EQ(lm.report.cuts, 0) << c.name << " " << parameters;
      // both stop at a scaled residual of 1e-10: positions agree to ~1e-9 of the model's size
      EXPECT_LT(distance, 1e-7) << c.name << " " << parameters;
    }
}

// A run that cannot converge within max_iterations fails with the reason, within its budget:
// every attempt (the increment and its 12 halvings) stops after max_iterations.
TEST(LevenbergMarquardtCost, FailsWithinItsIterationBudgetWithTheReason) {
  BendCase bend;
  bend.elements = 9;
  bend.section = kPaperSection;
  bend.steps = 1;
  bend.solver = "levenberg-marquardt";
  bend.max_iterations = 2;
  const auto model = read_model(bend_yaml(bend), "bend45_lm_budget.yaml");
  ASSERT_TRUE(model);
  const system::Structure structure(*model);
  system::Poses poses = structure.initial_poses();
  const solvers::StaticReport report =
      solvers::solve_static(structure, solvers::static_settings(*model), poses, nullptr);
  EXPECT_FALSE(report.ok);
  EXPECT_NE(report.message.find("no convergence in 2 iterations"), std::string::npos)
      << report.message;
  EXPECT_LE(report.iterations, 2 * 13);
}

}  // namespace
}  // namespace flexdyn::verification
