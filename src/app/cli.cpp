#include "cli.hpp"

namespace flexdyn::app {
int run_cli(int, char**) { return 0; }
}  // namespace flexdyn::app
