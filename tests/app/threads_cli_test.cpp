// `flexdyn run MODEL --threads N` and FLEXDYN_THREADS (README, "Command line"): dynamic runs,
// explicit and implicit, of a model large enough for every element and node loop to run in
// parallel write the same bytes into every result file on 1 and on 2 threads (summary.json up to
// its wall time); bad thread counts are bad input (exit 2) with a message saying what is expected.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "app/cli_helpers.hpp"

namespace flexdyn::verification {
namespace {

/// A steel rod of 2000 elements with a 400-element branch at its middle node (three elements
/// meet there), clamped at the root, under gravity and a tip force: 2401 nodes.
std::string branched_rod(const std::string& analysis) {
  return "title: branched steel rod\n"
         "analysis: " +
         analysis +
         "\n"
         "gravity: [0, 0, -9.81]\n"
         "sections:\n"
         "  - id: rod\n"
         "    material: {E: 2.1e11, nu: 0.3, rho: 7850}\n"
         "    shape: {circle: {radius: 0.01}}\n"
         "nodes:\n"
         "  - {id: root, position: [0, 0, 0]}\n"
         "  - {id: mid, position: [1, 0, 0]}\n"
         "  - {id: tip, position: [2, 0, 0]}\n"
         "  - {id: side, position: [1, 0.4, 0]}\n"
         "members:\n"
         "  - {id: a, section: rod, from: root, to: mid, elements: 1000}\n"
         "  - {id: b, section: rod, from: mid, to: tip, elements: 1000}\n"
         "  - {id: c, section: rod, from: mid, to: side, elements: 400}\n"
         "supports:\n"
         "  - {node: root, fix: all}\n"
         "loads:\n"
         "  - {node: tip, force: [0, 1000, -2000]}\n";
}

class ThreadsCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("flexdyn_threads_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  void write_model(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
  }

  /// Runs `model` with --threads 1 and 2 and expects byte-identical result files.
  void expect_same_files_on_one_and_two_threads(const std::string& model) const {
    for (const char* threads : {"1", "2"}) {
      const Outcome o =
          flexdyn("run " + model + " --quiet --threads " + threads + " --out out" + threads, dir_);
      ASSERT_EQ(o.exit_code, 0) << o.err;
    }
    std::vector<std::string> names;  // the ParaView files in their folder too
    for (const auto& entry : std::filesystem::recursive_directory_iterator(dir_ / "out1"))
      if (entry.is_regular_file())
        names.push_back(std::filesystem::relative(entry.path(), dir_ / "out1").string());
    EXPECT_GE(names.size(), 5u);  // nodes, elements, reactions, energy, summary.json at least
    for (const std::string& name : names) {
      SCOPED_TRACE(name);
      std::string one = read_text(dir_ / "out1" / name);
      std::string two = read_text(dir_ / "out2" / name);
      ASSERT_TRUE(std::filesystem::exists(dir_ / "out2" / name));
      if (name == "summary.json") {
        const std::regex wall("\"wall_seconds\": [^\\n]*");
        EXPECT_TRUE(std::regex_search(one, wall));
        one = std::regex_replace(one, wall, "");
        two = std::regex_replace(two, wall, "");
        EXPECT_NE(one.find("\"status\": \"ok\""), std::string::npos) << one;
      }
      EXPECT_GT(one.size(), 0u);
      EXPECT_TRUE(one == two) << "differs between 1 and 2 threads";
    }
  }

  std::filesystem::path dir_;
};

TEST_F(ThreadsCli, ExplicitRunWritesTheSameFilesOnOneAndTwoThreads) {
  write_model("rod.yaml", branched_rod("{type: dynamic, t_end: 2.0e-6}") +
                              "output: {every: 5.0e-7, vtk: true}\n");
  expect_same_files_on_one_and_two_threads("rod.yaml");
  EXPECT_TRUE(std::filesystem::exists(dir_ / "out2" / "results.pvd"));
}

TEST_F(ThreadsCli, ImplicitRunWritesTheSameFilesOnOneAndTwoThreads) {
  write_model("rod.yaml",
              branched_rod("{type: dynamic, t_end: 3.0e-4, integrator: esdirk, step: 1.0e-4}") +
                  "output: {every: 1.0e-4, vtk: false}\n");
  expect_same_files_on_one_and_two_threads("rod.yaml");
}

TEST_F(ThreadsCli, StaticRunWritesTheSameFilesOnOneAndTwoThreads) {
  write_model("rod.yaml", branched_rod("{type: static, steps: 2}") + "output: {vtk: false}\n");
  expect_same_files_on_one_and_two_threads("rod.yaml");
}

const std::string kBend = std::string(FLEXDYN_SOURCE_DIR) + "/examples/bend45.yaml";

TEST_F(ThreadsCli, BadThreadCountsAreBadInput) {
  for (const char* bad : {"0", "-1", "1.5", "two"}) {
    SCOPED_TRACE(bad);
    for (const char* command : {"run", "check"}) {
      const std::string out = std::string(command) == "run" ? " --out out" : "";
      const Outcome o =
          flexdyn(std::string(command) + " '" + kBend + "'" + out + " --threads=" + bad, dir_);
      EXPECT_EQ(o.exit_code, 2);
      EXPECT_NE(o.err.find("--threads '" + std::string(bad) + "' is not a thread count"),
                std::string::npos)
          << o.err;
      EXPECT_NE(o.err.find("expected a positive integer"), std::string::npos) << o.err;
    }
  }
  EXPECT_FALSE(std::filesystem::exists(dir_ / "out"));  // nothing was solved
}

/// Sets an environment variable of this process (and so of the runs it starts) while it lives.
class ScopedEnvironment {
 public:
  ScopedEnvironment(const char* name, const char* value) : name_(name) { ::setenv(name, value, 1); }
  ~ScopedEnvironment() { ::unsetenv(name_); }
  ScopedEnvironment(const ScopedEnvironment&) = delete;
  ScopedEnvironment& operator=(const ScopedEnvironment&) = delete;

 private:
  const char* name_;
};

TEST_F(ThreadsCli, ABadEnvironmentVariableIsBadInputUnlessTheOptionIsGiven) {
  for (const char* bad : {"0", "-3", "2.5", "many"}) {
    SCOPED_TRACE(bad);
    const ScopedEnvironment env("FLEXDYN_THREADS", bad);
    const Outcome o = flexdyn("run '" + kBend + "' --quiet --out out", dir_);
    EXPECT_EQ(o.exit_code, 2);
    EXPECT_NE(o.err.find("FLEXDYN_THREADS '" + std::string(bad) + "' is not a thread count"),
              std::string::npos)
        << o.err;
    EXPECT_FALSE(std::filesystem::exists(dir_ / "out"));
    const Outcome given = flexdyn("run '" + kBend + "' --quiet --threads 1 --out given", dir_);
    EXPECT_EQ(given.exit_code, 0) << given.err;
  }
  const ScopedEnvironment env("FLEXDYN_THREADS", "2");
  EXPECT_EQ(flexdyn("run '" + kBend + "' --quiet --out good", dir_).exit_code, 0);
}

}  // namespace
}  // namespace flexdyn::verification
