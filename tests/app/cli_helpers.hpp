#pragma once
// Running the built program (FLEXDYN_BINARY) from the command-line tests.

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "verification/verification_helpers.hpp"

namespace flexdyn::verification {

struct Outcome {
  int exit_code = -1;
  std::string out, err;
};

/// Runs `flexdyn ARGS` in `dir`, capturing stdout and stderr.
inline Outcome flexdyn(const std::string& args, const std::filesystem::path& dir) {
  const std::filesystem::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string command = "cd '" + dir.string() + "' && '" + FLEXDYN_BINARY + "' " + args +
                              " > '" + out.string() + "' 2> '" + err.string() + "'";
  const int status = std::system(command.c_str());
  Outcome o;
  o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.out = read_text(out);
  o.err = read_text(err);
  return o;
}

inline int count_lines(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

}  // namespace flexdyn::verification
