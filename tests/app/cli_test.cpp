// The command line as a user meets it (MODEL_FORMAT.md, "Command line" and "Results"): the
// built program (FLEXDYN_BINARY) run on the paper's example and on broken and failing models,
// its exit codes, messages and result files. Every test works in a directory of its own.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>

#include "app/cli_helpers.hpp"
#include "verification/verification_helpers.hpp"

namespace flexdyn::verification {
namespace {

namespace fs = std::filesystem;

const std::string kExample = std::string(FLEXDYN_SOURCE_DIR) + "/examples/bend45.yaml";
const std::string kModels = std::string(FLEXDYN_SOURCE_DIR) + "/tests/verification/models/";

/// The distinct values of the `time` column, in file order.
std::vector<double> times_of(const Csv& csv) {
  std::vector<double> times;
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const double t = csv.value(i, "time");
    if (times.empty() || times.back() != t) times.push_back(t);
  }
  return times;
}

/// Rows per time value; every time must have the same count.
std::size_t rows_per_time(const Csv& csv) {
  std::map<double, std::size_t> count;
  for (std::size_t i = 0; i < csv.rows.size(); ++i) ++count[csv.value(i, "time")];
  std::set<std::size_t> sizes;
  for (const auto& [t, n] : count) sizes.insert(n);
  EXPECT_EQ(sizes.size(), 1u) << "rows per time differ";
  return sizes.empty() ? 0 : *sizes.begin();
}

// MODEL_FORMAT.md: the exact header rows.
const std::string kNodesHeader = "time,node,x,y,z,ux,uy,uz,vx,vy,vz,q0,q1,q2,q3,wx,wy,wz";
const std::string kElementsHeader =
    "time,element,gamma1,gamma2,gamma3,kappa1,kappa2,kappa3,N1,N2,N3,M1,M2,M3";
const std::string kReactionsHeader = "time,node,Fx,Fy,Fz,Mx,My,Mz";
const std::string kEnergyHeader = "time,kinetic,strain,external_work,total";

TEST(Cli, RunWritesEveryResultFileOfTheExample) {
  const fs::path dir = fresh_directory("cli_run_example");
  const Outcome o = flexdyn("run '" + kExample + "' --out results --quiet", dir);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_EQ(o.out, "") << "--quiet prints nothing";
  EXPECT_EQ(o.err, "") << "--quiet prints nothing but errors";
  const fs::path res = dir / "results";
  const Csv nodes = read_csv(res / "nodes.csv"), elements = read_csv(res / "elements.csv");
  const Csv reactions = read_csv(res / "reactions.csv"), energy = read_csv(res / "energy.csv");
  EXPECT_EQ(nodes.header, kNodesHeader);
  EXPECT_EQ(elements.header, kElementsHeader);
  EXPECT_EQ(reactions.header, kReactionsHeader);
  EXPECT_EQ(energy.header, kEnergyHeader);
  // steps: 6, so rows for the load factors 0, 1/6, ..., 1 (the factors k / 6 as doubles)
  for (const Csv* csv : {&nodes, &elements, &reactions, &energy}) {
    const std::vector<double> t = times_of(*csv);
    ASSERT_EQ(t.size(), 7u) << csv->header;
    for (int k = 0; k <= 6; ++k) EXPECT_NEAR(t[k], k / 6.0, 1e-15) << csv->header;
    EXPECT_EQ(t.back(), 1.0);
  }
  EXPECT_EQ(rows_per_time(nodes), 10u);
  EXPECT_EQ(rows_per_time(elements), 9u);
  EXPECT_EQ(rows_per_time(reactions), 1u);  // the clamped root
  EXPECT_EQ(rows_per_time(energy), 1u);
  const std::string summary = read_text(res / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"ok\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"nodes\": 10"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"elements\": 9"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"dofs\": 54"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"wall_seconds\""), std::string::npos) << summary;

  // Full double precision: the tip row at load factor 1 is the library's answer to the bit
  // (the same code; 17 significant digits round-trip a double exactly).
  const StaticRun library = solve(read_model(read_text(kExample), "bend45.yaml"));
  const Vec3 tip = library.position("tip");
  bool found = false;
  for (std::size_t i = 0; i < nodes.rows.size(); ++i)
    if (nodes.value(i, "time") == 1.0 && nodes.rows[i][nodes.column("node")] == "tip") {
      found = true;
      EXPECT_EQ(nodes.value(i, "x"), tip.x());
      EXPECT_EQ(nodes.value(i, "y"), tip.y());
      EXPECT_EQ(nodes.value(i, "z"), tip.z());
    }
  EXPECT_TRUE(found);
}

TEST(Cli, RunWithoutOutWritesBesideTheModel) {
  const fs::path dir = fresh_directory("cli_default_dir");
  fs::copy_file(kExample, dir / "bend.yaml");
  const Outcome o = flexdyn("run bend.yaml", dir);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_TRUE(fs::exists(dir / "bend_out" / "nodes.csv"));
  EXPECT_NE(o.out.find("tip"), std::string::npos) << "prints the loaded node:\n" << o.out;
}

