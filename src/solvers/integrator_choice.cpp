#include "flexdyn/solvers/integrator_choice.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "flexdyn/solvers/modal_solver.hpp"

namespace flexdyn::solvers {

namespace {

/// Modes asked of the modal estimate: enough to pass a free structure's six rigid-body modes.
constexpr int kEstimateModes = 8;

/// Samples of each time function over the run for its time scale.
constexpr int kTimeSamples = 2000;
/// Implicit steps per time scale of a load or prescribed motion.
constexpr double kStepsPerLoadScale = 10.0;

/// The shortest time over which a load's scale or a prescribed motion changes by its whole range:
/// range / largest slope of kTimeSamples samples on [0, t_end] (a hat pulse of height 1 over 2
/// time units: 1; sin(w t): 2 / w). Infinite when every function is constant.
double load_time_scale(const model::Model& m, double t_end) {
  double scale = std::numeric_limits<double>::infinity();
  const auto visit = [&](const model::TimeFunction& f) {
    const double dt = t_end / kTimeSamples;
    double lo = f(0.0), hi = lo, slope = 0.0, last = lo;
    for (int k = 1; k <= kTimeSamples; ++k) {
      const double v = f(k * dt);
      if (!std::isfinite(v)) return;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      slope = std::max(slope, std::abs(v - last) / dt);
      last = v;
    }
    if (slope > 0.0 && hi > lo) scale = std::min(scale, (hi - lo) / slope);
  };
  for (const model::Load& l : m.loads) visit(l.scale);
  for (const model::Joint& j : m.joints)
    if (j.drive) visit(*j.drive);
  for (const model::Prescribed& p : m.prescribed) {
    for (const auto& d : p.displacement)
      if (d) visit(*d);
    if (p.rotation) visit(p.rotation->angle);
  }
  return scale;
}

/// The lowest flexible mode among the lowest `count` modes of `sys`, or 0.
double lowest_flexible_mode(const LinearizedSystem& sys, int count) {
  const EigenReport eig = lowest_modes(sys, std::min(count, static_cast<int>(sys.k.rows())));
  if (!eig.ok) return 0.0;
  for (const LinearMode& m : eig.modes)
    if (!m.rigid && m.omega > 0.0) return m.omega;
  return 0.0;
}

/// The parts of the model that its elements join (a node without elements is a part of its
/// own).
int connected_parts(const model::Model& m) {
  std::vector<int> parent(m.nodes.size());
  for (std::size_t n = 0; n < parent.size(); ++n) parent[n] = static_cast<int>(n);
  const auto root = [&](int n) {
    while (parent[n] != n) n = parent[n] = parent[parent[n]];
    return n;
  };
  for (const model::Element& e : m.elements) parent[root(e.node_i)] = root(e.node_j);
  int parts = 0;
  for (int n = 0; n < static_cast<int>(parent.size()); ++n) parts += root(n) == n;
  return parts;
}

/// The joints' equations G z = 0 (drives included) as stiff springs on the linearized system:
/// K + G^T D G, with D the largest diagonal entry of K among the translations for an equation on
/// positions (a row that touches a translation) and among the rotations for one on angles. The
/// springs are as stiff as the stiffest element, so the mechanism's lowest modes, far softer,
/// are those of the constrained system to the ratio of the two stiffnesses, and no mode of the
/// springs is among the lowest. The eigensolver has no constraints; this keeps its problem.
void add_joint_springs(const system::Structure& s, LinearizedSystem& sys) {
  system::Vector phi;
  system::SparseMatrix g;
  s.constraints(s.initial_poses(), 0.0, phi, g);
  double k_translation = 0.0, k_rotation = 0.0;
  for (int i = 0; i < sys.k.rows(); ++i) {
    double& k_max = sys.translation[i] ? k_translation : k_rotation;
    k_max = std::max(k_max, std::abs(sys.k.coeff(i, i)));
  }
  const system::SparseMatrix gt = g.transpose();  // column i: equation i
  system::Vector d = system::Vector::Constant(g.rows(), k_rotation);
  for (int row = 0; row < gt.cols(); ++row)
    for (system::SparseMatrix::InnerIterator it(gt, row); it; ++it)
      if (sys.translation[it.row()]) d[row] = k_translation;
  sys.k = sys.k + system::SparseMatrix(gt * d.asDiagonal() * g);
}

/// The lowest flexible natural frequency of the model linearized about its initial state, or 0.
/// Joints enter as stiff springs (add_joint_springs), their spring elements by their stiffness.
/// A part of a mechanism moves freely when no spring or drive holds its joints: its zero modes
/// (six per part less one per joint equation) are skipped with the rigid-body ones.
double lowest_flexible_frequency(const system::Structure& s, const system::DynamicSystem& inertia) {
  if (s.free_dof_count() == 0 || s.element_count() == 0) return 0.0;
  LinearizedSystem sys = linearize(s, inertia, s.initial_poses(), 0.0, SpinState{});
  if (s.constraint_count() == 0) return lowest_flexible_mode(sys, kEstimateModes);
  add_joint_springs(s, sys);
  const int free_motions = 6 * connected_parts(s.model()) - s.constraint_count();
  return lowest_flexible_mode(sys, std::max(kEstimateModes, free_motions + 2));
}
}  // namespace

IntegratorChoice estimate_integrators(const system::Structure& s,
                                      const system::DynamicSystem& inertia,
                                      const DynamicSettings& settings) {
  IntegratorChoice c;
  const double omega_max = inertia.highest_frequency_estimate();
  if (omega_max > 0.0) c.explicit_steps = settings.t_end * omega_max / kExplicitStabilityBound;
  c.lowest_frequency = lowest_flexible_frequency(s, inertia);
  if (c.lowest_frequency > 0.0) {
    double h = 2.0 * M_PI / c.lowest_frequency / kImplicitStepsPerPeriod;
    c.step_basis = fmt::format("{:.0f} per period of the lowest mode, {:.4g} rad per time unit",
                               kImplicitStepsPerPeriod, c.lowest_frequency);
    const double load_scale = load_time_scale(s.model(), settings.t_end);
    if (load_scale / kStepsPerLoadScale < h) {
      h = load_scale / kStepsPerLoadScale;
      c.step_basis = fmt::format("{:.0f} per time scale {:.4g} of the loads and prescribed motion",
                                 kStepsPerLoadScale, load_scale);
    }
    if (settings.max_step && *settings.max_step < h) {
      h = *settings.max_step;
      c.step_basis = "max_step";
    }
    h = std::min(h, settings.t_end);
    c.step = h;
    c.implicit_steps = std::ceil(settings.t_end / h);
  }
  return c;
}

IntegratorChoice choose_integrator(const system::Structure& s, const system::DynamicSystem& inertia,
                                   const DynamicSettings& settings) {
  IntegratorChoice c = estimate_integrators(s, inertia, settings);
  if (settings.fixed_step) {
    const double h = *settings.fixed_step;
    const double stable = c.explicit_steps > 0.0 ? settings.t_end / c.explicit_steps : h;
    c.step = h;
    c.step_given = true;
    c.implicit_steps = std::ceil(settings.t_end / h);
    if (h <= stable) {
      c.integrator = TimeIntegrator::kVerner;
      c.reason =
          fmt::format("the given step {:.3g} is within the explicit stable step {:.3g}", h, stable);
    } else {
      c.integrator = TimeIntegrator::kEsdirk;
      c.reason = fmt::format(
          "the given step {:.3g} exceeds the explicit stable step {:.3g}: implicit", h, stable);
    }
    return c;
  }
  if (c.implicit_steps > 0.0 && c.explicit_steps > kImplicitStepCost * c.implicit_steps) {
    c.integrator = TimeIntegrator::kEsdirk;
    c.reason = fmt::format(
        "stiff: the explicit stable step needs ~{:.3g} steps, the implicit step {:.3g} ({}) "
        "{:.3g} steps, ~{:.2g} times cheaper",
        c.explicit_steps, *c.step, c.step_basis, c.implicit_steps,
        c.explicit_steps / (kImplicitStepCost * c.implicit_steps));
    return c;
  }
  c.integrator = TimeIntegrator::kVerner;
  c.step.reset();
  if (c.explicit_steps == 0.0)
    c.reason = "no elastic element: no stability limit on the explicit step";
  else if (c.implicit_steps == 0.0)
    c.reason = "no flexible mode to set an implicit step";
  else
    c.reason = fmt::format(
        "not stiff: the explicit stable step needs ~{:.3g} steps, an implicit run {:.3g} steps "
        "of {:.0f} times the cost",
        c.explicit_steps, c.implicit_steps, kImplicitStepCost);
  return c;
}

}  // namespace flexdyn::solvers
