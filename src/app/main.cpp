#include "cli.hpp"

int main(int argc, char** argv) {
  return flexdyn::app::run_cli(argc, argv);
}
