#include "cli.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <variant>
#include <vector>

#include "flexdyn/io/model_document.hpp"
#include "flexdyn/io/model_reader.hpp"
#include "flexdyn/model/model.hpp"
#include "flexdyn/system/dynamics.hpp"
#include "flexdyn/system/threads.hpp"
#include "run.hpp"

namespace flexdyn::app {

namespace {

/// Reads and validates, then applies the --set overrides; on error prints every diagnostic
/// and returns nullopt (exit 2).
std::optional<io::ModelDocument> load(const std::string& path,
                                      const std::vector<std::string>& assignments) {
  try {
    std::vector<io::Override> overrides;
    for (const std::string& a : assignments) overrides.push_back(io::parse_override(a));
    return io::ModelDocument::load(path, overrides);
  } catch (const io::ModelError& e) {
    for (const std::string& line : e.messages()) std::cerr << line << '\n';
    const std::size_t n = e.messages().size();
    std::cerr << fmt::format("{}: {} error{}; nothing was solved\n", path, n, n == 1 ? "" : "s");
    return std::nullopt;
  }
}

std::string summary_value(const io::SummaryEntry& entry) {
  return std::visit([](const auto& v) { return fmt::format("{}", v); }, entry.value);
}

/// The --threads value (empty: not given) as RunOptions::threads; std::invalid_argument when it
/// is not a positive integer.
std::optional<int> thread_option(const std::string& text) {
  if (text.empty()) return std::nullopt;
  return system::parse_thread_count(text, "--threads");
}

int check(const std::string& path, const std::vector<std::string>& assignments) {
  const auto document = load(path, assignments);
  if (!document) return kExitBadInput;
  const model::Model& m = document->model();
  if (const std::vector<std::string> problems = model_problems(m); !problems.empty()) {
    for (const std::string& p : problems) std::cerr << p << '\n';
    return kExitBadInput;
  }
  for (const io::SummaryEntry& entry : io::model_summary(m))
    fmt::print("{}: {}\n", entry.key, summary_value(entry));
  return kExitOk;
}

}  // namespace

int run_cli(int argc, char** argv) {
  CLI::App app{
      "flexdyn: nonlinear statics and dynamics of flexible structures made of rigid "
      "bodies and finite-strain beams"};
  app.set_version_flag("--version", std::string("flexdyn ") + FLEXDYN_VERSION);
  app.require_subcommand(1);

  std::string run_model, out_dir, check_model, run_threads, check_threads;
  std::vector<std::string> run_sets, check_sets;
  bool quiet = false;
  CLI::App* run = app.add_subcommand("run", "validate, solve and write results");
  run->add_option("MODEL", run_model, "model file (YAML)")->required();
  run->add_option("--out", out_dir,
                  "result directory (default: output.dir of the model, else <model stem>_out "
                  "beside the model file)");
  run->add_flag("--quiet", quiet, "print nothing but errors");
  constexpr const char* kSetHelp =
      "override a value of the model: a key path (dots between keys, list entries by id or "
      "0-based index) and a YAML value, e.g. sections.rod.material.E=7e10; repeatable";
  run->add_option("--set", run_sets, kSetHelp)->take_all();
  constexpr const char* kThreadsHelp =
      "threads of the element and node loops (default: FLEXDYN_THREADS, else every core); "
      "the results are the same bits for any count";
  run->add_option("--threads", run_threads, kThreadsHelp);
  CLI::App* chk = app.add_subcommand("check", "validate only and print a model summary");
  chk->add_option("MODEL", check_model, "model file (YAML)")->required();
  chk->add_option("--set", check_sets, kSetHelp)->take_all();
  chk->add_option("--threads", check_threads, kThreadsHelp);

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }

  std::optional<int> threads;
  try {
    threads = thread_option(chk->parsed() ? check_threads : run_threads);
    system::set_thread_count(resolve_thread_count(threads));
  } catch (const std::invalid_argument& e) {
    std::cerr << "flexdyn: " << e.what() << '\n';
    return kExitBadInput;
  }
  if (chk->parsed()) return check(check_model, check_sets);

  const auto document = load(run_model, run_sets);
  if (!document) return kExitBadInput;
  RunOptions options;
  options.threads = threads;
  options.out_dir = out_dir;
  options.quiet = quiet;
  options.progress = !quiet && isatty(STDERR_FILENO) != 0;
  const InterruptOnSignal interrupt;  // Ctrl-C: stop after the step, results kept (exit 130)
  options.interrupt = interrupt.flag();
  return run_model_file(document->model(), options);
}

}  // namespace flexdyn::app
