#include "flexdyn/solvers/static_solver.hpp"

#include <fmt/format.h>

#include <Eigen/SparseLU>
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
  return std::max({f_ext.norm(), norm_of_held(s, r_full), 1e-300});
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

IncrementReport newton_solve(const system::Structure& structure, double factor,
                             const StaticSettings& settings, system::Poses& poses) {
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
    report.residuals.push_back(res);
    if (!std::isfinite(res)) {
      report.reason = "the residual is not finite";
      return report;
    }
    if (res <= settings.tolerance) {
      report.converged = true;
      return report;
    }
    if (it >= settings.max_iterations) {
      report.reason = fmt::format("no convergence in {} iterations (scaled residual {:.3e})",
                                  settings.max_iterations, res);
      return report;
    }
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