TEST(Cli, CheckPrintsTheModelSummary) {
  // 9 chords of a 45-degree arc of radius 100, each subtending 5 degrees:
  // 9 x 2 R sin(2.5 deg) = 1800 sin(pi / 72).
  constexpr double kLengthTolerance = 1e-9;  // relative; the chords are exact to round-off
  const fs::path dir = fresh_directory("cli_check");
  const Outcome o = flexdyn("check '" + kExample + "'", dir);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  for (const char* line : {"nodes: 10\n", "elements: 9\n", "dofs: 54\n", "mass: 0\n"})
    EXPECT_NE(o.out.find(line), std::string::npos) << line << " in\n" << o.out;
  const auto at = o.out.find("length: ");
  ASSERT_NE(at, std::string::npos) << o.out;
  const double length = std::stod(o.out.substr(at + 8));
  EXPECT_NEAR(length / (1800.0 * std::sin(M_PI / 72)), 1.0, kLengthTolerance) << length;
  EXPECT_FALSE(fs::exists(dir / "bend45_out")) << "check solves nothing";
}

TEST(Cli, BrokenModelExitsTwoNamingFileLineAndKey) {
  const fs::path dir = fresh_directory("cli_broken");
  std::string text = read_text(kExample);
  const std::string good = "    elements: 9\n";
  const auto at = text.find(good);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, good.size(), "    elemnts: 9\n");  // a typo
  const int line = 1 + count_lines(text.substr(0, at));
  write_text(dir / "broken.yaml", text);
  const Outcome o = flexdyn("run broken.yaml --out results", dir);
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("broken.yaml:" + std::to_string(line) + ":"), std::string::npos)
      << "names the file and line " << line << ":\n"
      << o.err;
  EXPECT_NE(o.err.find("elemnts"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("elements"), std::string::npos) << "says what was expected:\n" << o.err;
  EXPECT_FALSE(fs::exists(dir / "results" / "nodes.csv")) << "nothing solved";
  EXPECT_EQ(flexdyn("check broken.yaml", dir).exit_code, 2);
}

/// `check` rejects what `run` would reject as bad input: a dynamic model with a free node
/// that has no mass cannot be integrated.
TEST(Cli, CheckRejectsAFreeNodeWithoutMassInDynamics) {
  const fs::path dir = fresh_directory("cli_check_massless");
  write_text(dir / "massless.yaml",
             "analysis: {type: dynamic, t_end: 1}\n"
             "nodes:\n  - {id: loose, position: [0, 0, 0]}\n");
  const Outcome o = flexdyn("check massless.yaml", dir);
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("node 'loose'"), std::string::npos) << o.err;
  EXPECT_EQ(flexdyn("run massless.yaml --out results --quiet", dir).exit_code, 2);
}

TEST(Cli, MissingModelFileExitsTwo) {
  const fs::path dir = fresh_directory("cli_missing");
  const Outcome o = flexdyn("run no_such_model.yaml", dir);
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("no_such_model.yaml"), std::string::npos) << o.err;
}

/// The failure contract (MODEL_FORMAT.md): exit 1, a one-line reason on stderr, the results up
/// to the failure kept, summary.json with "status": "failed".
void expect_failed_run(const Outcome& o, const fs::path& res) {
  EXPECT_EQ(o.exit_code, 1) << o.err;
  EXPECT_EQ(count_lines(o.err), 1) << "a one-line reason on stderr:\n" << o.err;
  EXPECT_NE(o.err.find("flexdyn: "), std::string::npos) << o.err;
  const std::string summary = read_text(res / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"failed\""), std::string::npos) << summary;
}

// A load beyond the limit point of a shallow arch (tests/verification/models/
// shallow_arch_limit.yaml): step 1 of 4 converges, step 2 cannot pass the limit point.
TEST(Cli, StaticFailureKeepsTheConvergedSteps) {
  const fs::path dir = fresh_directory("cli_static_failure");
  const Outcome o = flexdyn("run '" + kModels + "shallow_arch_limit.yaml' --out results", dir);
  expect_failed_run(o, dir / "results");
  EXPECT_NE(o.err.find("load step 2"), std::string::npos) << o.err;
  const std::vector<double> expected = {0.0, 0.25};
  for (const char* file : {"nodes.csv", "elements.csv", "reactions.csv", "energy.csv"})
    EXPECT_EQ(times_of(read_csv(dir / "results" / file)), expected) << file;
  const std::string summary = read_text(dir / "results" / "summary.json");
  EXPECT_NE(summary.find("\"steps\": 1"), std::string::npos) << "1 step converged:\n" << summary;
}

