// `integrator: auto` as a user meets it: the choice printed with its reason and recorded in
// summary.json (MODEL_FORMAT.md), the hint of a long explicit run, and the note on a prescribed
// motion that starts suddenly.

#include <gtest/gtest.h>

#include <algorithm>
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

/// A run of dir/`stem`.yaml that auto must do with the implicit integrator at adaptive steps,
/// without falling back to verner: the terminal's output and summary.json.
struct ImplicitRun {
  Outcome outcome;
  std::string summary;
};
ImplicitRun run_auto_implicit(const fs::path& dir, const std::string& stem) {
  ImplicitRun r{flexdyn("run " + stem + ".yaml", dir), ""};
  EXPECT_EQ(r.outcome.exit_code, 0) << r.outcome.err;
  EXPECT_NE(r.outcome.out.find("integrator auto: esdirk, adaptive steps: "), std::string::npos)
      << r.outcome.out;
  EXPECT_EQ(r.outcome.out.find("starting again with verner"), std::string::npos) << r.outcome.out;
  r.summary = read_text(dir / (stem + "_out") / "summary.json");
  EXPECT_NE(r.summary.find("\"integrator\": \"esdirk\""), std::string::npos) << r.summary;
  return r;
}

TEST(AutoIntegratorCli, StiffRodRunsImplicitAndSaysWhy) {
  const fs::path dir = fresh_directory("auto_cli_stiff");
  write_text(dir / "rod.yaml", steel_rod("auto", 0.1));
  const auto [o, summary] = run_auto_implicit(dir, "rod");
  EXPECT_NE(o.out.find("stiff"), std::string::npos) << o.out;
  EXPECT_NE(summary.find("\"integrator_reason\": \"stiff"), std::string::npos) << summary;
  // adaptive steps: the estimate is recorded, no fixed step
  EXPECT_NE(summary.find("\"estimated_step\": "), std::string::npos) << summary;
  EXPECT_EQ(summary.find("\"step\": "), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"newton_iterations\""), std::string::npos) << summary;
}

/// A soft rubber strip, pinned at one end, falling and whipping under gravity: its lowest mode
/// about the initial state (1.5 rad/s) says little about a motion of large rotations, and 70
/// fixed steps per period of it left the node positions 1.0e-2 (of the largest displacement)
/// from a converged run, beyond auto's promise of 1e-3 (docs/dynamics.md, "integrator: auto").
constexpr const char* kRubberStrip = R"(gravity: [0, 0, -9.81]
sections:
  - id: rubber
    material: {E: 5.0e6, nu: 0.49, rho: 1100}
    shape: {rectangle: {width: 0.04, height: 0.005}}
nodes:
  - {id: root, position: [0, 0, 0]}
  - {id: tip, position: [1.0, 0, 0]}
members:
  - {id: strip, section: rubber, from: root, to: tip, elements: 12, e2: [0, 1, 0]}
supports:
  - {node: root, fix: translations}
output: {every: 0.02, elements: none, vtk: false}
)";

/// The largest distance of a node position in `run` from the same row of `reference` (the same
/// output times and nodes), over the largest displacement of the reference.
double position_error(const Csv& reference, const Csv& run) {
  EXPECT_EQ(reference.rows.size(), run.rows.size());
  double largest = 0.0, distance = 0.0;
  for (std::size_t r = 0; r < std::min(reference.rows.size(), run.rows.size()); ++r) {
    double d2 = 0.0, u2 = 0.0;
    for (const char* c : {"x", "y", "z"})
      d2 += std::pow(run.value(r, c) - reference.value(r, c), 2);
    for (const char* c : {"ux", "uy", "uz"}) u2 += std::pow(reference.value(r, c), 2);
    distance = std::max(distance, std::sqrt(d2));
    largest = std::max(largest, std::sqrt(u2));
  }
  return distance / largest;
}

TEST(AutoIntegratorCli, StepsFollowAMotionTheInitialModesDoNotForesee) {
  const fs::path dir = fresh_directory("auto_cli_strip");
  write_text(
      dir / "auto.yaml",
      std::string("analysis: {type: dynamic, t_end: 2.0, integrator: auto}\n") + kRubberStrip);
  write_text(dir / "ref.yaml", std::string("analysis: {type: dynamic, t_end: 2.0, integrator: "
                                           "verner, rtol: 1.0e-10, atol: 1.0e-12}\n") +
                                   kRubberStrip);
  const Outcome o = flexdyn("run auto.yaml", dir);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_NE(o.out.find("integrator auto: esdirk"), std::string::npos) << o.out;
  const Outcome ref = flexdyn("run ref.yaml --quiet", dir);
  ASSERT_EQ(ref.exit_code, 0) << ref.err;
  const double error = position_error(read_csv(dir / "ref_out" / "nodes.csv"),
                                      read_csv(dir / "auto_out" / "nodes.csv"));
  EXPECT_LT(error, 1e-3);  // auto's promise; 5.2e-5 measured (2026-12-18)
}

