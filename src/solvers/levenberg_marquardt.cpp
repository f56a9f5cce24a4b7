// Levenberg-Marquardt statics, the paper's method (section 6: IMSL DNEQNF, a finite-difference
// Jacobian). The unknowns of one load increment are the displacements from the increment's
// start and the rotation parameters of each node relative to its orientation there:
// R = R_base C(p), with p the modified Rodrigues vector (eq A7) or the vector part of the Euler
// parameters (eps4 = sqrt(1 - |eps|^2), the Euler-parameter form of A7). Re-basing after every
// converged increment keeps p far from the 180-degree singularity, so rotations pass any number
// of full turns as long as no node turns by more than about 180 degrees within one increment
// (the load stepping cuts an increment that fails).
//
// The Jacobian is taken by central differences over groups of columns: two nodes whose
// neighbourhoods (nodes sharing an element) do not overlap never touch the same residual row,
// so one residual evaluation perturbs a whole colour of a distance-2 colouring at once. The cost
// of a Jacobian is then 12 x (number of colours) residuals, independent of the model size, and
// the step is solved by Eigen's sparse QR inside its MINPACK-derived LevenbergMarquardt.

#include <fmt/format.h>

#include <Eigen/SparseLU>
#include <Eigen/SparseQR>
#include <algorithm>
#include <cmath>
#include <unsupported/Eigen/LevenbergMarquardt>

#include "flexdyn/rotations/parameters.hpp"
#include "flexdyn/rotations/so3.hpp"
#include "flexdyn/solvers/static_solver.hpp"

namespace flexdyn::solvers {

namespace {

using system::Mat3;
using system::Vec3;
using system::Vector;

/// Central-difference steps: the error of a central difference is ~h^2 f''' + eps f / h, smallest
/// near h = eps^(1/3) ~ 6e-6 relative; lengths are scaled by the model's size.
constexpr double kRelativeStep = 6.0e-6;

/// C(p): eq (A7) for the Rodrigues vector, its Euler-parameter form with eps4 = sqrt(1 - |eps|^2).
Mat3 rotation_of_parameters(const Vec3& p, model::RotationParameters kind) {
  if (kind == model::RotationParameters::kEuler)
    return rotations::rotation_from_euler<double>(
        {p, std::sqrt(std::max(0.0, 1.0 - p.squaredNorm()))});
  return rotations::rotation_from_rodrigues<double>(p);
}

/// Greedy distance-2 colouring of the nodes over the element graph.
std::vector<int> distance2_colouring(const model::Model& m, int& colours) {
  const int n = static_cast<int>(m.nodes.size());
  std::vector<std::vector<int>> adj(n);
  for (const auto& e : m.elements) {
    adj[e.node_i].push_back(e.node_j);
    adj[e.node_j].push_back(e.node_i);
  }
  std::vector<int> colour(n, -1);
  std::vector<int> mark;
  colours = 0;
  for (int a = 0; a < n; ++a) {
    mark.assign(colours + 1, 0);
    for (int b : adj[a]) {
      if (colour[b] >= 0) mark[colour[b]] = 1;
      for (int c : adj[b])
        if (colour[c] >= 0) mark[colour[c]] = 1;
    }
    int c = 0;
    while (c < colours && mark[c]) ++c;
    colour[a] = c;
    colours = std::max(colours, c + 1);
  }
  return colour;
}

class IncrementFunctor : public Eigen::SparseFunctor<double, int> {
 public:
  IncrementFunctor(const system::Structure& s, double factor, const system::Poses& base,
                   model::RotationParameters kind)
      : Eigen::SparseFunctor<double, int>(s.free_dof_count(), s.free_dof_count()),
        s_(s),
        factor_(factor),
        base_(base),
        kind_(kind) {
    colour_ = distance2_colouring(s.model(), colours_);
    double size = 0.0;
    for (const auto& x : base.x) size = std::max(size, x.norm());
    length_scale_ = std::max(size, 1.0);
    neighbours_.resize(s.node_count());
    for (int n = 0; n < s.node_count(); ++n) neighbours_[n].push_back(n);
    for (const auto& e : s.model().elements) {
      neighbours_[e.node_i].push_back(e.node_j);
      neighbours_[e.node_j].push_back(e.node_i);
    }
  }

