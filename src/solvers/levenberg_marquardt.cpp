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
#include "flexdyn/system/dynamics.hpp"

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

/// How one node's rotation enters the unknowns of an increment.
enum class NodeChart {
  kFixed,               // every rotation component held
  kIncrementRodrigues,  // R = R_start C(phi), eq (A7)
  kIncrementEuler,      // R = R_start C(eps, sqrt(1 - |eps|^2))
  kTotalRodrigues,      // `switching`: R = R0 C(phi), phi the total Rodrigues vector
  kTotalEuler,  // `switching`: R = R0 C(q / |q|), four Euler parameters, |q| = 1 an equation
};

/// d theta / d p at p, with d theta the rotation increment in the current node axes:
/// eq (12) for the Rodrigues vector, T^-1 = (I - [phi x] / 2) / (1 + |phi|^2 / 4); for the
/// vector part of the Euler parameters the inverse of eq (10), d eps = (eps4 I + [eps x]) d theta
/// / 2 (eps4 = sqrt(1 - |eps|^2) follows eps).
Mat3 rotation_increment_per_parameter(const Vec3& p, NodeChart chart) {
  if (chart == NodeChart::kIncrementEuler) {
    const double eps4 = std::sqrt(std::max(0.0, 1.0 - p.squaredNorm()));
    const Mat3 rate = 0.5 * (eps4 * Mat3::Identity() + rotations::skew<double>(p));
    return rate.inverse();
  }
  return rotations::rodrigues_rate_matrix_inverse<double>(p);
}

/// The unknowns z of one increment on the structure's free components: displacements from the
/// increment's start, and per node the rotation parameters of its chart. A node on the
/// `switching` Euler chart has a fourth unknown eps4 (at free_dof_count() + k) and a fourth
/// equation |q|^2 - 1 = 0, which fixes the length of q that the rotation C(q / |q|) cannot see.
class IncrementChart {
 public:
  IncrementChart(const system::Structure& s, const system::Poses& base,
                 model::RotationParameters kind, const ParameterModes& modes)
      : s_(s), base_(base), chart_(s.node_count()), extra_(s.node_count(), -1) {
    double size = 0.0;
    for (const auto& x : base.x) size = std::max(size, x.norm());
    length_scale_ = std::max(size, 1.0);
    unknowns_ = s.free_dof_count();
    for (int n = 0; n < s.node_count(); ++n) {
      int free_rotations = 0;
      for (int c = 3; c < 6; ++c) free_rotations += s.dof(n, c) >= 0 ? 1 : 0;
      if (free_rotations == 0)
        chart_[n] = NodeChart::kFixed;
      else if (kind == model::RotationParameters::kEuler)
        chart_[n] = NodeChart::kIncrementEuler;
      else if (kind != model::RotationParameters::kSwitching || free_rotations < 3)
        chart_[n] = NodeChart::kIncrementRodrigues;  // partly held: components of the increment
      else if (!modes.empty() && modes[n])
        chart_[n] = NodeChart::kTotalEuler;
      else
        chart_[n] = NodeChart::kTotalRodrigues;
      if (chart_[n] == NodeChart::kTotalEuler) extra_[n] = unknowns_++;
    }
    // joints: their multipliers are unknowns too, their equations phi = 0 the last equations
    multipliers_ = unknowns_;
    unknowns_ += s.constraint_count();
  }

  double length_scale() const { return length_scale_; }
  int unknowns() const { return unknowns_; }
  /// Index of the first multiplier in z (== unknowns() without joints).
  int multipliers() const { return multipliers_; }

  /// z at the increment's start: zero displacements, the parameters of the start's rotation.
  Vector initial_unknowns() const {
    Vector z = Vector::Zero(unknowns_);
    for (int n = 0; n < s_.node_count(); ++n) {
      if (chart_[n] != NodeChart::kTotalRodrigues && chart_[n] != NodeChart::kTotalEuler) continue;
      const Mat3 total = s_.model().nodes[n].orientation.transpose() * base_.r[n];
      const rotations::EulerParameters q = rotations::euler_from_rotation(total);
      const Vec3 p =
          chart_[n] == NodeChart::kTotalEuler ? q.vec : rotations::rodrigues_from_euler(q);
      for (int c = 0; c < 3; ++c) z(s_.dof(n, 3 + c)) = p(c);
      if (extra_[n] >= 0) z(extra_[n]) = q.scalar;
    }
    const int m = unknowns_ - multipliers_;
    if (m > 0 && base_.multipliers.size() == m) z.tail(m) = base_.multipliers;
    return z;
  }

  /// The Euler chart's vector parts must stay inside the unit ball (eps4 = sqrt(1 - |eps|^2)).
  bool in_domain(const Vector& z) const {
    for (int n = 0; n < s_.node_count(); ++n)
      if (chart_[n] == NodeChart::kIncrementEuler && !(parameters(n, z).squaredNorm() < 1.0))
        return false;
    return true;
  }

