#include "run.hpp"

#include <fmt/format.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <utility>

#include "flexdyn/io/result_writer.hpp"
#include "flexdyn/io/vtk_writer.hpp"
#include "flexdyn/rotations/so3.hpp"
#include "flexdyn/solvers/dynamic_solver.hpp"
#include "flexdyn/solvers/integrator_choice.hpp"
#include "flexdyn/solvers/static_solver.hpp"
#include "flexdyn/system/dynamics.hpp"
#include "flexdyn/system/structure.hpp"
#include "flexdyn/system/threads.hpp"
#include "run_linearized.hpp"

namespace flexdyn::app {

namespace {

/// Work of the applied loads along the converged load path, by the trapezoidal rule between
/// load steps: W += (F_a + F_b)/2 . (x_b - x_a) + (M_a + M_b)/2 . dtheta, with moments and the
/// rotation increment dtheta = log(R_b R_a^T) in global components. For a quasi-static path the
/// work equals the strain energy up to the rule's O(dlambda^2) error, so `total` stays near 0.
class LoadWork {
 public:
  explicit LoadWork(const system::Structure& s) : s_(s) {}

  double add(double factor, const system::Poses& poses) {
    system::Vector f;
    s_.applied_loads(poses, factor, f);
    if (have_previous_) {
      for (int n = 0; n < s_.node_count(); ++n) {
        const system::Vec3 df = 0.5 * (f.segment<3>(6 * n) + f_.segment<3>(6 * n));
        work_ += df.dot(poses.x[n] - poses_.x[n]);
        const system::Vec3 m_a = poses_.r[n] * f_.segment<3>(6 * n + 3);
        const system::Vec3 m_b = poses.r[n] * f.segment<3>(6 * n + 3);
        const system::Vec3 dtheta =
            rotations::log_so3<double>(system::Mat3(poses.r[n] * poses_.r[n].transpose()));
        work_ += 0.5 * (m_a + m_b).dot(dtheta);
      }
    }
    f_ = std::move(f);
    poses_ = poses;
    have_previous_ = true;
    return work_;
  }

