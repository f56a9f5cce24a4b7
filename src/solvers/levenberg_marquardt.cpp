// Levenberg-Marquardt statics, the paper's method (section 6: IMSL DNEQNF). The unknowns of one
// load increment are the displacements from the increment's start and the rotation parameters
// of each node relative to its orientation there: R = R_base C(p), with p the modified
// Rodrigues vector (eq A7) or the vector part of the Euler parameters (eps4 = sqrt(1 - |eps|^2),
// the Euler-parameter form of A7). Re-basing after every converged increment keeps p far from
// the 180-degree singularity, so rotations pass any number of full turns as long as no node
// turns by more than about 180 degrees within one increment (the load stepping cuts an
// increment that fails).
//
// Three departures from a textbook Levenberg-Marquardt on |r|^2, each measured
// (docs/statics.md, "Levenberg-Marquardt"):
//
// - The Jacobian dr/dz is exact: the structure's tangent K (the derivative under the update
//   R <- R exp([dtheta x])) times dtheta/dz, from the rate matrices of eq (12) (Rodrigues) and of
//   eq (10) (Euler parameters). The paper's difference quotients cost 12 residuals per colour
//   of the node graph and are accurate to ~1e-6 of the stiffest terms.
// - The merit is the length of the Newton correction at the iterate, |D J(z)^-1 r(z)| (D: the
//   model's size for translations, 1 for the parameters), not |r|. For stiff beams under large
//   rotation a good Gauss-Newton step stretches the stiff axis along the tangent of the rotation
//   (the next step repairs it), so |r|, dominated by terms EA L^2 / EI times the bending ones,
//   grows by orders of magnitude at that step, and so does the natural level function
//   |J_k^-1 r(z)| of the previous Jacobian; a trust region on either rejects the step and
//   creeps along the curved valley, with iteration counts that grow with EA L^2 / EI. The
//   Newton correction at the stretched state is short (it is the repair), and it does not
//   depend on how the equations are scaled. In this metric the linearised residual is g + dz
//   (g the Newton correction), so the Levenberg-Marquardt step of damping mu is
//   dz = -g / (1 + mu): the Gauss-Newton step for mu = 0, shorter along it otherwise; mu follows
//   the ratio of the actual to the predicted reduction (Nielsen's update).
// - Gauss-Newton steps may raise the merit a few times in a row (the watchdog of Chamberlain,
//   Powell, Lemarechal and Pedersen, Math. Programming Study 16, 1982): Newton's iterates for a
//   tip-loaded bend wander before they converge. When none of kWatchdogSteps full steps reaches
//   a new best merit, the search returns to the best iterate and goes on monotonically, with
//   damping, until it finds a better one.

#include <fmt/format.h>

#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>

#include "flexdyn/rotations/parameters.hpp"
#include "flexdyn/rotations/so3.hpp"
#include "flexdyn/solvers/static_solver.hpp"

namespace flexdyn::solvers {

namespace {

using system::Mat3;
using system::Vec3;
using system::Vector;

/// A trial whose ratio of actual to predicted reduction is below this is rejected.
constexpr double kAcceptRatio = 1.0e-4;
/// The first step is the Gauss-Newton step (mu = 0); a rejection starts the damping here.
constexpr double kFirstDamping = 1.0e-3;
/// A damping this large means steps of 1e-12 of the Gauss-Newton step: give up.
constexpr double kLargestDamping = 1.0e12;
/// Full Gauss-Newton steps may raise the merit this many times in a row before the search
/// returns to the best iterate (the watchdog).
constexpr int kWatchdogSteps = 6;

/// C(p): eq (A7) for the Rodrigues vector, its Euler-parameter form with eps4 = sqrt(1 - |eps|^2).
Mat3 rotation_of_parameters(const Vec3& p, model::RotationParameters kind) {
  if (kind == model::RotationParameters::kEuler)
    return rotations::rotation_from_euler<double>(
        {p, std::sqrt(std::max(0.0, 1.0 - p.squaredNorm()))});
  return rotations::rotation_from_rodrigues<double>(p);
}

/// d theta / d p at p, with d theta the rotation increment in the current node axes:
/// eq (12) for the Rodrigues vector, T^-1 = (I - [phi x] / 2) / (1 + |phi|^2 / 4); for the
/// vector part of the Euler parameters the inverse of eq (10), d eps = (eps4 I + [eps x]) d theta
/// / 2 (eps4 = sqrt(1 - |eps|^2) follows eps).
Mat3 rotation_increment_per_parameter(const Vec3& p, model::RotationParameters kind) {
  if (kind == model::RotationParameters::kEuler) {
    const double eps4 = std::sqrt(std::max(0.0, 1.0 - p.squaredNorm()));
    const Mat3 rate = 0.5 * (eps4 * Mat3::Identity() + rotations::skew<double>(p));
    return rate.inverse();
  }
  return rotations::rodrigues_rate_matrix_inverse<double>(p);
}

/// The unknowns z of one increment: displacements from the base and rotation parameters
/// relative to the base orientation, on the structure's free components.
class IncrementChart {
 public:
  IncrementChart(const system::Structure& s, const system::Poses& base,
                 model::RotationParameters kind)
      : s_(s), base_(base), kind_(kind) {
    double size = 0.0;
    for (const auto& x : base.x) size = std::max(size, x.norm());
    length_scale_ = std::max(size, 1.0);
  }