/// An aluminium post of 8 elements whose foot is moved along x by `motion`, to t = 0.05.
std::string shaken_post(const std::string& motion) {
  return R"(analysis: {type: dynamic, t_end: 0.05, integrator: auto}
sections: [{id: post, material: {E: 7.0e10, nu: 0.33, rho: 2700},
            shape: {tube: {outer_radius: 0.015, inner_radius: 0.012}}}]
nodes: [{id: base, position: [0, 0, 0]},
        {id: top, position: [0, 0, 1.2], mass: 0.8, inertia: [1.0e-3, 1.0e-3, 1.0e-3]}]
members: [{id: post, section: post, from: base, to: top, elements: 8, e2: [0, 1, 0]}]
supports:
  - {node: base, fix: [uy, uz, rx, ry, rz]}
prescribed:
  - node: base
    displacement: {ux: ")" +
         motion + R"("}
output: {every: 0.01, vtk: false}
)";
}

TEST(AutoIntegratorCli, PrescribedMotionThatStartsSuddenlyIsNamed) {
  // A foot that starts at 0.5 m/s from rest sends waves that the implicit integrator damps: its
  // errors fell only as the step (2.1e-3 and 1.0e-3 at steps 4e-4 and 2e-4 over 1 s), 42 562
  // adaptive steps; started smoothly, 1 130 (docs/dynamics.md, "Prescribed motion").
  const fs::path dir = fresh_directory("auto_cli_sudden");
  write_text(dir / "sudden.yaml", shaken_post("0.02*sin(2*pi*4*t)"));
  write_text(dir / "smooth.yaml", shaken_post("0.02*sin(2*pi*4*t)^3"));
  const ImplicitRun sudden = run_auto_implicit(dir, "sudden");
  const ImplicitRun smooth = run_auto_implicit(dir, "smooth");
  EXPECT_NE(sudden.outcome.err.find("the prescribed motion of node 'base' starts at a velocity "
                                    "0.503 from the node's initial one (a sudden start)"),
            std::string::npos)
      << sudden.outcome.err;
  // the smooth start's rate at t = 0 is the central difference's round-off, 3e-8
  EXPECT_EQ(smooth.outcome.err.find("sudden start"), std::string::npos) << smooth.outcome.err;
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

/// examples/`example` with its analysis lines `from` replaced by `to`, written to dir/`name`.
void write_example_with(const fs::path& dir, const std::string& name, const std::string& example,
                        const std::string& from, const std::string& to) {
  std::string text = read_text(fs::path(FLEXDYN_SOURCE_DIR) / "examples" / example);
  ASSERT_NE(text.find(from), std::string::npos) << example;
  text.replace(text.find(from), from.size(), to);
  write_text(dir / name, text);
}

// A jointed model: auto's modal estimate takes the joints' equations as stiff springs, so the
// driven arm's lowest mode is the welded arm's (12.41 rad/s), not its free links' (about 50 times
// higher, the estimate of the model without joints before). The whole arm: 23.3 s with verner,
// 4.0 s with the free links' step, 1.7 s now (docs/dynamics.md, "integrator: auto").
TEST(AutoIntegratorCli, JointedArmRunsImplicitFromTheModesOfTheMechanism) {
  const fs::path dir = fresh_directory("auto_cli_joints");
  // to 0.3: the drives' time scale there (0.11) leaves the mode's step in charge
  write_example_with(dir, "arm.yaml", "robot_arm_two_link.yaml",
                     "  t_end: 3\n  integrator: esdirk\n  step: 1.0e-3\n",
                     "  t_end: 0.3\n  integrator: auto\n");
  const std::string out = run_auto_implicit(dir, "arm").outcome.out;
  const double omega = number_after(out, "per period of the lowest mode, ");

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
  EXPECT_NEAR(omega, welded_omega, 1e-3 * welded_omega) << out << "\n" << first;
}

// The flexible four-bar with auto's adaptive steps: near t = 1.38 a pivot of KLU's first
// factorization became zero, SUNDIALS' KLU solver refused the refactorization at every step
// size down to 1e-12, the implicit run failed, and auto started again with verner (24 s instead
// of 0.6 s). Newton's matrix is now factored afresh when the refactorization fails.
TEST(AutoIntegratorCli, JointedFourBarRunsImplicitThroughTheWholeCrankTurn) {
  const fs::path dir = fresh_directory("auto_cli_four_bar");
  write_example_with(dir, "four_bar.yaml", "four_bar_flexible.yaml",
                     "  integrator: esdirk\n  step: 1.0e-3\n", "  integrator: auto\n");
  const std::string summary = run_auto_implicit(dir, "four_bar").summary;
  EXPECT_NE(summary.find("\"t_reached\": 1.5"), std::string::npos) << summary;
}

TEST(AutoIntegratorCli, LongExplicitRunNamesTheFasterImplicitSetting) {
  const fs::path dir = fresh_directory("auto_cli_hint");
  // verner would need ~1.6e5 stable steps for 2 s: the hint is printed before the run; the
  // run itself is cut short by max_steps (exit 1) so that the test stays fast
  write_text(dir / "rod.yaml", steel_rod("verner, max_steps: 10", 2.0));
  const Outcome o = flexdyn("run rod.yaml", dir);
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.err.find("`integrator: esdirk` with `step: "), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("times faster; `integrator: auto` chooses esdirk"), std::string::npos)
      << o.err;
}

}  // namespace
}  // namespace flexdyn::verification