  system::Poses poses_of(const Vector& z) const {
    system::Poses p = base_;
    for (int n = 0; n < s_.node_count(); ++n) {
      Vec3 par = Vec3::Zero();
      bool turned = false;
      for (int c = 0; c < 3; ++c) {
        if (s_.dof(n, c) >= 0) p.x[n](c) += z(s_.dof(n, c));
        if (s_.dof(n, 3 + c) >= 0) {
          par(c) = z(s_.dof(n, 3 + c));
          turned = true;
        }
      }
      if (turned) p.r[n] = base_.r[n] * rotation_of_parameters(par, kind_);
    }
    return p;
  }

  /// Rows of the least-squares residual are divided by sqrt(K_ii) of the exact tangent at the
  /// increment's start (Jacobi scaling): |D r|^2 then weighs the stiff axial equations no more
  /// than the soft bending ones, so a Newton-like step that stretches the axis momentarily is
  /// not rejected for it. The zeros of D r are those of r.
  void set_row_scale(const Vector& scale) { row_scale_ = scale; }

  int operator()(const Vector& z, Vector& f) const {
    s_.residual(poses_of(z), factor_, f, nullptr);
    if (row_scale_.size() == f.size()) f.array() *= row_scale_.array();
    ++evaluations_;
    return std::isfinite(f.squaredNorm()) ? 0 : -1;
  }

  int df(const Vector& z, JacobianType& jac) const {
    std::vector<Eigen::Triplet<double>> entries;
    Vector zp, zm, fp, fm;
    for (int colour = 0; colour < colours_; ++colour) {
      for (int comp = 0; comp < 6; ++comp) {
        const double h = comp < 3 ? kRelativeStep * length_scale_ : kRelativeStep;
        zp = z;
        zm = z;
        bool any = false;
        for (int n = 0; n < s_.node_count(); ++n) {
          const int d = s_.dof(n, comp);
          if (colour_[n] != colour || d < 0) continue;
          zp(d) += h;
          zm(d) -= h;
          any = true;
        }
        if (!any) continue;
        if ((*this)(zp, fp) != 0 || (*this)(zm, fm) != 0) return -1;
        for (int n = 0; n < s_.node_count(); ++n) {
          const int col = s_.dof(n, comp);
          if (colour_[n] != colour || col < 0) continue;
          for (int nb : neighbours_[n])
            for (int c = 0; c < 6; ++c) {
              const int row = s_.dof(nb, c);
              if (row >= 0) entries.emplace_back(row, col, (fp(row) - fm(row)) / (2.0 * h));
            }
        }
      }
    }
    jac.resize(values(), inputs());
    jac.setFromTriplets(entries.begin(), entries.end(),
                        [](double a, double) { return a; });  // duplicates: same value
    jac.makeCompressed();
    return 0;
  }

  int evaluations() const { return evaluations_; }
  double length_scale() const { return length_scale_; }