  system::Poses poses_of(const Vector& z) const {
    system::Poses p = base_;
    for (int n = 0; n < s_.node_count(); ++n) {
      for (int c = 0; c < 3; ++c)
        if (s_.dof(n, c) >= 0) p.x[n](c) += z(s_.dof(n, c));
      const Vec3 par = parameters(n, z);
      const Mat3& r0 = s_.model().nodes[n].orientation;
      switch (chart_[n]) {
        case NodeChart::kFixed:
          break;
        case NodeChart::kIncrementRodrigues:  // eq (A7)
          p.r[n] = base_.r[n] * rotations::rotation_from_rodrigues<double>(par);
          break;
        case NodeChart::kIncrementEuler:  // eq (A7) in Euler parameters
          p.r[n] = base_.r[n] * rotations::rotation_from_euler<double>(
                                    {par, std::sqrt(std::max(0.0, 1.0 - par.squaredNorm()))});
          break;
        case NodeChart::kTotalRodrigues:
          p.r[n] = r0 * rotations::rotation_from_rodrigues<double>(par);
          break;
        case NodeChart::kTotalEuler: {
          const double e4 = z(extra_[n]);
          p.r[n] = r0 * (rotations::rotation_from_euler<double>({par, e4}) /
                         (par.squaredNorm() + e4 * e4));
          break;
        }
      }
    }
    if (unknowns_ > multipliers_) p.multipliers = z.tail(unknowns_ - multipliers_);
    return p;
  }

  /// The equations of z: the residual r (free components), then |q|^2 - 1 per Euler-chart node,
  /// then the joints' equations phi.
  Vector equations(const Vector& z, const Vector& r, const Vector& phi) const {
    if (unknowns_ == r.size()) return r;
    Vector e(unknowns_);
    e.head(r.size()) = r;
    e.tail(phi.size()) = phi;
    for (int n = 0; n < s_.node_count(); ++n)
      if (extra_[n] >= 0) {
        const double e4 = z(extra_[n]);
        e(extra_[n]) = parameters(n, z).squaredNorm() + e4 * e4 - 1.0;
      }
    return e;
  }

  /// J = d(equations)/dz: K (d theta / d z) with K the tangent at poses_of(z), and the rows
  /// 2 q^T of the normalisation. For a node with one held rotation component the parameter
  /// increment turns it about the held axis as well, which K (free columns only) does not see:
  /// J is then approximate in that node's columns, and convergence there linear (a hinge, two
  /// held components, stays exact: both d theta and d p lie along the free axis).
  /// With joints, the columns of the multipliers -G^T and the rows of their equations G (d theta /
  /// d z), G = d phi / d(free components) from Structure::constraints.
  void jacobian(const Vector& z, const system::SparseMatrix& k, const system::SparseMatrix& g,
                system::SparseMatrix& j) const {
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(4 * z.size());
    std::vector<Eigen::Triplet<double>> normalisation;
    for (int n = 0; n < s_.node_count(); ++n) {
      for (int c = 0; c < 3; ++c)
        if (s_.dof(n, c) >= 0) t.emplace_back(s_.dof(n, c), s_.dof(n, c), 1.0);
      if (chart_[n] == NodeChart::kFixed) continue;
      const Vec3 par = parameters(n, z);
      if (chart_[n] == NodeChart::kTotalEuler) {
        const double e4 = z(extra_[n]);
        const Eigen::Matrix<double, 3, 4> d =
            rotations::rotation_increment_per_euler_parameters({par, e4});
        for (int row = 0; row < 3; ++row) {
          for (int col = 0; col < 3; ++col)
            t.emplace_back(s_.dof(n, 3 + row), s_.dof(n, 3 + col), d(row, col));
          t.emplace_back(s_.dof(n, 3 + row), extra_[n], d(row, 3));
          normalisation.emplace_back(extra_[n], s_.dof(n, 3 + row), 2.0 * par(row));
        }
        normalisation.emplace_back(extra_[n], extra_[n], 2.0 * e4);
        continue;
      }
      const Mat3 d = rotation_increment_per_parameter(par, chart_[n]);
      for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col)
          if (s_.dof(n, 3 + row) >= 0 && s_.dof(n, 3 + col) >= 0)
            t.emplace_back(s_.dof(n, 3 + row), s_.dof(n, 3 + col), d(row, col));
    }
    system::SparseMatrix map(s_.free_dof_count(), unknowns_);
    map.setFromTriplets(t.begin(), t.end());
    if (unknowns_ == s_.free_dof_count()) {
      j = k * map;
      return;
    }
    const system::SparseMatrix top = k * map;
    for (int col = 0; col < top.outerSize(); ++col)
      for (system::SparseMatrix::InnerIterator it(top, col); it; ++it)
        normalisation.emplace_back(it.row(), it.col(), it.value());
    if (g.rows() > 0) {
      const system::SparseMatrix rows = g * map;
      for (int col = 0; col < rows.outerSize(); ++col)
        for (system::SparseMatrix::InnerIterator it(rows, col); it; ++it)
          normalisation.emplace_back(multipliers_ + it.row(), it.col(), it.value());
      for (int col = 0; col < g.outerSize(); ++col)
        for (system::SparseMatrix::InnerIterator it(g, col); it; ++it)
          normalisation.emplace_back(it.col(), multipliers_ + it.row(), -it.value());
    }
    j.resize(unknowns_, unknowns_);
    j.setFromTriplets(normalisation.begin(), normalisation.end());
  }

 private:
  /// The node's first three rotation unknowns in z (held components 0).
  Vec3 parameters(int n, const Vector& z) const {
    Vec3 par = Vec3::Zero();
    for (int c = 0; c < 3; ++c)
      if (s_.dof(n, 3 + c) >= 0) par(c) = z(s_.dof(n, 3 + c));
    return par;
  }

  const system::Structure& s_;
  system::Poses base_;
  std::vector<NodeChart> chart_;
  std::vector<int> extra_;  // index of eps4 in z, or -1
  int unknowns_ = 0;
  int multipliers_ = 0;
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
      : s_(s), factor_(factor), chart_(chart), weight_(Vector::Ones(chart.unknowns())) {
    for (int n = 0; n < s.node_count(); ++n)
      for (int c = 0; c < 3; ++c)
        if (s.dof(n, c) >= 0) weight_(s.dof(n, c)) = 1.0 / chart.length_scale();
    // the merit measures the motion: the multipliers' corrections (forces) are left out
    weight_.tail(chart.unknowns() - chart.multipliers()).setZero();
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
    s_.constraints(it.poses, factor_, phi_, g_);
    if (phi_.size() > 0)
      it.scaled_residual =
          std::max(it.scaled_residual, phi_.lpNorm<Eigen::Infinity>() / chart_.length_scale());
    if (!std::isfinite(it.r.squaredNorm()) || !chart_.in_domain(z)) return it;
    Vector r;
    double force_scale = 0.0;
    s_.residual_and_tangent(it.poses, factor_, r, k_, force_scale);
    chart_.jacobian(z, k_, g_, j_);
    if (!analysed_) {
      lu_.analyzePattern(j_);
      analysed_ = true;
    }
    lu_.factorize(j_);
    if (lu_.info() != Eigen::Success) return it;
    it.correction = lu_.solve(chart_.equations(z, it.r, phi_));
    it.merit = metric(it.correction);
    it.usable = std::isfinite(it.merit);
    return it;
  }

 private:
  const system::Structure& s_;
  double factor_;
  const IncrementChart& chart_;
  Vector weight_;
  system::SparseMatrix k_, j_, g_;
  Vector phi_;
  Eigen::SparseLU<system::SparseMatrix> lu_;
  bool analysed_ = false;
};

}  // namespace

