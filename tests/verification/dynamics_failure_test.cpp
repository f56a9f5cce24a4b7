// Failure paths of a dynamic run through the program (MODEL_FORMAT.md, exit codes):
// - models_dynamic/fails_non_finite.yaml: the tip load turns NaN at t = 0.5. Exit 1, a one-line
//   reason on stderr, summary.json "status": "failed", and the rows of every output time before
//   the failure already on disk (written and flushed as computed);
// - models_dynamic/fails_massless_node.yaml: a free node without mass makes the equations of
//   motion singular. Exit 2, a message naming the file and the node.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "dynamics_helpers.hpp"

namespace flexdyn::dynamics_verification {
namespace {

TEST(DynamicsFailure, NonFiniteStateExitsOneAndKeepsTheRowsBefore) {
  const ProgramRun run = run_program(dynamic_model_path("fails_non_finite.yaml"), "non_finite");
  EXPECT_EQ(run.exit_code, 1) << run.stderr_text;
  // one line on stderr (--quiet leaves only the error), naming the cause and the time
  EXPECT_EQ(std::count(run.stderr_text.begin(), run.stderr_text.end(), '\n'), 1) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("non-finite"), std::string::npos) << run.stderr_text;
  const std::string summary = read_text(run.out / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"failed\""), std::string::npos) << summary;
  // every output time 0, 0.01, ..., 0.49 before the failure at t = 0.5 is on disk, in each file
  constexpr double kEvery = 0.01, kFailure = 0.5;
  const long expected_rows = std::lround(kFailure / kEvery);  // t = 0 ... 0.49
  const Table energy = read_table(run.out / "energy.csv");
  const Table nodes = read_table(run.out / "nodes.csv");
  const auto t = energy.values("time");
  ASSERT_EQ(static_cast<long>(t.size()), expected_rows)
      << "last t = " << (t.empty() ? -1 : t.back());
  EXPECT_NEAR(t.back(), kFailure - kEvery, 1e-12);
  EXPECT_EQ(nodes.values("time", "tip").size(), t.size());
  // and those rows are finite: the NaN never reached the output
  for (const auto& row : nodes.rows)
    for (double v : row) EXPECT_TRUE(std::isfinite(v));
  std::printf("[measured] non-finite load: exit %d, %zu rows kept, stderr: %s", run.exit_code,
              t.size(), run.stderr_text.c_str());
}

TEST(DynamicsFailure, FreeNodeWithoutMassExitsTwoNamingTheNode) {
  const auto model = dynamic_model_path("fails_massless_node.yaml");
  const ProgramRun run = run_program(model, "massless");
  EXPECT_EQ(run.exit_code, 2) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("fails_massless_node.yaml"), std::string::npos) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("node 'loose'"), std::string::npos) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("mass"), std::string::npos) << run.stderr_text;
  // nothing solved: no result rows
  const Table energy = read_table(run.out / "energy.csv");
  EXPECT_TRUE(energy.rows.empty());
  std::printf("[measured] massless node: exit %d, stderr: %s", run.exit_code,
              run.stderr_text.c_str());
}

}  // namespace
}  // namespace flexdyn::dynamics_verification
