#include "run_linearized.hpp"

#include <fmt/format.h>

#include <iostream>
#include <optional>
#include <stdexcept>

#include "flexdyn/io/modal_writer.hpp"
#include "flexdyn/solvers/modal_solver.hpp"
#include "flexdyn/solvers/static_solver.hpp"
#include "flexdyn/system/dynamics.hpp"
#include "flexdyn/system/structure.hpp"

namespace flexdyn::app {

namespace {

/// A free-dof vector as one 6-vector per model node (held components 0).
std::vector<io::Vector6> node_shapes(const system::Structure& s, const system::Vector& shape) {
  std::vector<io::Vector6> out(s.node_count(), io::Vector6::Zero());
  for (int n = 0; n < s.node_count(); ++n)
    for (int c = 0; c < 6; ++c)
      if (s.dof(n, c) >= 0) out[n](c) = shape(s.dof(n, c));
  return out;
}

/// The ParaView file of one mode: the state it belongs to, with the shape as point data
/// mode_translation (global) and mode_rotation (node axes).
model::Frame mode_frame(const model::Frame& state, double index,
                        const std::vector<io::Vector6>& shape) {
  model::Frame f;
  f.time = index;
  f.nodes = state.nodes;
  model::PointVectors t{"mode_translation", {}}, r{"mode_rotation", {}};
  for (const io::Vector6& v : shape) {
    t.values.emplace_back(v.head<3>());
    r.values.emplace_back(v.tail<3>());
  }
  f.point_vectors = {std::move(t), std::move(r)};
  return f;
}

int fail(const std::string& message, io::ResultWriter& writer, model::RunSummary& summary,
         Clock::time_point start, int code = kExitSolverFailed) {
  summary.ok = false;
  summary.message = message;
  summary.wall_seconds = seconds_since(start);
  writer.write_summary(summary);
  std::cerr << "flexdyn: " << message << '\n';
  return code;
}

struct ModeRow {
  double rate;
  int mode;
  solvers::LinearMode m;
};

void print_modes(const std::vector<ModeRow>& rows, bool spin) {
  if (spin) fmt::print("{:>12} ", "rate");
  fmt::print("{:>5} {:>16} {:>16} {:>14}\n", "mode", "frequency", "omega", "damping_ratio");
  for (const ModeRow& row : rows) {
    if (spin) fmt::print("{:>12.6g} ", row.rate);
    fmt::print("{:>5} {:>16.9g} {:>16.9g} {:>14.6g}{}\n", row.mode, row.m.frequency, row.m.omega,
               row.m.damping_ratio, row.m.rigid ? "  rigid-body" : "");
  }
}

}  // namespace

int run_modal(const model::Model& m, const RunOptions& options, io::ResultWriter& writer,
              io::VtkWriter* vtk, model::RunSummary& summary, Clock::time_point start) {
  const system::Structure structure(m);
  std::optional<system::DynamicSystem> inertia;
  try {
    inertia.emplace(structure, m.rotation_parameters, m.inertia);
  } catch (const std::invalid_argument& e) {
    std::cerr << m.source_path << ": " << e.what() << '\n';
    return fail(e.what(), writer, summary, start, kExitBadInput);
  }
  const solvers::StaticSettings settings = solvers::static_settings(m);
  system::Poses poses = structure.initial_poses();
  double factor = 0.0;
  int static_iterations = 0;
  if (m.analysis.about == model::LinearizationState::kStatic) {
    const solvers::StaticReport r = solvers::solve_static(structure, settings, poses, nullptr);
    static_iterations += r.iterations;
    if (!r.ok) return fail("static equilibrium: " + r.message, writer, summary, start);
    factor = 1.0;
  }
  io::ModalWriter modal(m, writer.dir());
  std::optional<io::VtkWriter> mode_vtk;
  if (vtk) mode_vtk.emplace(m, writer.dir(), io::VtkSeries{"mode", "modes.pvd"});
  solvers::SpinState spin;
  if (m.analysis.spin) {
    spin.axis = m.analysis.spin->axis;
    spin.center = m.analysis.spin->center;
  }
  const std::vector<double> rates = m.analysis.spin ? m.analysis.spin->rates : std::vector{0.0};
  std::vector<ModeRow> rows;
  int eigen_iterations = 0;
  for (const double rate : rates) {
    solvers::SpinState next = spin;
    next.rate = rate;
    if (rate != spin.rate) {
      const solvers::IncrementReport r =
          solvers::solve_steady_spin(structure, *inertia, factor, spin, next, settings, poses);
      static_iterations += r.iterations;
      if (!r.converged) return fail(r.reason, writer, summary, start);
    }
    spin = next;
    system::Vector r_free, r_full;
    system::SparseMatrix k;
    double scale = 0.0;
    solvers::spin_residual_and_tangent(structure, *inertia, poses, factor, spin, r_free, k, scale,
                                       &r_full);
    model::Frame state = structure.make_frame(rate, poses, r_full);
    state.energy.strain = structure.strain_energy(poses);
    writer.write(state);
    if (vtk) vtk->write(state);
    const solvers::LinearizedSystem sys =
        solvers::linearize(structure, *inertia, poses, factor, spin);
    const solvers::EigenReport eig = solvers::lowest_modes(sys, m.analysis.modes);
    eigen_iterations += eig.iterations;
    if (!eig.ok)
      return fail(fmt::format("spin rate {}: {}", rate, eig.message), writer, summary, start);
    for (std::size_t j = 0; j < eig.modes.size(); ++j) {
      const solvers::LinearMode& mode = eig.modes[j];
      const std::vector<io::Vector6> shape = node_shapes(structure, mode.shape);
      const int number = static_cast<int>(j) + 1;
      modal.write_mode(rate, number, mode.frequency, mode.omega, mode.damping_ratio, shape);
      rows.push_back({rate, number, mode});
      if (mode_vtk) mode_vtk->write(mode_frame(state, static_cast<double>(rows.size()), shape));
    }
    if (options.progress && rates.size() > 1)
      std::cerr << fmt::format("\rspin rate {} ({} of {}), elapsed {:.2f} s", rate,
                               &rate - rates.data() + 1, rates.size(), seconds_since(start))
                << std::flush;
  }
  if (options.progress && rates.size() > 1) std::cerr << '\n';
  int rigid = 0;
  for (const ModeRow& row : rows) rigid += row.m.rigid ? 1 : 0;
  summary.dofs = structure.free_dof_count();
  summary.statistics = {{"modes", static_cast<double>(rows.size())},
                        {"rigid_body_modes", static_cast<double>(rigid)},
                        {"spin_rates", static_cast<double>(rates.size())},
                        {"iterations", static_cast<double>(static_iterations)},
                        {"eigen_iterations", static_cast<double>(eigen_iterations)}};
  summary.message = fmt::format("{} modes", rows.size());
  if (m.analysis.spin) summary.message += fmt::format(" at {} spin rates", rates.size());
  summary.wall_seconds = seconds_since(start);
  if (vtk) vtk->flush();
  if (mode_vtk) mode_vtk->flush();
  writer.write_summary(summary);
  if (!options.quiet) {
    fmt::print("{}: modal, {} nodes, {} elements, {} dofs; {}; {:.3f} s\n",
               m.title.empty() ? m.source_path : m.title, m.nodes.size(), m.elements.size(),
               structure.free_dof_count(), summary.message, summary.wall_seconds);
    print_modes(rows, m.analysis.spin.has_value());
    fmt::print("results in {}\n", writer.dir().string());
  }
  return kExitOk;
}

int run_buckling(const model::Model& m, const RunOptions& options, io::ResultWriter& writer,
                 io::VtkWriter* vtk, model::RunSummary& summary, Clock::time_point start) {
  const system::Structure structure(m);
  const solvers::StaticSettings settings = solvers::static_settings(m);
  model::Frame last;
  const auto observer = [&](double factor, const system::Poses& p, const system::Vector& r_full) {
    last = structure.make_frame(factor, p, r_full);
    last.energy.strain = structure.strain_energy(p);
    writer.write(last);
    if (vtk) vtk->write(last);
  };
  solvers::BucklingReport report;
  if (m.analysis.buckling_method == model::BucklingMethod::kLinear) {
    const system::Poses reference = structure.initial_poses();
    system::Vector r_free, r_full;
    structure.residual(reference, 0.0, r_free, &r_full);
    observer(0.0, reference, r_full);
    report = solvers::linear_buckling(structure, m.analysis.modes);
  } else {
    report = solvers::nonlinear_buckling(structure, settings, observer);
  }
  summary.dofs = structure.free_dof_count();
  summary.statistics = {{"modes", static_cast<double>(report.modes.size())},
                        {"iterations", static_cast<double>(report.static_iterations)},
                        {"tangent_evaluations", static_cast<double>(report.tangent_evaluations)}};
  if (vtk) vtk->flush();
  if (!report.ok) return fail(report.message, writer, summary, start);
  io::ModalWriter modal(m, writer.dir());
  std::optional<io::VtkWriter> mode_vtk;
  if (vtk) mode_vtk.emplace(m, writer.dir(), io::VtkSeries{"mode", "modes.pvd"});
  for (std::size_t j = 0; j < report.modes.size(); ++j) {
    const std::vector<io::Vector6> shape = node_shapes(structure, report.modes[j].shape);
    modal.write_buckling_mode(static_cast<int>(j) + 1, report.modes[j].load_factor, shape);
    if (mode_vtk) mode_vtk->write(mode_frame(last, static_cast<double>(j + 1), shape));
  }
  if (mode_vtk) mode_vtk->flush();
  summary.message = fmt::format("{} buckling modes ({})", report.modes.size(),
                                m.analysis.buckling_method == model::BucklingMethod::kLinear
                                    ? "linearized about the reference"
                                    : "along the nonlinear static path");
  summary.wall_seconds = seconds_since(start);
  writer.write_summary(summary);
  if (!options.quiet) {
    fmt::print("{}: buckling, {} nodes, {} elements, {} dofs; {}; {:.3f} s\n",
               m.title.empty() ? m.source_path : m.title, m.nodes.size(), m.elements.size(),
               structure.free_dof_count(), summary.message, summary.wall_seconds);
    fmt::print("{:>5} {:>18}\n", "mode", "load_factor");
    for (std::size_t j = 0; j < report.modes.size(); ++j)
      fmt::print("{:>5} {:>18.10g}\n", j + 1, report.modes[j].load_factor);
    fmt::print("results in {}\n", writer.dir().string());
  }
  return kExitOk;
}

}  // namespace flexdyn::app
