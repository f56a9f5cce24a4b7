#pragma once
// `flexdyn run`: solve a validated model and write its results (MODEL_FORMAT.md, Results).

#include <filesystem>
#include <string>

#include "flexdyn/model/model.hpp"

namespace flexdyn::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitSolverFailed = 1;
inline constexpr int kExitBadInput = 2;

struct RunOptions {
  std::string out_dir;    // --out; empty: output.dir, else <stem>_out beside the model
  bool quiet = false;     // --quiet
  bool progress = false;  // a progress line per step on stderr (a terminal only)
};

/// The result directory: --out as given (relative to the working directory); else output.dir
/// relative to the model file's directory; else <model stem>_out beside the model file.
std::filesystem::path result_directory(const model::Model& model, const std::string& out_dir);

/// Solves and writes results; returns the exit code (0 solved, 1 solver failed).
int run_model_file(const model::Model& model, const RunOptions& options);

}  // namespace flexdyn::app
