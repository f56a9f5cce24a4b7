// `flexdyn check` on each analysis type (docs/model_reader.md, "Modal and buckling analyses"):
// the analysis name and the summary lines, and for modal and buckling models their modes. It
// runs the built program (FLEXDYN_BINARY); the io test program does not depend on it, so a
// build of this target alone skips these tests when the program is missing.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace flexdyn::io {
namespace {

namespace fs = std::filesystem;

struct Outcome {
  int exit_code = -1;
  std::string out, err;
};

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Writes `yaml` to NAME.yaml in a fresh directory and runs `flexdyn check` on it there.
Outcome check(const std::string& name, const std::string& yaml) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("flexdyn_check_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / (name + ".yaml")) << yaml;
  const std::string command = "cd '" + dir.string() + "' && '" + FLEXDYN_BINARY + "' check " +
                              name + ".yaml > out.txt 2> err.txt";
  const int status = std::system(command.c_str());
  Outcome o;
  o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.out = slurp(dir / "out.txt");
  o.err = slurp(dir / "err.txt");
  return o;
}

/// A cantilever of 6 elements, 7 nodes, 36 free dofs, mass 3 (rhoA 2 over length 1, tip 1).
std::string cantilever(const std::string& analysis) {
  return "analysis: " + analysis +
         "\n"
         "sections:\n"
         "  - {id: s, EA: 1, GA2: 1, GA3: 1, GJ: 1, EI2: 1, EI3: 1, rhoA: 2, rhoJ: 1}\n"
         "nodes:\n"
         "  - {id: a, position: [0, 0, 0]}\n"
         "  - {id: b, position: [1, 0, 0], mass: 1, inertia: [1, 1, 1]}\n"
         "members:\n"
         "  - {id: m, section: s, from: a, to: b, elements: 6, e2: [0, 1, 0]}\n"
         "supports:\n"
         "  - {node: a, fix: all}\n"
         "loads:\n"
         "  - {node: b, force: [-1, 0, 0]}\n";
}

class CheckCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(FLEXDYN_BINARY)) GTEST_SKIP() << "no program at " << FLEXDYN_BINARY;
  }
};

/// Each line in `lines` is a whole line of `out`.
::testing::AssertionResult has_lines(const std::string& out,
                                     std::initializer_list<std::string> lines) {
  for (const std::string& line : lines) {
    if (("\n" + out).find("\n" + line + "\n") == std::string::npos) {
      return ::testing::AssertionFailure() << "no line [" << line << "] in\n" << out;
    }
  }
  return ::testing::AssertionSuccess();
}

TEST_F(CheckCommand, ModalModelPrintsTheSummaryAndItsModes) {
  const Outcome o = check(
      "modal", cantilever("{type: modal, modes: 5, spin: {axis: [0, 0, 1], rates: [0, 50, 100]}}"));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_TRUE(has_lines(o.out, {"analysis: modal", "nodes: 7", "elements: 6", "dofs: 36", "mass: 3",
                                "length: 1", "modes: 5", "about: reference", "spin rates: 3"}));
  const Outcome about = check("modal_static", cantilever("{type: modal, about: static}"));
  ASSERT_EQ(about.exit_code, 0) << about.err;
  EXPECT_TRUE(has_lines(about.out, {"analysis: modal", "modes: 10", "about: static"}));
  EXPECT_EQ(about.out.find("spin"), std::string::npos) << about.out;
}

TEST_F(CheckCommand, BucklingModelPrintsTheSummaryAndItsModes) {
  const Outcome o = check("buckling", cantilever("{type: buckling, method: nonlinear}"));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_TRUE(has_lines(o.out, {"analysis: buckling", "nodes: 7", "elements: 6", "dofs: 36",
                                "mass: 3", "length: 1", "modes: 4", "method: nonlinear"}));
}

/// Static and dynamic models print what they always did: no modes line.
TEST_F(CheckCommand, StaticAndDynamicModelsPrintNoModes) {
  const Outcome stat = check("static", cantilever("{type: static}"));
  ASSERT_EQ(stat.exit_code, 0) << stat.err;
  EXPECT_TRUE(has_lines(stat.out, {"analysis: static", "dofs: 36"}));
  const Outcome dyn = check("dynamic", cantilever("{type: dynamic, t_end: 1}"));
  ASSERT_EQ(dyn.exit_code, 0) << dyn.err;
  EXPECT_TRUE(has_lines(dyn.out, {"analysis: dynamic", "nodes: 7", "elements: 6", "dofs: 36",
                                  "mass: 3", "length: 1"}));
  for (const Outcome* o : {&stat, &dyn}) {
    EXPECT_EQ(o->out.find("modes:"), std::string::npos) << o->out;
  }
}

TEST_F(CheckCommand, TooManyModesExitTwoAtTheValue) {
  const Outcome o = check("too_many", cantilever("{type: modal, modes: 40}"));
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("too_many.yaml:1:32: modes: 40 is more than the model's 36 free dofs"),
            std::string::npos)
      << o.err;
  EXPECT_TRUE(o.out.empty()) << o.out;
}

}  // namespace
}  // namespace flexdyn::io
