#pragma once
// Helpers of the tests of `flexdyn check`: run the built program (FLEXDYN_BINARY) on a model
// written to a fresh directory, and look for whole lines of its output. The io test program
// does not depend on the program, so a build of that target alone skips these tests when the
// program is missing.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>

namespace flexdyn::io::testing {

struct Outcome {
  int exit_code = -1;
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Writes `yaml` to NAME.yaml in a fresh directory and runs `flexdyn check` on it there.
inline Outcome check(const std::string& name, const std::string& yaml) {
  namespace fs = std::filesystem;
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

/// The fixture of the tests that run `flexdyn check`: skipped without the program.
class CheckCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(FLEXDYN_BINARY)) {
      GTEST_SKIP() << "no program at " << FLEXDYN_BINARY;
    }
  }
};

/// Each line in `lines` is a whole line of `out`.
inline ::testing::AssertionResult has_lines(const std::string& out,
                                            std::initializer_list<std::string> lines) {
  for (const std::string& line : lines) {
    if (("\n" + out).find("\n" + line + "\n") == std::string::npos) {
      return ::testing::AssertionFailure() << "no line [" << line << "] in\n" << out;
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace flexdyn::io::testing
