#pragma once

namespace flexdyn::app {

/// The flexdyn command line (MODEL_FORMAT.md); returns the process exit code.
int run_cli(int argc, char** argv);

}  // namespace flexdyn::app