 private:
  const system::Structure& s_;
  bool have_previous_ = false;
  system::Vector f_;
  system::Poses poses_;
  double work_ = 0.0;
};

/// The final displacement of every loaded node, for the terminal.
void print_loaded_nodes(const model::Model& m, const system::Poses& poses) {
  fmt::print("{:>16} {:>14} {:>14} {:>14} {:>14} {:>14} {:>14}\n", "node", "x", "y", "z", "ux",
             "uy", "uz");
  std::vector<bool> shown(m.nodes.size(), false);
  for (const auto& load : m.loads) {
    if (shown[load.node]) continue;
    shown[load.node] = true;
    const auto& x = poses.x[load.node];
    const model::Vec3 u = x - m.nodes[load.node].position;
    fmt::print("{:>16} {:>14.6g} {:>14.6g} {:>14.6g} {:>14.6g} {:>14.6g} {:>14.6g}\n",
               m.nodes[load.node].id, x.x(), x.y(), x.z(), u.x(), u.y(), u.z());
  }
}

int run_static(const model::Model& m, const RunOptions& options, io::ResultWriter& writer,
               io::VtkWriter* vtk, model::RunSummary& summary, Clock::time_point start) {
  const system::Structure structure(m);
  solvers::StaticSettings settings = solvers::static_settings(m);
  settings.interrupt = options.interrupt;
  system::Poses poses = structure.initial_poses();
  LoadWork work(structure);
  const auto observer = [&](double factor, const system::Poses& p, const system::Vector& r_full) {
    model::Frame frame = structure.make_frame(factor, p, r_full);
    frame.energy.strain = structure.strain_energy(p);
    frame.energy.external_work = work.add(factor, p);
    writer.write(frame);
    if (vtk) vtk->write(frame);
    if (options.progress && factor > 0.0)
      std::cerr << fmt::format("\rload factor {:.4g} ({:.0f} %), elapsed {:.2f} s", factor,
                               100.0 * factor, seconds_since(start))
                << std::flush;
    if (options.on_progress)
      options.on_progress(RunProgress{factor, factor,
                                      static_cast<long>(std::lround(factor * settings.steps)),
                                      seconds_since(start)});
  };
  const solvers::StaticReport report = solvers::solve_static(structure, settings, poses, observer);
  if (options.progress) std::cerr << '\n';
  summary.dofs = structure.free_dof_count();
  summary.statistics = {{"steps", report.converged_steps},
                        {"iterations", report.iterations},
                        {"step_cuts", report.cuts}};
  if (settings.parameters == model::RotationParameters::kSwitching)
    summary.statistics.emplace_back("parameter_switches", report.parameter_switches);
  summary.wall_seconds = seconds_since(start);
  if (vtk) vtk->flush();
  if (!report.ok) {
    summary.ok = false;
    summary.message = report.message;
    writer.write_summary(summary);
    std::cerr << "flexdyn: " << report.message << '\n';
    return report.interrupted ? kExitInterrupted : kExitSolverFailed;
  }
  summary.message =
      fmt::format("{} load steps, {} Newton iterations", report.converged_steps, report.iterations);
  if (settings.solver == model::StaticSolver::kLevenbergMarquardt)
    summary.message = fmt::format("{} load steps, {} Levenberg-Marquardt iterations",
                                  report.converged_steps, report.iterations);
  writer.write_summary(summary);
  if (!options.quiet) {
    fmt::print("{}: static, {} nodes, {} elements, {} dofs; {}; {:.3f} s\n",
               m.title.empty() ? m.source_path : m.title, m.nodes.size(), m.elements.size(),
               structure.free_dof_count(), summary.message, summary.wall_seconds);
    if (!m.loads.empty()) print_loaded_nodes(m, poses);
    fmt::print("results in {}\n", writer.dir().string());
  }
  return kExitOk;
}

/// An explicit run longer than this many stable steps is worth the implicit alternative's
/// estimate (a modal analysis of the model) and a hint when that would be faster.
constexpr double kLongExplicitRun = 1.0e5;

void print_step_estimate(const system::Structure& structure, const system::DynamicSystem& sys,
                         const solvers::DynamicSettings& s) {
  const double omega = sys.highest_frequency_estimate();
  if (!(omega > 0.0)) return;
  const double dt = solvers::kExplicitStabilityBound / omega;
  std::cerr << fmt::format(
      "flexdyn: highest element frequency ~{:.3g} rad/s: explicit stable step ~{:.3g} s, about "
      "{:.3g} steps to t_end = {} if stability limits the step\n",
      omega, dt, s.t_end / dt, s.t_end);
  if (s.t_end / dt < kLongExplicitRun || s.fixed_step) return;
  const solvers::IntegratorChoice alt = solvers::estimate_integrators(structure, sys, s);
  const double gain = alt.implicit_steps > 0.0
                          ? alt.explicit_steps / (solvers::kImplicitStepCost * alt.implicit_steps)
                          : 0.0;
  if (gain > 1.0)
    std::cerr << fmt::format(
        "flexdyn: `integrator: esdirk` with `step: {:.3g}` ({}) would take {:.3g} steps, "
        "roughly {:.2g} times faster; `integrator: auto` chooses esdirk (adaptive steps)\n",
        *alt.step, alt.step_basis, alt.implicit_steps, gain);
}

/// A prescribed rate at t = 0 off the node's initial one by more than this fraction of the
/// motion's largest rate is a sudden start (the time functions' central differences are good to
/// about 1e-9 of it, docs/dynamics.md); the largest rate is sampled at this many times.
constexpr double kSuddenStart = 1e-3;
constexpr int kRateSamples = 64;

/// The prescribed node's velocity and angular velocity at t: the functions' rates where given,
/// the node's initial ones elsewhere.
std::pair<system::Vec3, system::Vec3> prescribed_rates(const model::Model& m,
                                                       const model::Prescribed& p,
                                                       const system::DynamicSystem& sys, double t) {
  const model::Node& node = m.nodes[p.node];
  const system::PrescribedState ps = sys.prescribed_state(p.node, t);
  system::Vec3 velocity = node.velocity;
  for (int c = 0; c < 3; ++c)
    if (p.displacement[c]) velocity(c) = ps.v(c);
  return {velocity, p.rotation ? ps.omega : node.angular_velocity};
}

/// The prescribed motions whose rate at t = 0 differs from the node's initial velocity or angular
/// velocity: waves that the implicit integrator damps and follows only as fast as its step
/// (docs/dynamics.md, "Prescribed motion"). One line per such node, before an implicit run.
void print_sudden_starts(const model::Model& m, const system::DynamicSystem& sys, double t_end) {
  for (const model::Prescribed& p : m.prescribed) {
    const model::Node& node = m.nodes[p.node];
    const auto [v0, w0] = prescribed_rates(m, p, sys, 0.0);
    double largest_v = std::max(node.velocity.norm(), v0.norm());
    double largest_w = std::max(node.angular_velocity.norm(), w0.norm());
    for (int k = 1; k <= kRateSamples; ++k) {
      const auto [v, w] = prescribed_rates(m, p, sys, t_end * k / kRateSamples);
      largest_v = std::max(largest_v, v.norm());
      largest_w = std::max(largest_w, w.norm());
    }
    const double jump_v = (v0 - node.velocity).norm();
    const double jump_w = (w0 - node.angular_velocity).norm();
    const bool sudden_v = jump_v > kSuddenStart * largest_v;
    const bool sudden_w = jump_w > kSuddenStart * largest_w;
    if (!sudden_v && !sudden_w) continue;
    const std::string what =
        sudden_v ? fmt::format("at a velocity {:.3g} from the node's initial one", jump_v)
                 : fmt::format("at an angular velocity {:.3g} from the node's initial one", jump_w);
    std::cerr << fmt::format(
        "flexdyn: the prescribed motion of node '{}' starts {} (a sudden start): the implicit "
        "integrator damps the waves it sends and converges only as fast as its step; a motion "
        "that starts smoothly (zero rate at t = 0), or verner, follows them (docs/dynamics.md, "
        "\"Prescribed motion\")\n",
        node.id, what);
  }
}

const char* integrator_name(solvers::TimeIntegrator i) {
  return i == solvers::TimeIntegrator::kEsdirk ? "esdirk" : "verner";
}

int run_dynamic(const model::Model& m, const RunOptions& options, io::ResultWriter& writer,
                io::VtkWriter* vtk, model::RunSummary& summary, Clock::time_point start) {
  const system::Structure structure(m);
  summary.dofs = model::summarize(m).dofs;
  solvers::DynamicSettings settings = solvers::dynamic_settings(m);
  settings.interrupt = options.interrupt;
  std::optional<system::DynamicSystem> sys;
  std::optional<solvers::IntegratorChoice> choice;
  try {
    if (settings.automatic) {
      const system::DynamicSystem probe(structure, m.rotation_parameters, m.inertia);
      choice = solvers::choose_integrator(structure, probe, settings);
      settings.integrator = choice->integrator;
      // the implicit integrator with adaptive steps at the model's rtol and atol (a given `step`
      // is kept): the estimated step sets the choice, not the steps, since it knows only the
      // lowest mode of the initial state and not what the loads, the motion or the initial
      // velocities excite (docs/dynamics.md, "integrator: auto")
      const bool implicit = choice->integrator == solvers::TimeIntegrator::kEsdirk;
      if (!options.quiet)
        fmt::print("integrator auto: {}{}: {}\n", integrator_name(choice->integrator),
                   settings.fixed_step ? fmt::format(", step {:.4g}", *settings.fixed_step)
                   : implicit          ? ", adaptive steps"
                                       : "",
                   choice->reason);
    }
    sys.emplace(structure, m.rotation_parameters, m.inertia, solvers::state_order(settings));
  } catch (const std::invalid_argument& e) {
    std::cerr << m.source_path << ": " << e.what() << '\n';
    summary.ok = false;
    summary.message = e.what();
    writer.write_summary(summary);
    return kExitBadInput;
  }
  if (!options.quiet && settings.integrator == solvers::TimeIntegrator::kVerner)
    print_step_estimate(structure, *sys, settings);
  if (!options.quiet && settings.integrator == solvers::TimeIntegrator::kEsdirk)
    print_sudden_starts(m, *sys, settings.t_end);
  system::DynamicWorkspace workspace = sys->make_workspace();
  const auto observer = [&](double t, const system::Vector& y) {
    const model::Frame frame = sys->make_frame(t, y.data(), workspace);
    writer.write(frame);
    if (vtk) vtk->write(frame);
  };
  const auto progress = [&](double t, long steps) {
    const double elapsed = seconds_since(start);
    const double fraction = t / settings.t_end;
    if (options.on_progress) options.on_progress(RunProgress{t, fraction, steps, elapsed});
    if (!options.progress) return;
    const double left = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
    std::cerr << fmt::format(
                     "\rt = {:.4g} of {} ({:.1f} %), {} steps, elapsed {:.1f} s, left ~{:.1f} s   ",
                     t, settings.t_end, 100.0 * fraction, steps, elapsed, left)
              << std::flush;
  };
  solvers::DynamicReport report = solvers::solve_dynamic(*sys, settings, observer, progress);
  if (options.progress) std::cerr << '\n';
  if (choice && !report.ok && !report.interrupted &&
      settings.integrator == solvers::TimeIntegrator::kEsdirk && !choice->step_given) {
    // `auto` promised a finished run: the implicit one failed (its Newton iteration, typically),
    // so the run starts again with the explicit integrator, which has no Newton iteration.
    choice->integrator = solvers::TimeIntegrator::kVerner;
    choice->reason += "; the implicit run failed (" + report.message + "): verner instead";
    if (!options.quiet)
      fmt::print("integrator auto: the implicit run failed ({}); starting again with verner\n",
                 report.message);
    settings.integrator = solvers::TimeIntegrator::kVerner;
    settings.fixed_step.reset();
    writer = io::ResultWriter(m, writer.dir());
    if (vtk) *vtk = io::VtkWriter(m, writer.dir());
    sys.emplace(structure, m.rotation_parameters, m.inertia, solvers::state_order(settings));
    workspace = sys->make_workspace();
    report = solvers::solve_dynamic(*sys, settings, observer, progress);
    if (options.progress) std::cerr << '\n';
  }
  summary.statistics = {{"steps", static_cast<double>(report.steps)},
                        {"rejected_steps", static_cast<double>(report.rejected_steps)},
                        {"rhs_evaluations", static_cast<double>(report.rhs_evaluations)},
                        {"rebases", static_cast<double>(report.rebases)},
                        {"parameter_switches", static_cast<double>(report.parameter_switches)},
                        {"t_reached", report.t_reached}};
  if (structure.constraint_count() > 0) {
    summary.statistics.emplace_back("constraint_position", report.constraint_violation.position);
    summary.statistics.emplace_back("constraint_velocity", report.constraint_violation.velocity);
    summary.statistics.emplace_back("constraint_drift_position", report.constraint_drift.position);
    summary.statistics.emplace_back("constraint_drift_velocity", report.constraint_drift.velocity);
    summary.statistics.emplace_back("projections", static_cast<double>(report.projections));
  }
  if (choice) {
    summary.texts = {{"integrator", integrator_name(choice->integrator)},
                     {"integrator_reason", choice->reason}};
    if (settings.fixed_step) summary.statistics.emplace_back("step", *settings.fixed_step);
    if (choice->step && !choice->step_given)
      summary.statistics.emplace_back("estimated_step", *choice->step);
  }
  if (settings.integrator == solvers::TimeIntegrator::kEsdirk) {
    summary.statistics.emplace_back("newton_iterations",
                                    static_cast<double>(report.newton_iterations));
    summary.statistics.emplace_back("jacobian_evaluations",
                                    static_cast<double>(report.jacobian_evaluations));
    summary.statistics.emplace_back("split_steps", static_cast<double>(report.split_steps));
  }
  summary.wall_seconds = seconds_since(start);
  summary.ok = report.ok;
  summary.message = report.message;
  if (vtk) vtk->flush();
  writer.write_summary(summary);
  if (!report.ok) {
    std::cerr << "flexdyn: " << report.message << '\n';
    return report.interrupted ? kExitInterrupted : kExitSolverFailed;
  }
  if (options.on_progress)
    options.on_progress(RunProgress{settings.t_end, 1.0, report.steps, summary.wall_seconds});
  if (!options.quiet)
    fmt::print(
        "{}: dynamic, {} nodes, {} elements, {} dofs; t_end = {}; {}; {:.3f} s\nresults in {}\n",
        m.title.empty() ? m.source_path : m.title, m.nodes.size(), m.elements.size(), summary.dofs,
        settings.t_end, report.message, summary.wall_seconds, writer.dir().string());
  return kExitOk;
}

}  // namespace

int run_model_file(const model::Model& m, const RunOptions& options) {
  return run(m, options).exit_code;
}

}  // namespace flexdyn::app

