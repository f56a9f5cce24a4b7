// `integrator: auto` as a user meets it: the choice printed with its reason and recorded in
// summary.json (MODEL_FORMAT.md), and the hint of a long explicit run.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "app/cli_helpers.hpp"
#include "verification/verification_helpers.hpp"

namespace flexdyn::verification {
namespace {

namespace fs = std::filesystem;

/// The 1 m steel rod of radius 0.01 m under gravity, 8 elements, to `t_end` with `integrator`.
std::string steel_rod(const std::string& integrator, double t_end) {
  return "analysis: {type: dynamic, t_end: " + std::to_string(t_end) +
         ", integrator: " + integrator + R"(}
gravity: [0, 0, -9.81]
sections:
  - id: rod
    material: {E: 2.1e11, nu: 0.3, rho: 7850}
    shape: {circle: {radius: 0.01}}
nodes:
  - {id: root, position: [0, 0, 0]}
  - {id: tip, position: [1, 0, 0]}
members:
  - {id: m, from: root, to: tip, section: rod, elements: 8}
supports:
  - {node: root, fix: all}
output: {vtk: false}
)";
}

TEST(AutoIntegratorCli, StiffRodRunsImplicitAndSaysWhy) {
  const fs::path dir = fresh_directory("auto_cli_stiff");
  write_text(dir / "rod.yaml", steel_rod("auto", 0.1));
  const Outcome o = flexdyn("run rod.yaml", dir);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_NE(o.out.find("integrator auto: esdirk, step "), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("stiff"), std::string::npos) << o.out;
  const std::string summary = read_text(dir / "rod_out" / "summary.json");
  EXPECT_NE(summary.find("\"integrator\": \"esdirk\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"integrator_reason\": \"stiff"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"step\": "), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"newton_iterations\""), std::string::npos) << summary;
}

/// The robot arm of examples/robot_arm_two_link.yaml with its driven joints welded: the shoulder
/// clamped and the two elbow nodes one node. The drives hold both joints, so at t = 0 the
/// jointed arm's modes are this cantilever's.
constexpr const char* kWeldedArm = R"(analysis: {type: modal, modes: 2}
sections:
  - id: link1
    material: {E: 7.0e10, nu: 0.33, rho: 2700}
    shape: {rectangle: {width: 0.04, height: 0.005}}
  - id: link2
    material: {E: 7.0e10, nu: 0.33, rho: 2700}
    shape: {rectangle: {width: 0.04, height: 0.004}}
nodes:
  - {id: shoulder, position: [0, 0, 0]}
  - {id: elbow, position: [0.5, 0, 0], mass: 1.0, inertia: [1.0e-3, 1.0e-3, 1.0e-3]}
  - {id: tip, position: [0.9, 0, 0], mass: 0.5}
members:
  - {id: link1, section: link1, from: shoulder, to: elbow, elements: 5, e2: [0, 0, 1]}
  - {id: link2, section: link2, from: elbow, to: tip, elements: 4, e2: [0, 0, 1]}
supports:
  - {node: shoulder, fix: all}
output: {vtk: false}
)";

/// The number after `key` in `text`, or NaN.
double number_after(const std::string& text, const std::string& key) {
  const std::size_t at = text.find(key);
  if (at == std::string::npos) return std::nan("");
  return std::stod(text.substr(at + key.size()));
}

// A jointed model: auto's modal estimate takes the joints' equations as stiff springs, so the
// driven arm's lowest mode is the welded arm's (12.41 rad/s), not its free links' (about 50 times
// higher, the estimate of the model without joints before). The whole arm: 23.3 s with verner,
// 4.0 s with the free links' step, 1.7 s now (docs/dynamics.md, "integrator: auto").
TEST(AutoIntegratorCli, JointedArmRunsImplicitFromTheModesOfTheMechanism) {
  const fs::path dir = fresh_directory("auto_cli_joints");
  std::string text = read_text(fs::path(FLEXDYN_SOURCE_DIR) / "examples/robot_arm_two_link.yaml");
  const std::string from = "  t_end: 3\n  integrator: esdirk\n  step: 1.0e-3\n";
  ASSERT_NE(text.find(from), std::string::npos);
  // to 0.3: the drives' time scale there (0.11) leaves the mode's step in charge
  text.replace(text.find(from), from.size(), "  t_end: 0.3\n  integrator: auto\n");
  write_text(dir / "arm.yaml", text);
  const Outcome o = flexdyn("run arm.yaml", dir);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_NE(o.out.find("integrator auto: esdirk, step "), std::string::npos) << o.out;
  const double omega = number_after(o.out, "per period of the lowest mode, ");
  const std::string summary = read_text(dir / "arm_out" / "summary.json");
  EXPECT_NE(summary.find("\"integrator\": \"esdirk\""), std::string::npos) << summary;

  write_text(dir / "welded.yaml", kWeldedArm);
  const Outcome welded = flexdyn("run welded.yaml", dir);
  ASSERT_EQ(welded.exit_code, 0) << welded.err;
  const std::string modes = read_text(dir / "welded_out" / "modes.csv");
  // modes.csv: rate,mode,frequency,omega,damping_ratio; the first mode's row
  const std::size_t row = modes.find("\n0,1,");
  ASSERT_NE(row, std::string::npos) << modes;
  const std::string first = modes.substr(row + 1, modes.find('\n', row + 1) - row - 1);
  const double welded_omega = std::stod(first.substr(first.rfind(',', first.rfind(',') - 1) + 1));
  // the printed omega has four digits; the joints' springs are as stiff as the stiffest element,
  // which moves the mode by far less
  EXPECT_NEAR(omega, welded_omega, 1e-3 * welded_omega) << o.out << "\n" << first;
}

TEST(AutoIntegratorCli, LongExplicitRunNamesTheFasterImplicitSetting) {
  const fs::path dir = fresh_directory("auto_cli_hint");
  // verner would need ~1.6e5 stable steps for 2 s: the hint is printed before the run; the
  // run itself is cut short by max_steps (exit 1) so that the test stays fast
  write_text(dir / "rod.yaml", steel_rod("verner, max_steps: 10", 2.0));
  const Outcome o = flexdyn("run rod.yaml", dir);
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.err.find("`integrator: esdirk` with `step: "), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("times faster; `integrator: auto` chooses it"), std::string::npos) << o.err;
}

}  // namespace
}  // namespace flexdyn::verification
