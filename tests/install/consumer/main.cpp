// A program of another project built against an installed flexdyn (docs/cpp.md): it loads the
// 45-degree bend, asks for twice its load steps, runs it and reads the tip's final position
// back from the result files.
//
//   flexdyn_consumer MODEL OUT_DIR [NODES_CSV]
//
// The tip is compared with Bathe and Bolourchi (1979), quoted in ../shared/reference/REFERENCE.md
// section 1 (grade C, about 3 figures), at the 1 % level of the tip's displacement which that
// file advises. NODES_CSV, when given, is the nodes.csv of `flexdyn run MODEL --set
// analysis.steps=12`: the library's results must be those of the program bit for bit.
// Exit status: 0 when all holds, 1 when a result is wrong, else the run's exit code.

#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <flexdyn/flexdyn.hpp>
#include <string>

namespace {

/// The row of the last output time of node `id` (static: load factor 1); -1 if it has none.
long last_row_of(const flexdyn::io::ResultTable& nodes, const std::string& id) {
  const auto& ids = nodes.text[static_cast<std::size_t>(nodes.column("node"))];
  for (std::size_t row = nodes.rows; row-- > 0;) {
    if (ids[row] == id) return static_cast<long>(row);
  }
  return -1;
}

/// Every column and row of `a` and `b` equal, numbers bit for bit.
bool same_table(const flexdyn::io::ResultTable& a, const flexdyn::io::ResultTable& b) {
  if (a.columns != b.columns || a.rows != b.rows || a.text != b.text) return false;
  for (std::size_t c = 0; c < a.columns.size(); ++c) {
    const auto& x = a.numbers[c];
    const auto& y = b.numbers[c];
    if (x.size() != y.size() ||
        (!x.empty() && std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) != 0)) {
      return false;
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 && argc != 4) {
    std::fprintf(stderr, "usage: %s MODEL OUT_DIR [NODES_CSV]\n", argv[0]);
    return flexdyn::kExitBadInput;
  }
  try {
    flexdyn::io::ModelDocument model = flexdyn::io::ModelDocument::load(argv[1]);
    model.set("analysis.steps", "12");

    flexdyn::RunOptions options;
    options.out_dir = argv[2];
    options.quiet = true;
    const flexdyn::RunOutcome outcome = flexdyn::run(model.model(), options);
    if (outcome.exit_code != flexdyn::kExitOk) {
      std::fprintf(stderr, "the run failed (exit %d): %s\n", outcome.exit_code,
                   outcome.message.c_str());
      return outcome.exit_code;
    }

    const flexdyn::io::ResultTable nodes =
        flexdyn::io::read_result_table(outcome.dir / "nodes.csv");
    const long tip = last_row_of(nodes, "tip");
    if (tip < 0) {
      std::fprintf(stderr, "nodes.csv has no row of node tip\n");
      return 1;
    }
    const auto value = [&nodes, row = static_cast<std::size_t>(tip)](const char* column) {
      return nodes.numbers[static_cast<std::size_t>(nodes.column(column))][row];
    };
    const double x = value("x"), y = value("y"), z = value("z");
    std::printf("tip at load factor %g: (%.6g, %.6g, %.6g)\n", value("time"), x, y, z);

    // Bathe and Bolourchi (1979) at P = 600, in the frame of examples/bend45.yaml.
    const double reference[3] = {15.9, 53.4, 47.2};
    const double distance = std::hypot(x - reference[0], y - reference[1], z - reference[2]);
    const double displacement = std::hypot(value("ux"), value("uy"), value("uz"));
    if (value("time") != 1.0 || !(distance <= 0.01 * displacement)) {
      std::fprintf(stderr,
                   "tip %g from Bathe and Bolourchi's (15.9, 53.4, 47.2), over 1 %% of %g\n",
                   distance, displacement);
      return 1;
    }

    if (argc == 4 && !same_table(nodes, flexdyn::io::read_result_table(argv[3]))) {
      std::fprintf(stderr, "%s differs from the library's %s\n", argv[3],
                   (outcome.dir / "nodes.csv").c_str());
      return 1;
    }
    return flexdyn::kExitOk;
  } catch (const flexdyn::io::ModelError& error) {
    std::fprintf(stderr, "%s\n", error.what());
    return flexdyn::kExitBadInput;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s\n", error.what());
    return 1;
  }
}
