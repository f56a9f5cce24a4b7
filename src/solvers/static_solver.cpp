#include "flexdyn/solvers/static_solver.hpp"

#include <fmt/format.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>

namespace flexdyn::solvers {

namespace {

/// Newton takes full steps: for beams under large rotation the first predictor stretches the
/// stiff axis and the residual norm grows by orders of magnitude before quadratic convergence
/// (a straight cantilever rolls into a full circle in 2 iterations, growing |r| 3600-fold in
/// between), so a norm-decrease line search would only slow it down. The step is halved only
/// when the trial residual is not finite or grows beyond this factor; increments that still
/// fail are cut by the load stepping.
constexpr double kResidualGrowthLimit = 1.0e8;
constexpr int kLineSearchHalvings = 10;
/// A pivot of the LDL^T factors below this fraction of the largest marks a free motion (round-off
/// of a singular matrix leaves ~1e-16; the softest held motions of slender beams stay far above).
constexpr double kFreeMotionPivot = 1.0e-13;

double norm_of_held(const system::Structure& s, const system::Vector& r_full) {
  double sum = 0.0;
  for (int n = 0; n < s.node_count(); ++n)
    for (int c = 0; c < 6; ++c)
      if (s.dof(n, c) < 0) sum += r_full(6 * n + c) * r_full(6 * n + c);
  return std::sqrt(sum);
}

/// The residual's scale: the larger of the applied loads and the reactions.
double residual_scale(const system::Structure& s, const system::Poses& poses, double factor,
                      const system::Vector& r_full) {
  system::Vector f_ext;
  s.applied_loads(poses, factor, f_ext);
  double joint_forces = 0.0;
  if (s.constraint_count() > 0) {
    system::Vector f = system::Vector::Zero(6 * s.node_count());
    s.joints().add_constraint_forces(poses, factor, poses.multipliers, f);
    s.joints().add_spring_forces(poses, {}, f);
    joint_forces = f.norm();
  }
  return std::max({f_ext.norm(), norm_of_held(s, r_full), joint_forces, 1e-300});
}

}  // namespace

bool correction_at_roundoff(const system::Structure& s, const system::Poses& poses,
                            const system::Vector& delta) {
  double size = 1.0;
  for (const auto& x : poses.x) size = std::max(size, x.norm());
  for (int n = 0; n < s.node_count(); ++n)
    for (int c = 0; c < 6; ++c) {
      const int d = s.dof(n, c);
      if (d >= 0 && std::abs(delta(d)) > kRoundoffCorrection * (c < 3 ? size : 1.0)) return false;
    }
  return true;
}

StaticSettings static_settings(const model::Model& model) {
  StaticSettings s;
  s.steps = model.analysis.steps;
  s.solver = model.analysis.solver;
  s.parameters = model.rotation_parameters;
  s.tolerance = model.analysis.tolerance;
  s.max_iterations = model.analysis.max_iterations;
  return s;
}

double scaled_residual(const system::Structure& structure, const system::Poses& poses,
                       double factor, system::Vector& r_free) {
  system::Vector r_full;
  structure.residual(poses, factor, r_free, &r_full);
  return r_free.norm() / residual_scale(structure, poses, factor, r_full);
}

namespace {

/// Records the scaled residual of Newton's iteration `it`; true when the solve ends there:
/// converged, not finite, or out of iterations (the reason set).
bool finished(double res, int it, const StaticSettings& settings, IncrementReport& report) {
  report.residuals.push_back(res);
  if (!std::isfinite(res)) {
    report.reason = "the residual is not finite";
    return true;
  }
  if (res <= settings.tolerance) {
    report.converged = true;
    return true;
  }
  if (it >= settings.max_iterations) {
    report.reason = fmt::format("no convergence in {} iterations (scaled residual {:.3e})",
                                settings.max_iterations, res);
    return true;
  }
  return false;
}

/// The saddle-point matrix of Newton with joints, [K_T -G^T; G 0] (K_T with the multipliers'
/// and springs' terms), unknowns (dz, dlambda).
system::SparseMatrix saddle_point_matrix(const system::SparseMatrix& k,
                                         const system::SparseMatrix& g) {
  const int n = static_cast<int>(k.rows()), m = static_cast<int>(g.rows());
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(k.nonZeros() + 2 * g.nonZeros());
  for (int c = 0; c < k.outerSize(); ++c)
    for (system::SparseMatrix::InnerIterator it(k, c); it; ++it)
      t.emplace_back(it.row(), it.col(), it.value());
  for (int c = 0; c < g.outerSize(); ++c)
    for (system::SparseMatrix::InnerIterator it(g, c); it; ++it) {
      t.emplace_back(n + it.row(), it.col(), it.value());
      t.emplace_back(it.col(), n + it.row(), -it.value());
    }
  system::SparseMatrix a(n + m, n + m);
  a.setFromTriplets(t.begin(), t.end());
  return a;
}

/// Largest |x| of the node positions, at least 1: the length scale of position-level checks.
double model_size(const system::Poses& poses) {
  double size = 1.0;
  for (const auto& x : poses.x) size = std::max(size, x.norm());
  return size;
}

/// Newton with joints: r(z) - G^T lambda = 0 and phi(z) = 0 solved together for the free dofs
/// and the multipliers (docs/joints.md). Converged when the scaled residual is within the
/// tolerance and every constraint equation within tolerance times the model size, or when the
/// correction is at round-off.
IncrementReport constrained_newton_solve(const system::Structure& structure, double factor,
                                         const StaticSettings& settings, system::Poses& poses) {
  IncrementReport report;
  report.factor = factor;
  const int n = structure.free_dof_count(), m = structure.constraint_count();
  if (poses.multipliers.size() != m) poses.multipliers = system::Vector::Zero(m);
  system::Vector r, r_full, phi, rhs(n + m), delta;
  system::SparseMatrix k, g;
  Eigen::SparseLU<system::SparseMatrix> lu;
  double force_scale = 0.0;
  const double size = model_size(poses);
  auto evaluate = [&](const system::Poses& p) {
    structure.residual_and_tangent(p, factor, r, k, force_scale, &r_full);
    structure.constraints(p, factor, phi, g);
  };
  auto scaled = [&](const system::Poses& p) {
    const double res = r.norm() / residual_scale(structure, p, factor, r_full);
    return std::max(res, phi.lpNorm<Eigen::Infinity>() / size);
  };
  evaluate(poses);
  for (int it = 0;; ++it) {
    const double res = scaled(poses);
    if (finished(res, it, settings, report)) return report;
    const system::SparseMatrix a = saddle_point_matrix(k, g);
    lu.analyzePattern(a);
    lu.factorize(a);
    if (lu.info() != Eigen::Success) {
      report.reason =
          "the tangent with the joint equations is singular (a mechanism, redundant joint "
          "equations, or a buckling point hit exactly)";
      return report;
    }
    rhs.head(n) = -r;
    rhs.tail(m) = -phi;
    delta = lu.solve(rhs);
    ++report.iterations;
    const system::Vector dz = delta.head(n);
    if (correction_at_roundoff(structure, poses, dz) &&
        phi.lpNorm<Eigen::Infinity>() <= kRoundoffCorrection * size) {
      structure.apply_increment(poses, dz, 1.0);
      poses.multipliers += delta.tail(m);
      report.converged = true;
      report.at_roundoff = true;
      return report;
    }
    const double norm = std::hypot(r.norm(), phi.norm());
    double alpha = 1.0;
    system::Poses trial;
    for (int h = 0; h <= kLineSearchHalvings; ++h, alpha *= 0.5) {
      trial = poses;
      structure.apply_increment(trial, dz, alpha);
      trial.multipliers += alpha * delta.tail(m);
      evaluate(trial);
      const double trial_norm = std::hypot(r.norm(), phi.norm());
      if (std::isfinite(trial_norm) && trial_norm <= kResidualGrowthLimit * norm) break;
    }
    poses = std::move(trial);
  }
}

/// A motion that nothing holds at the unloaded state, for a model with joints: the null space of
/// K0 + c G^T G (K0 the unloaded tangent with the springs, symmetric positive semi-definite;
/// c scales G^T G to K0), which is positive definite exactly when every motion that the joints
/// allow strains an element or a spring or meets a support. Returns a message naming the node
/// that moves most in that motion and the joints whose coordinates it turns, or empty.
std::string free_motion(const system::Structure& s) {
  const system::Poses p = s.initial_poses();
  system::Vector r, phi;
  system::SparseMatrix k, g;
  double force_scale = 0.0;
  s.residual_and_tangent(p, 0.0, r, k, force_scale);
  s.constraints(p, 0.0, phi, g);
  const system::SparseMatrix gtg = g.transpose() * g;
  const double k_max = std::max(k.coeffs().cwiseAbs().maxCoeff(), 1e-300);
  const double g_max = gtg.nonZeros() > 0 ? gtg.coeffs().cwiseAbs().maxCoeff() : 1.0;
  const system::SparseMatrix a = system::SparseMatrix(k + (k_max / g_max) * gtg);
  Eigen::SimplicialLDLT<system::SparseMatrix> ldlt(a);
  if (ldlt.info() != Eigen::Success) return {};
  const system::Vector d = ldlt.vectorD();
  const double d_max = d.cwiseAbs().maxCoeff();
  if (d.minCoeff() > kFreeMotionPivot * d_max) return {};
  // the free motion by inverse iteration on the slightly shifted matrix
  system::SparseMatrix shifted = a;
  for (int i = 0; i < shifted.rows(); ++i) shifted.coeffRef(i, i) += kFreeMotionPivot * d_max;
  Eigen::SimplicialLDLT<system::SparseMatrix> inverse(shifted);
  system::Vector x = system::Vector::Ones(a.rows());
  for (int it = 0; it < 4; ++it) x = inverse.solve(x).normalized();
  const double length = model_size(p);
  int node = -1;
  bool rotation = false;
  double largest = 0.0;
  for (int n = 0; n < s.node_count(); ++n)
    for (int c = 0; c < 6; ++c) {
      const int dof = s.dof(n, c);
      const double size = dof < 0 ? 0.0 : std::abs(x(dof)) * (c < 3 ? 1.0 : length);
      if (size > largest * (1.0 + 1e-9)) {
        largest = size;
        node = n;
        rotation = c >= 3;
      }
    }
  std::string joints;
  const model::Model& m = s.model();
  for (int j = 0; j < s.joints().joint_count(); ++j) {
    const joints::Joint& kernel = s.joints().kernel(j);
    if (!kernel.has_coordinate() || m.joints[j].drive || m.joints[j].spring) continue;
    const joints::Coordinate c = s.joints().coordinate(j, p, {}, false);
    double rate = 0.0;
    for (int side = 0; side < 2; ++side) {
      const int n = s.joints().node(j, side);
      if (n == model::kGround) continue;
      for (int comp = 0; comp < 6; ++comp)
        if (s.dof(n, comp) >= 0) rate += c.gradient(6 * side + comp) * x(s.dof(n, comp));
    }
    if (std::abs(rate) * (kernel.angular_coordinate() ? length : 1.0) > 1e-3 * largest)
      joints += fmt::format("{}'{}' ({})", joints.empty() ? "" : ", ", m.joints[j].id,
                            model::joint_type_name(m.joints[j].type));
  }
  std::string message = fmt::format(
      "the model is a mechanism: nothing holds it at its unloaded state; node '{}' is free to {}",
      node >= 0 ? m.nodes[node].id : std::string("?"), rotation ? "turn" : "move");
  if (!joints.empty())
    message += fmt::format(", through the joint coordinate of {} (no spring, no drive)", joints);
  return message + "; hold the free motion by a support, a joint spring or drive, or an element";
}

}  // namespace

IncrementReport newton_solve(const system::Structure& structure, double factor,
                             const StaticSettings& settings, system::Poses& poses) {
  if (structure.constraint_count() > 0)
    return constrained_newton_solve(structure, factor, settings, poses);
  IncrementReport report;
  report.factor = factor;
  system::Vector r, r_full, delta;
  system::SparseMatrix k;
  Eigen::SparseLU<system::SparseMatrix> lu;
  bool pattern_analyzed = false;
  double force_scale = 0.0;  // not needed here
  // r, r_full and k belong to `poses`: evaluated here first, then at each accepted trial state
  structure.residual_and_tangent(poses, factor, r, k, force_scale, &r_full);
  for (int it = 0;; ++it) {
    const double res = r.norm() / residual_scale(structure, poses, factor, r_full);
    if (finished(res, it, settings, report)) return report;
    if (!pattern_analyzed) {
      lu.analyzePattern(k);
      pattern_analyzed = true;
    }
    lu.factorize(k);
    if (lu.info() != Eigen::Success) {
      report.reason = "the tangent is singular (a mechanism, or a buckling point hit exactly)";
      return report;
    }
    delta = -lu.solve(r);
    ++report.iterations;
    if (correction_at_roundoff(structure, poses, delta)) {
      // the Newton correction estimates the distance to the solution: the state is exact to
      // round-off even if the residual of a very stiff model cannot reach the tolerance
      structure.apply_increment(poses, delta, 1.0);
      report.converged = true;
      report.at_roundoff = true;
      return report;
    }
    // The trial's residual and tangent are those of the next iteration once it is accepted (k
    // and r are no longer needed: lu holds the factors, r_norm the norm), so a full step, the
    // usual case, costs one evaluation.
    const double r_norm = r.norm();
    double alpha = 1.0;
    system::Poses trial;
    for (int h = 0; h <= kLineSearchHalvings; ++h, alpha *= 0.5) {
      trial = poses;
      structure.apply_increment(trial, delta, alpha);
      structure.residual_and_tangent(trial, factor, r, k, force_scale, &r_full);
      const double trial_norm = r.norm();
      if (std::isfinite(trial_norm) && trial_norm <= kResidualGrowthLimit * r_norm) break;
    }
    poses = std::move(trial);
    if (const std::string limit = structure.kinematics_limit_violation(poses); !limit.empty()) {
      report.reason = limit;
      report.kinematic_limit = true;
      return report;
    }
  }
}

StaticReport solve_static(const system::Structure& structure, const StaticSettings& settings,
                          system::Poses& poses, const StepObserver& observer) {
  StaticReport report;
  if (structure.constraint_count() > 0) {
    if (std::string free = free_motion(structure); !free.empty()) {
      report.ok = false;
      report.message = free;
      return report;
    }
  }
  system::Vector r_free, r_full;
  structure.residual(poses, 0.0, r_free, &r_full);
  if (observer) observer(0.0, poses, r_full);
  const double dlambda = 1.0 / settings.steps;
  double lambda = 0.0;
  const bool switching = settings.solver == model::StaticSolver::kLevenbergMarquardt &&
                         settings.parameters == model::RotationParameters::kSwitching;
  ParameterModes modes;
  if (switching) update_parameter_modes(structure, poses, modes);
  for (int step = 1; step <= settings.steps; ++step) {
    const double target = step == settings.steps ? 1.0 : step * dlambda;
    double increment = target - lambda;
    int cuts = 0;
    std::string limit_reason;  // a kinematic limit met by an attempt explains the failure best
    while (lambda < target) {
      if (settings.interrupt != nullptr && settings.interrupt->load(std::memory_order_relaxed)) {
        report.ok = false;
        report.interrupted = true;
        report.message = fmt::format("interrupted at load factor {}", lambda);
        return report;
      }
      const double next = std::min(target, lambda + increment);
      system::Poses trial = poses;
      IncrementReport inc =
          settings.solver == model::StaticSolver::kNewton
              ? newton_solve(structure, next, settings, trial)
              : levenberg_marquardt_solve(structure, next, settings, trial, modes);
      report.iterations += inc.iterations;
      const bool converged = inc.converged;
      const std::string reason = inc.reason;
      if (limit_reason.empty() && inc.kinematic_limit) limit_reason = reason;
      report.increments.push_back(std::move(inc));
      if (converged) {
        poses = std::move(trial);
        structure.joints().update_references(poses);
        lambda = next == target ? target : next;
        if (switching) report.parameter_switches += update_parameter_modes(structure, poses, modes);
        continue;
      }
      if (++cuts > settings.max_cuts) {
        report.ok = false;
        report.message = fmt::format("load step {} (factor {}) failed at factor {}: {}", step,
                                     target, next, limit_reason.empty() ? reason : limit_reason);
        return report;
      }
      ++report.cuts;
      increment *= 0.5;
    }
    structure.residual(poses, target, r_free, &r_full);
    ++report.converged_steps;
    if (observer) observer(target, poses, r_full);
  }
  return report;
}

}  // namespace flexdyn::solvers