namespace flexdyn {

namespace {

std::atomic<bool> g_interrupted{false};
// The handlers before the guard, with all their flags (std::signal would add SA_RESTART when
// putting them back, and so keep Ctrl-C from interrupting a Python caller's blocking reads).
struct sigaction g_previous_int {};
struct sigaction g_previous_term {};

extern "C" void on_interrupt_signal(int signal) {
  g_interrupted.store(true);
  // a second Ctrl-C ends the process as it would have without the guard
  if (signal == SIGINT) {
    if (g_previous_int.sa_handler == SIG_IGN) {
      std::signal(SIGINT, SIG_DFL);
    } else {
      sigaction(SIGINT, &g_previous_int, nullptr);
    }
  }
}

void install(int signal) {
  struct sigaction action {};
  action.sa_handler = on_interrupt_signal;
  sigemptyset(&action.sa_mask);
  sigaction(signal, &action, nullptr);
}

}  // namespace

InterruptOnSignal::InterruptOnSignal() {
  g_interrupted.store(false);
  sigaction(SIGINT, nullptr, &g_previous_int);
  sigaction(SIGTERM, nullptr, &g_previous_term);
  // a program started with Ctrl-C ignored (in the background of a script) keeps ignoring it
  if (g_previous_int.sa_handler != SIG_IGN) install(SIGINT);
  install(SIGTERM);
}

InterruptOnSignal::~InterruptOnSignal() {
  sigaction(SIGINT, &g_previous_int, nullptr);
  sigaction(SIGTERM, &g_previous_term, nullptr);
}

const std::atomic<bool>* InterruptOnSignal::flag() const {
  return &g_interrupted;
}

void InterruptOnSignal::request() {
  g_interrupted.store(true);
}

std::vector<std::string> model_problems(const model::Model& m) {
  if (m.analysis.type != model::AnalysisType::kDynamic) return {};
  try {
    const system::Structure structure(m);
    const system::DynamicSystem sys(structure, m.rotation_parameters, m.inertia);
  } catch (const std::invalid_argument& e) {
    return {m.source_path + ": " + e.what()};
  }
  return {};
}

std::filesystem::path result_directory(const model::Model& model, const std::string& out_dir) {
  if (!out_dir.empty()) return out_dir;
  const std::filesystem::path source(model.source_path);
  const std::filesystem::path base = source.parent_path();
  if (model.output.dir) {
    const std::filesystem::path dir(*model.output.dir);
    return dir.is_absolute() ? dir : base / dir;
  }
  return base / (source.stem().string() + "_out");
}

int resolve_thread_count(std::optional<int> requested) {
  if (requested) {
    if (*requested < 1)
      throw std::invalid_argument(
          "--threads " + std::to_string(*requested) +
          " is not a thread count; expected a positive integer (1, 2, ...)");
    return *requested;
  }
  if (const char* text = std::getenv("FLEXDYN_THREADS"))
    return system::parse_thread_count(text, "FLEXDYN_THREADS");
  return system::available_cores();
}

RunOutcome run(const model::Model& m, const RunOptions& options) {
  using namespace app;
  const auto start = Clock::now();
  try {
    system::set_thread_count(resolve_thread_count(options.threads));
  } catch (const std::invalid_argument& e) {
    std::cerr << "flexdyn: " << e.what() << '\n';
    return {kExitBadInput, {}, e.what()};
  }
  model::RunSummary summary;
  summary.nodes = static_cast<int>(m.nodes.size());
  summary.elements = static_cast<int>(m.elements.size());
  summary.dofs = model::summarize(m).dofs;
  summary.analysis = model::analysis_name(m.analysis.type);
  RunOutcome outcome;
  outcome.dir = result_directory(m, options.out_dir);
  try {
    io::ResultWriter writer(m, outcome.dir);
    std::optional<io::VtkWriter> vtk;
    if (options.vtk.value_or(m.output.vtk)) vtk.emplace(m, writer.dir());
    io::VtkWriter* vtk_writer = vtk ? &*vtk : nullptr;
    switch (m.analysis.type) {
      case model::AnalysisType::kStatic:
        outcome.exit_code = run_static(m, options, writer, vtk_writer, summary, start);
        break;
      case model::AnalysisType::kModal:
        outcome.exit_code = run_modal(m, options, writer, vtk_writer, summary, start);
        break;
      case model::AnalysisType::kBuckling:
        outcome.exit_code = run_buckling(m, options, writer, vtk_writer, summary, start);
        break;
      case model::AnalysisType::kDynamic:
        outcome.exit_code = run_dynamic(m, options, writer, vtk_writer, summary, start);
        break;
    }
    outcome.message = summary.message;
  } catch (const std::exception& e) {
    std::cerr << "flexdyn: " << e.what() << '\n';
    outcome.exit_code = kExitSolverFailed;
    outcome.message = e.what();
  }
  return outcome;
}

}  // namespace flexdyn
