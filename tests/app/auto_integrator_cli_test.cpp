// `integrator: auto` as a user meets it: the choice printed with its reason and recorded in
// summary.json (MODEL_FORMAT.md), and the hint of a long explicit run.

#include <gtest/gtest.h>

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

// A jointed model: the modal estimate does not take joints, so auto estimates the lowest mode on
// the model without them (its links free) and chooses esdirk, where it found no flexible mode and
// ran verner before (the whole robot arm: 23.3 s with verner, 4.0 s now, results within 2e-9).
TEST(AutoIntegratorCli, JointedArmRunsImplicitFromTheModesOfItsLinks) {
  const fs::path dir = fresh_directory("auto_cli_joints");
  std::string text = read_text(fs::path(FLEXDYN_SOURCE_DIR) / "examples/robot_arm_two_link.yaml");
  const std::string from = "  t_end: 3\n  integrator: esdirk\n  step: 1.0e-3\n";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "  t_end: 0.02\n  integrator: auto\n");
  write_text(dir / "arm.yaml", text);
  const Outcome o = flexdyn("run arm.yaml", dir);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_NE(o.out.find("integrator auto: esdirk, step "), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("per period of the lowest mode"), std::string::npos) << o.out;
  const std::string summary = read_text(dir / "arm_out" / "summary.json");
  EXPECT_NE(summary.find("\"integrator\": \"esdirk\""), std::string::npos) << summary;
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