  double length_scale() const { return length_scale_; }

  /// Euler parameters' vector parts must stay inside the unit ball (eps4 = sqrt(1 - |eps|^2)).
  bool in_domain(const Vector& z) const {
    if (kind_ != model::RotationParameters::kEuler) return true;
    for (int n = 0; n < s_.node_count(); ++n) {
      Vec3 par;
      if (rotation_parameters(n, z, par) && !(par.squaredNorm() < 1.0)) return false;
    }
    return true;
  }

  system::Poses poses_of(const Vector& z) const {
    system::Poses p = base_;
    for (int n = 0; n < s_.node_count(); ++n) {
      Vec3 par;
      if (!rotation_parameters(n, z, par)) {
        for (int c = 0; c < 3; ++c)
          if (s_.dof(n, c) >= 0) p.x[n](c) += z(s_.dof(n, c));
        continue;
      }
      for (int c = 0; c < 3; ++c)
        if (s_.dof(n, c) >= 0) p.x[n](c) += z(s_.dof(n, c));
      p.r[n] = base_.r[n] * rotation_of_parameters(par, kind_);
    }
    return p;
  }

  /// J = dr/dz = K (d theta / d z) with K the tangent at poses_of(z). For a node with one held
  /// rotation component the parameter increment turns it about the held axis as well, which K
  /// (free columns only) does not see: J is then approximate in that node's columns, and
  /// convergence there linear (a hinge, two held components, stays exact: both d theta and d p
  /// lie along the free axis).
  void jacobian(const Vector& z, const system::SparseMatrix& k, system::SparseMatrix& j) const {
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(3 * z.size());
    for (int n = 0; n < s_.node_count(); ++n) {
      for (int c = 0; c < 3; ++c)
        if (s_.dof(n, c) >= 0) t.emplace_back(s_.dof(n, c), s_.dof(n, c), 1.0);
      Vec3 par;
      if (!rotation_parameters(n, z, par)) continue;
      const Mat3 d = rotation_increment_per_parameter(par, kind_);
      for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col)
          if (s_.dof(n, 3 + row) >= 0 && s_.dof(n, 3 + col) >= 0)
            t.emplace_back(s_.dof(n, 3 + row), s_.dof(n, 3 + col), d(row, col));
    }
    system::SparseMatrix map(z.size(), z.size());
    map.setFromTriplets(t.begin(), t.end());
    j = k * map;
  }

 private:
  /// The node's rotation parameters in z (held components 0); false when all are held.
  bool rotation_parameters(int n, const Vector& z, Vec3& par) const {
    par.setZero();
    bool turned = false;
    for (int c = 0; c < 3; ++c)
      if (s_.dof(n, 3 + c) >= 0) {
        par(c) = z(s_.dof(n, 3 + c));
        turned = true;
      }
    return turned;
  }

  const system::Structure& s_;
  system::Poses base_;
  model::RotationParameters kind_;
  double length_scale_ = 1.0;
};

/// One iterate: poses, residual, and the Newton correction J^-1 r through the exact Jacobian at
/// the iterate itself.
struct Iterate {
  Vector z;
  system::Poses poses;
  Vector r;
  Vector correction;  // g = J^-1 r: the Gauss-Newton step from here is -g
  double scaled_residual = 0.0;
  double merit = 0.0;   // |D g|^2
  bool usable = false;  // finite, with a regular Jacobian
};

/// Residuals, exact Jacobians and their factors at the iterates of one increment.
class Linearizer {
 public:
  Linearizer(const system::Structure& s, double factor, const IncrementChart& chart)
      : s_(s), factor_(factor), chart_(chart), weight_(Vector::Ones(s.free_dof_count())) {
    for (int n = 0; n < s.node_count(); ++n)
      for (int c = 0; c < 3; ++c)
        if (s.dof(n, c) >= 0) weight_(s.dof(n, c)) = 1.0 / chart.length_scale();
  }

  /// |D v|^2: translations in units of the model's size, rotation parameters as they are.
  double metric(const Vector& v) const {
    return (weight_.array() * v.array()).matrix().squaredNorm();
  }

  Iterate at(const Vector& z) {
    Iterate it;
    it.z = z;
    it.poses = chart_.poses_of(z);
    it.scaled_residual = scaled_residual(s_, it.poses, factor_, it.r);
    if (!std::isfinite(it.r.squaredNorm()) || !chart_.in_domain(z)) return it;
    Vector r;
    double force_scale = 0.0;
    s_.residual_and_tangent(it.poses, factor_, r, k_, force_scale);
    chart_.jacobian(z, k_, j_);
    if (!analysed_) {
      lu_.analyzePattern(j_);
      analysed_ = true;
    }
    lu_.factorize(j_);
    if (lu_.info() != Eigen::Success) return it;
    it.correction = lu_.solve(it.r);
    it.merit = metric(it.correction);
    it.usable = std::isfinite(it.merit);
    return it;
  }

