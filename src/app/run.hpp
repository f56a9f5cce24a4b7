#pragma once
// `flexdyn run`: solve a validated model and write its results (MODEL_FORMAT.md, Results). The
// public entry point is flexdyn::run (include/flexdyn/run.hpp); this is the command line's.

#include "flexdyn/model/model.hpp"
#include "flexdyn/run.hpp"

namespace flexdyn::app {

using flexdyn::kExitBadInput;
using flexdyn::kExitInterrupted;
using flexdyn::kExitOk;
using flexdyn::kExitSolverFailed;
using flexdyn::result_directory;
using flexdyn::RunOptions;

/// Solves and writes results; returns the exit code (flexdyn::run's).
int run_model_file(const model::Model& model, const RunOptions& options);

}  // namespace flexdyn::app
