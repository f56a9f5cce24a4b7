// `flexdyn run|check MODEL --set KEY=VALUE` (docs/model_reader.md, "Overrides on the command
// line") and a run stopped by Ctrl-C (exit 130, the rows so far kept).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "app/cli_helpers.hpp"

namespace flexdyn::verification {
namespace {

class SetOption : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("flexdyn_set_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

const std::string kBend = std::string(FLEXDYN_SOURCE_DIR) + "/examples/bend45.yaml";

TEST_F(SetOption, ChangesTheRunAsAnEditedFileWould) {
  // the bend in 3 load steps by --set, and the same file edited by hand
  const Outcome set = flexdyn("run '" + kBend + "' --quiet --out set --set analysis.steps=3", dir_);
  ASSERT_EQ(set.exit_code, 0) << set.err;
  std::string text = read_text(kBend);
  const std::size_t at = text.find("steps: ");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, text.find('\n', at) - at, "steps: 3");
  std::ofstream(dir_ / "edited.yaml") << text;
  const Outcome edited = flexdyn("run edited.yaml --quiet --out edited", dir_);
  ASSERT_EQ(edited.exit_code, 0) << edited.err;
  const std::string nodes = read_text(dir_ / "set" / "nodes.csv");
  EXPECT_EQ(count_lines(nodes), 1 + 4 * 10);  // header, factors 0 1/3 2/3 1, 10 nodes
  EXPECT_EQ(nodes, read_text(dir_ / "edited" / "nodes.csv"));
}

TEST_F(SetOption, ReportsEveryBadOverrideWithExit2) {
  const Outcome o = flexdyn("check '" + kBend +
                                "' --set sections.square.EA=-1 --set nodes.nope.mass=1 "
                                "--set analysis.stepz=2",
                            dir_);
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("bend45.yaml: set nodes.nope.mass: 'nope' selects no entry of nodes"),
            std::string::npos)
      << o.err;
  EXPECT_NE(o.err.find("bend45.yaml: set sections.square.EA: 'EA' in section 'square' is -1; "
                       "expected a number > 0"),
            std::string::npos)
      << o.err;
  EXPECT_NE(o.err.find("set analysis.stepz: unknown key 'stepz'"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("3 errors; nothing was solved"), std::string::npos) << o.err;
  const Outcome malformed = flexdyn("run '" + kBend + "' --set analysis.steps", dir_);
  EXPECT_EQ(malformed.exit_code, 2);
  EXPECT_NE(malformed.err.find("expected KEY=VALUE"), std::string::npos) << malformed.err;
}

TEST_F(SetOption, CheckPrintsTheSummaryOfTheOverriddenModel) {
  const Outcome o =
      flexdyn("check '" + kBend + "' --set members.0.elements=4 --set title=renamed", dir_);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_NE(o.out.find("title: renamed\n"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("elements: 4\n"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("nodes: 5\n"), std::string::npos) << o.out;
}

TEST_F(SetOption, CtrlCStopsARunCleanlyKeepingItsRows) {
  // a slender steel rod under gravity with the explicit integrator: minutes of stable steps
  std::ofstream(dir_ / "long.yaml")
      << "analysis: {type: dynamic, t_end: 100.0}\n"
         "sections:\n"
         "  - {id: s, EA: 6.6e7, GA2: 2.5e7, GA3: 2.5e7, GJ: 1.6e3, EI2: 1.6e3, EI3: 1.6e3,\n"
         "     rhoA: 2.5, rhoJ: 1.6e-4}\n"
         "nodes: [{id: a, position: [0, 0, 0]}, {id: b, position: [1, 0, 0]}]\n"
         "members: [{id: m, section: s, from: a, to: b, elements: 32, e2: [0, 1, 0]}]\n"
         "supports: [{node: a, fix: all}]\n"
         "gravity: [0, 0, -9.81]\n"
         "output: {every: 0.0001, vtk: false}\n";
  // timeout(1) sends SIGINT after 2 s, once, as Ctrl-C would, and passes the program's exit
  // status on. --foreground: without it timeout also signals its whole process group, so the
  // program gets SIGINT twice, and a second Ctrl-C ends it at once (by design): under load the
  // two arrive apart and the run died without its summary
  const std::string command = "cd '" + dir_.string() +
                              "' && timeout --foreground --preserve-status -s INT 2 '" +
                              FLEXDYN_BINARY + "' run long.yaml --quiet --out out 2> err.txt";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const std::string err = read_text(dir_ / "err.txt");
  EXPECT_NE(err.find("flexdyn: interrupted at t = "), std::string::npos) << err;
  const std::string summary = read_text(dir_ / "out" / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"failed\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"message\": \"interrupted at t = "), std::string::npos) << summary;
  const std::string energy = read_text(dir_ / "out" / "energy.csv");
  EXPECT_GT(count_lines(energy), 2);                // rows were written before the interrupt
  EXPECT_LT(count_lines(energy), 1 + 1000000 + 1);  // and the run did not finish
}

}  // namespace
}  // namespace flexdyn::verification
