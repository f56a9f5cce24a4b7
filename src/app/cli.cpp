#include "cli.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "flexdyn/io/model_reader.hpp"
#include "flexdyn/model/model.hpp"
#include "flexdyn/system/dynamics.hpp"
#include "run.hpp"

namespace flexdyn::app {

namespace {

/// Reads and validates; on error prints every diagnostic and returns nullopt (exit 2).
std::optional<model::Model> load(const std::string& path) {
  io::ReadResult result = io::read_model_file(path);
  for (const auto& d : result.errors) std::cerr << io::format_diagnostic(d) << '\n';
  if (!result.errors.empty()) {
    std::cerr << fmt::format("{}: {} error{}; nothing was solved\n", path, result.errors.size(),
                             result.errors.size() == 1 ? "" : "s");
    return std::nullopt;
  }
  return std::move(result.model);
}

int check(const std::string& path) {
  const auto m = load(path);
  if (!m) return kExitBadInput;
  if (m->analysis.type == model::AnalysisType::kDynamic) {
    // the same inertia checks as `run`: a free component without inertia is bad input
    try {
      const system::Structure structure(*m);
      const system::DynamicSystem sys(structure, m->rotation_parameters, m->inertia);
    } catch (const std::invalid_argument& e) {
      std::cerr << path << ": " << e.what() << '\n';
      return kExitBadInput;
    }
  }
  const model::ModelSummary s = model::summarize(*m);
  if (!m->title.empty()) fmt::print("title: {}\n", m->title);
  const model::Analysis& a = m->analysis;
  fmt::print("analysis: {}\n", model::analysis_name(a.type));
  fmt::print("nodes: {}\nelements: {}\njoints: {}\ndofs: {}\nmass: {}\nlength: {}\n", s.nodes,
             s.elements, s.joints, s.dofs, s.mass, s.length);
  if (a.type == model::AnalysisType::kModal) {
    fmt::print("modes: {}\nabout: {}\n", a.modes,
               a.about == model::LinearizationState::kReference ? "reference" : "static");
    if (a.spin) fmt::print("spin rates: {}\n", a.spin->rates.size());
  } else if (a.type == model::AnalysisType::kBuckling) {
    fmt::print("modes: {}\nmethod: {}\n", a.modes,
               a.buckling_method == model::BucklingMethod::kLinear ? "linear" : "nonlinear");
  }
  return kExitOk;
}

}  // namespace

int run_cli(int argc, char** argv) {
  CLI::App app{
      "flexdyn: nonlinear statics and dynamics of flexible structures made of rigid "
      "bodies and finite-strain beams"};
  app.set_version_flag("--version", std::string("flexdyn ") + FLEXDYN_VERSION);
  app.require_subcommand(1);

  std::string run_model, out_dir, check_model;
  bool quiet = false;
  CLI::App* run = app.add_subcommand("run", "validate, solve and write results");
  run->add_option("MODEL", run_model, "model file (YAML)")->required();
  run->add_option("--out", out_dir,
                  "result directory (default: output.dir of the model, else <model stem>_out "
                  "beside the model file)");
  run->add_flag("--quiet", quiet, "print nothing but errors");
  CLI::App* chk = app.add_subcommand("check", "validate only and print a model summary");
  chk->add_option("MODEL", check_model, "model file (YAML)")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }

  if (chk->parsed()) return check(check_model);

  const auto m = load(run_model);
  if (!m) return kExitBadInput;
  RunOptions options;
  options.out_dir = out_dir;
  options.quiet = quiet;
  options.progress = !quiet && isatty(STDERR_FILENO) != 0;
  return run_model_file(*m, options);
}

}  // namespace flexdyn::app