 private:
  const system::Structure& s_;
  double factor_;
  const IncrementChart& chart_;
  Vector weight_;
  system::SparseMatrix k_, j_;
  Eigen::SparseLU<system::SparseMatrix> lu_;
  bool analysed_ = false;
};

}  // namespace

system::Poses levenberg_marquardt_poses(const system::Structure& structure,
                                        const system::Poses& base,
                                        model::RotationParameters parameters, const Vector& z) {
  return IncrementChart(structure, base, parameters).poses_of(z);
}

void levenberg_marquardt_jacobian(const system::Structure& structure, double factor,
                                  const system::Poses& base, model::RotationParameters parameters,
                                  const Vector& z, system::SparseMatrix& j) {
  const IncrementChart chart(structure, base, parameters);
  Vector r;
  system::SparseMatrix k;
  double force_scale = 0.0;
  structure.residual_and_tangent(chart.poses_of(z), factor, r, k, force_scale);
  chart.jacobian(z, k, j);
}

IncrementReport levenberg_marquardt_solve(const system::Structure& structure, double factor,
                                          const StaticSettings& settings, system::Poses& poses) {
  IncrementReport report;
  report.factor = factor;
  const IncrementChart chart(structure, poses, settings.parameters);
  Linearizer linearizer(structure, factor, chart);
  Iterate current = linearizer.at(Vector::Zero(structure.free_dof_count()));
  report.residuals.push_back(current.scaled_residual);
  if (current.scaled_residual <= settings.tolerance) {
    report.converged = true;
    return report;
  }
  if (!current.usable) {
    report.reason =
        "levenberg-marquardt: the Jacobian is singular at the increment's start "
        "(a mechanism, or a buckling point hit exactly)";
    return report;
  }
  Iterate best = current;
  bool watchdog = true;  // full Gauss-Newton steps allowed to raise the merit for a while
  int since_best = 0;
  double mu = 0.0, growth = 2.0;
  while (report.iterations < settings.max_iterations) {
    ++report.iterations;
    Iterate trial = linearizer.at(current.z - current.correction / (1.0 + mu));
    if (const std::string limit = structure.kinematics_limit_violation(trial.poses);
        !limit.empty()) {
      report.reason = limit;
      report.kinematic_limit = true;
      return report;
    }
    // predicted: |D g|^2 - |D (g + dz)|^2 = |D g|^2 (1 - (mu / (1 + mu))^2)
    const double damped = mu / (1.0 + mu);
    const double predicted = current.merit * (1.0 - damped * damped);
    const double ratio = trial.usable ? (current.merit - trial.merit) / predicted : -1.0;
    const bool excursion = watchdog && mu == 0.0 && trial.usable && since_best < kWatchdogSteps;
    if (ratio > kAcceptRatio || excursion) {
      current = std::move(trial);
      report.residuals.push_back(current.scaled_residual);
      if (current.scaled_residual <= settings.tolerance) {
        poses = current.poses;
        report.converged = true;
        return report;
      }
      if (correction_at_roundoff(structure, current.poses, current.correction)) {
        // the Newton correction estimates the distance to the solution: exact to round-off even
        // if the residual of a very stiff model cannot reach the tolerance
        poses = current.poses;
        report.converged = true;
        report.at_roundoff = true;
        return report;
      }
      if (current.merit < best.merit) {
        best = current;
        since_best = 0;
        watchdog = true;
      } else {
        ++since_best;
      }
      if (ratio > kAcceptRatio) {
        // Nielsen's update: shrink the damping after a good step, keep it after a poor one
        mu *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * ratio - 1.0, 3));
        if (ratio > 0.75) mu = 0.0;  // the model fits: back to the Gauss-Newton step
        growth = 2.0;
      }
      continue;
    }
    if (watchdog && since_best > 0) {
      // the excursion found nothing better: back to the best iterate, monotone from there
      current = best;
      watchdog = false;
      since_best = 0;
      mu = kFirstDamping;
      growth = 2.0;
      continue;
    }
    watchdog = false;
    mu = mu == 0.0 ? kFirstDamping : mu * growth;
    growth *= 2.0;
    if (mu > kLargestDamping) {
      report.reason = fmt::format(
          "levenberg-marquardt: no step reduces the Newton-correction norm (scaled residual "
          "{:.3e})",
          current.scaled_residual);
      return report;
    }
  }
  report.reason = fmt::format("no convergence in {} iterations (scaled residual {:.3e})",
                              settings.max_iterations, current.scaled_residual);
  return report;
}

}  // namespace flexdyn::solvers