// One Newton iteration per increment against a thousand times the example's load: even the
// smallest increment (1/4096 of the first step) is far from linear, so the first step fails.
TEST(Cli, StaticFailureAtTheFirstStepKeepsTheUnloadedState) {
  const fs::path dir = fresh_directory("cli_static_failure_first");
  std::string text = read_text(kExample);
  for (auto [from, to] :
       {std::pair<std::string, std::string>{"  steps: 6\n", "  steps: 3\n  max_iterations: 1\n"},
        {"force: [0, 600, 0]", "force: [0, 6.0e5, 0]"}}) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  }
  write_text(dir / "hopeless.yaml", text);
  const Outcome o = flexdyn("run hopeless.yaml --out results", dir);
  expect_failed_run(o, dir / "results");
  EXPECT_EQ(times_of(read_csv(dir / "results" / "nodes.csv")), std::vector<double>{0.0});
}

// A dynamic run that fails: a load whose time function becomes infinite at t = 0.1. The outputs
// before it (every 0.02) are kept.
TEST(Cli, DynamicFailureKeepsTheOutputsBeforeIt) {
  const fs::path dir = fresh_directory("cli_dynamic_failure");
  write_text(dir / "blow_up.yaml",
             "analysis: {type: dynamic, t_end: 0.2}\n"
             "sections:\n"
             "  - {id: s, EA: 1.0e4, GA2: 1.0e4, GA3: 1.0e4, GJ: 1.0, EI2: 1.0, EI3: 1.0,\n"
             "     rhoA: 1.0, rhoJ: 0.01, rhoI2: 0.005, rhoI3: 0.005}\n"
             "nodes:\n"
             "  - {id: root, position: [0, 0, 0]}\n"
             "  - {id: tip, position: [1, 0, 0]}\n"
             "members:\n"
             "  - {id: m, section: s, from: root, to: tip, elements: 4}\n"
             "supports:\n"
             "  - {node: root, fix: all}\n"
             "loads:\n"
             "  - {node: tip, force: [0, 1, 0], scale: \"t < 0.1 ? t : 1/0\"}\n"
             "output: {vtk: false, every: 0.02}\n");
  const Outcome o = flexdyn("run blow_up.yaml --out results --quiet", dir);
  expect_failed_run(o, dir / "results");
  const std::vector<double> t = times_of(read_csv(dir / "results" / "nodes.csv"));
  ASSERT_GE(t.size(), 5u);  // 0, 0.02, ..., 0.08
  EXPECT_NEAR(t[4], 0.08, 1e-12);
  EXPECT_LE(t.back(), 0.1 + 1e-12);
}

// The step limit of the model (analysis: max_steps) stops a run that has not reached t_end:
// 5 fixed steps of 0.125 (exact in binary) reach t = 0.625, so the outputs 0, 0.25 and 0.5 are
// kept.
TEST(Cli, MaxStepsStopsADynamicRunAndKeepsTheOutputs) {
  const fs::path dir = fresh_directory("cli_max_steps");
  write_text(dir / "spin.yaml",
             "analysis: {type: dynamic, t_end: 1, step: 0.125, max_steps: 5}\n"
             "nodes:\n"
             "  - {id: body, position: [0, 0, 0], mass: 1, inertia: [1, 2, 3],\n"
             "     angular_velocity: [0.1, 1, 0.1]}\n"
             "output: {vtk: false, every: 0.25}\n");
  const Outcome o = flexdyn("run spin.yaml --out results --quiet", dir);
  expect_failed_run(o, dir / "results");
  EXPECT_NE(o.err.find("too many steps: the limit max_steps = 5 was reached at t = 0.625"),
            std::string::npos)
      << o.err;
  EXPECT_NE(o.err.find("raise max_steps in the analysis"), std::string::npos) << o.err;
  const std::vector<double> t = times_of(read_csv(dir / "results" / "nodes.csv"));
  ASSERT_EQ(t.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(t[k], 0.25 * k);
  const std::string summary = read_text(dir / "results" / "summary.json");
  EXPECT_NE(summary.find("max_steps = 5"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"steps\": 5"), std::string::npos) << summary;
}

TEST(Cli, VersionAndHelpExitZero) {
  const fs::path dir = fresh_directory("cli_version");
  const Outcome v = flexdyn("--version", dir);
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_NE(v.out.find("flexdyn"), std::string::npos) << v.out;
  const Outcome h = flexdyn("--help", dir);
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.out.find("run"), std::string::npos) << h.out;
  EXPECT_NE(h.out.find("check"), std::string::npos) << h.out;
}

TEST(Cli, BadUsageExitsTwo) {
  const fs::path dir = fresh_directory("cli_usage");
  EXPECT_EQ(flexdyn("--no-such-option", dir).exit_code, 2);
  EXPECT_EQ(flexdyn("run '" + kExample + "' --no-such-option", dir).exit_code, 2);
  EXPECT_EQ(flexdyn("", dir).exit_code, 2);                          // no subcommand
  EXPECT_EQ(flexdyn("run", dir).exit_code, 2);                       // no model
  EXPECT_EQ(flexdyn("solve '" + kExample + "'", dir).exit_code, 2);  // no such subcommand
}

}  // namespace
}  // namespace flexdyn::verification