 private:
  const system::Structure& s_;
  double factor_;
  system::Poses base_;
  model::RotationParameters kind_;
  std::vector<int> colour_;
  int colours_ = 0;
  double length_scale_ = 1.0;
  std::vector<std::vector<int>> neighbours_;
  mutable int evaluations_ = 0;
  Vector row_scale_;
};

/// 1 / sqrt(|K_ii|) of the exact tangent at `poses` (1 where the diagonal vanishes).
Vector jacobi_row_scale(const system::Structure& s, double factor, const system::Poses& poses) {
  Vector r;
  system::SparseMatrix k;
  double unused = 0.0;
  s.residual_and_tangent(poses, factor, r, k, unused);
  Vector scale = Vector::Ones(k.rows());
  for (int i = 0; i < k.rows(); ++i) {
    const double d = std::abs(k.coeff(i, i));
    if (d > 0.0) scale(i) = 1.0 / std::sqrt(d);
  }
  return scale;
}

/// True when the exact Newton correction at `poses` is at round-off.
bool distance_at_roundoff(const system::Structure& s, double factor, const system::Poses& poses) {
  Vector r;
  system::SparseMatrix k;
  double scale = 0.0;
  s.residual_and_tangent(poses, factor, r, k, scale);
  Eigen::SparseLU<system::SparseMatrix> lu(k);
  if (lu.info() != Eigen::Success) return false;
  const Vector delta = lu.solve(r);
  return correction_at_roundoff(s, poses, delta);
}

}  // namespace

IncrementReport levenberg_marquardt_solve(const system::Structure& structure, double factor,
                                          const StaticSettings& settings, system::Poses& poses) {
  IncrementReport report;
  report.factor = factor;
  IncrementFunctor functor(structure, factor, poses, settings.parameters);
  functor.set_row_scale(jacobi_row_scale(structure, factor, poses));
  Eigen::LevenbergMarquardt<IncrementFunctor> lm(functor);
  // Our own test on the scaled residual decides convergence; MINPACK's tests only stop a
  // search that can make no more progress.
  lm.setFtol(1.0e-15);
  lm.setXtol(kRoundoffCorrection);
  lm.setGtol(0.0);
  lm.setMaxfev(1000000);
  // MINPACK scales the trust region by the Jacobian's column norms, which for stiff beams
  // (1e6 and more) shrinks the first steps to nothing. Scale instead by the model's units:
  // translations by its size, rotation parameters as they are (radians near 0), and let one
  // step move by up to the model size or about one radian.
  lm.setExternalScaling(true);
  lm.diag().setOnes(structure.free_dof_count());
  for (int n = 0; n < structure.node_count(); ++n)
    for (int c = 0; c < 3; ++c)
      if (structure.dof(n, c) >= 0) lm.diag()(structure.dof(n, c)) = 1.0 / functor.length_scale();
  lm.setFactor(1.0);
  Vector z = Vector::Zero(structure.free_dof_count());
  Vector r;
  double res = scaled_residual(structure, poses, factor, r);
  report.residuals.push_back(res);
  if (res <= settings.tolerance) {
    report.converged = true;
    return report;
  }
  Eigen::LevenbergMarquardtSpace::Status status = lm.minimizeInit(z);
  if (status == Eigen::LevenbergMarquardtSpace::ImproperInputParameters) {
    report.reason = "levenberg-marquardt: improper input";
    return report;
  }
  while (report.iterations < settings.max_iterations) {
    status = lm.minimizeOneStep(z);
    ++report.iterations;
    const system::Poses trial = functor.poses_of(z);
    if (const std::string limit = structure.kinematics_limit_violation(trial); !limit.empty()) {
      report.reason = limit;
      report.kinematic_limit = true;
      return report;
    }
    res = scaled_residual(structure, trial, factor, r);
    report.residuals.push_back(res);
    if (!std::isfinite(res)) {
      report.reason = "levenberg-marquardt: the residual is not finite";
      return report;
    }
    if (res <= settings.tolerance) {
      poses = trial;
      report.converged = true;
      return report;
    }
    if (status == Eigen::LevenbergMarquardtSpace::RelativeErrorTooSmall ||
        status == Eigen::LevenbergMarquardtSpace::RelativeErrorAndReductionTooSmall) {
      // MINPACK's xtol test: the last step changed the unknowns by less than 1e-13 of their
      // scaled size, the state is exact to round-off (as Newton's correction test)
      poses = trial;
      report.converged = true;
      report.at_roundoff = true;
      return report;
    }
    if (status != Eigen::LevenbergMarquardtSpace::Running &&
        distance_at_roundoff(structure, factor, trial)) {
      // MINPACK cannot reduce the sum of squares any more and the exact Newton correction
      // (an estimate of the distance to the solution) is at round-off: converged
      poses = trial;
      report.converged = true;
      report.at_roundoff = true;
      return report;
    }
    if (status != Eigen::LevenbergMarquardtSpace::Running) {
      report.reason =
          fmt::format("levenberg-marquardt stopped (MINPACK status {}) at scaled residual {:.3e}",
                      static_cast<int>(status), res);
      return report;
    }
  }
  report.reason = fmt::format("no convergence in {} iterations (scaled residual {:.3e})",
                              settings.max_iterations, res);
  return report;
}

}  // namespace flexdyn::solvers