int update_parameter_modes(const system::Structure& structure, const system::Poses& poses,
                           ParameterModes& modes) {
  if (modes.empty()) modes.assign(structure.node_count(), 0);
  // eps4 = |cos(theta / 2)| of the rotation from the initial orientation, at the thresholds
  static const double to_euler_eps4 = std::cos(system::kSwitchToEulerAngle / 2.0);
  static const double to_rodrigues_eps4 = std::cos(system::kSwitchToRodriguesAngle / 2.0);
  int switches = 0;
  for (int n = 0; n < structure.node_count(); ++n) {
    const Mat3 total = structure.model().nodes[n].orientation.transpose() * poses.r[n];
    const double eps4 = std::abs(rotations::euler_from_rotation(total).scalar);
    const bool euler = modes[n] ? !(eps4 > to_rodrigues_eps4) : eps4 < to_euler_eps4;
    if (euler != (modes[n] != 0)) ++switches;
    modes[n] = euler ? 1 : 0;
  }
  return switches;
}

Vector levenberg_marquardt_initial_unknowns(const system::Structure& structure,
                                            const system::Poses& base,
                                            model::RotationParameters parameters,
                                            const ParameterModes& modes) {
  return IncrementChart(structure, base, parameters, modes).initial_unknowns();
}

system::Poses levenberg_marquardt_poses(const system::Structure& structure,
                                        const system::Poses& base,
                                        model::RotationParameters parameters, const Vector& z,
                                        const ParameterModes& modes) {
  return IncrementChart(structure, base, parameters, modes).poses_of(z);
}

void levenberg_marquardt_jacobian(const system::Structure& structure, double factor,
                                  const system::Poses& base, model::RotationParameters parameters,
                                  const Vector& z, system::SparseMatrix& j,
                                  const ParameterModes& modes) {
  const IncrementChart chart(structure, base, parameters, modes);
  Vector r;
  system::SparseMatrix k;
  double force_scale = 0.0;
  const system::Poses p = chart.poses_of(z);
  structure.residual_and_tangent(p, factor, r, k, force_scale);
  system::SparseMatrix g;
  Vector phi;
  structure.constraints(p, factor, phi, g);
  chart.jacobian(z, k, g, j);
}

IncrementReport levenberg_marquardt_solve(const system::Structure& structure, double factor,
                                          const StaticSettings& settings, system::Poses& poses,
                                          const ParameterModes& modes) {
  IncrementReport report;
  report.factor = factor;
  const IncrementChart chart(structure, poses, settings.parameters, modes);
  Linearizer linearizer(structure, factor, chart);
  Iterate current = linearizer.at(chart.initial_unknowns());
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
