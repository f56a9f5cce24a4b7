#include "esdirk.hpp"

#include <arkode/arkode_butcher_dirk.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace flexdyn::solvers::detail {

namespace {

/// A correction this many times the one before ends the stage's iteration as diverging
/// (ARKODE's rdiv).
constexpr double kDivergingRate = 2.3;
/// Step-size controller (PI, Gustafsson): exponents over the estimate's order + 1, safety factor,
/// bounds of one change, and the band of ratios that keep the step (and the factorization).
constexpr double kSafety = 0.9;
constexpr double kGrowthMax = 5.0;
constexpr double kShrinkMax = 0.2;
constexpr double kKeepBelow = 1.2;

double* data(N_Vector v) {
  return N_VGetArrayPointer(v);
}
const double* cdata(N_Vector v) {
  return N_VGetArrayPointer(v);
}
/// The stage derivatives' arrays, looked up once per loop rather than once per entry (the
/// lookups were 9 % of a small model's run).
template <std::size_t N>
std::array<const double*, N> cdata(const std::array<N_Vector, N>& vectors) {
  std::array<const double*, N> pointers{};
  for (std::size_t j = 0; j < N; ++j) pointers[j] = cdata(vectors[j]);
  return pointers;
}

}  // namespace

EsdirkIntegrator::EsdirkIntegrator(N_Vector y, SUNMatrix jacobian, SUNLinearSolver linear_solver,
                                   EsdirkRhs rhs, EsdirkJacobian jac, void* user_data,
                                   const EsdirkSettings& settings)
    : y_(y),
      jacobian_(jacobian),
      matrix_(SUNMatClone(jacobian)),
      solver_(linear_solver),
      rhs_(rhs),
      jac_(jac),
      user_data_(user_data),
      settings_(settings),
      n_(N_VGetLength(y)) {
  ARKodeButcherTable table = ARKodeButcherTable_LoadDIRK(ARKODE_ESDIRK436L2SA_6_3_4);
  if (table == nullptr || table->stages != kStages)
    throw std::logic_error("ESDIRK436L2SA: unexpected table");
  for (int i = 0; i < kStages; ++i) {
    c_[i] = table->c[i];
    b_[i] = table->b[i];
    d_[i] = table->d[i];
    for (int j = 0; j < kStages; ++j) a_[i][j] = table->A[i][j];
  }
  ARKodeButcherTable_Free(table);
  gamma_ = a_[1][1];
  // stiffly accurate: the last stage is the solution (b = the last row of A), so y_n+1 = z_6
  for (int j = 0; j < kStages; ++j)
    if (b_[j] != a_[kStages - 1][j]) throw std::logic_error("ESDIRK436L2SA: not stiffly accurate");
  for (N_Vector* v : {&z_, &g_, &delta_, &f_z_, &tmp1_, &tmp2_, &tmp3_, &f_n_}) *v = N_VClone(y);
  for (N_Vector& v : stage_f_) v = N_VClone(y);
  const auto n = static_cast<std::size_t>(n_);
  y_n_.resize(n);
  weights_.resize(n);
  r_.resize(n);
  y_prev_.resize(n);
  f_prev_.resize(n);
  SUNLinSolInitialize(solver_);
}

EsdirkIntegrator::~EsdirkIntegrator() {
  for (N_Vector v : {z_, g_, delta_, f_z_, tmp1_, tmp2_, tmp3_, f_n_}) N_VDestroy(v);
  for (N_Vector v : stage_f_) N_VDestroy(v);
  SUNMatDestroy(matrix_);
}

EsdirkStatus EsdirkIntegrator::reset(double t) {
  t_ = t;
  history_ = false;
  jacobian_valid_ = false;  // the state jumped (a re-basing changes the parameters): J anew
  jacobian_current_ = false;
  rejected_last_ = false;
  error_prev_ = 1.0;
  ++stats_.rhs_evaluations;
  return rhs_(t_, y_, f_n_, user_data_) == 0 ? EsdirkStatus::kOk : EsdirkStatus::kRhsFailure;
}

EsdirkStatus EsdirkIntegrator::resume(double t) {
  jacobian_current_ = false;  // J is of the last step's start
  t_ = t;
  ++stats_.rhs_evaluations;
  return rhs_(t_, y_, f_n_, user_data_) == 0 ? EsdirkStatus::kOk : EsdirkStatus::kRhsFailure;
}

void vector_error_weights(const double* a, const double* b, std::size_t n,
                          const std::vector<std::pair<int, int>>& vectors, double rtol, double atol,
                          double* w) {
  for (std::size_t i = 0; i < n; ++i) w[i] = std::max(std::abs(a[i]), std::abs(b[i]));
  for (const auto& [first, count] : vectors) {
    double aa = 0.0, bb = 0.0;
    for (int k = first; k < first + count; ++k) {
      aa += a[k] * a[k];
      bb += b[k] * b[k];
    }
    const double length = std::sqrt(std::max(aa, bb));
    for (int k = first; k < first + count; ++k) w[k] = length;
  }
  for (std::size_t i = 0; i < n; ++i) w[i] = 1.0 / (rtol * w[i] + atol);
}

void EsdirkIntegrator::set_weights(const double* a, const double* b) {
  vector_error_weights(a, b, static_cast<std::size_t>(n_), settings_.vectors, settings_.rtol,
                       settings_.atol, weights_.data());
}

double EsdirkIntegrator::weighted_norm(const double* v) const {
  double sum = 0.0;
  for (sunindextype i = 0; i < n_; ++i) {
    const double x = v[i] * weights_[i];
    sum += x * x;
  }
  return std::sqrt(sum / static_cast<double>(n_));
}

bool EsdirkIntegrator::evaluate_jacobian(double t, N_Vector y, N_Vector f) {
  ++stats_.jacobians;
  if (jac_(t, y, f, jacobian_, user_data_, tmp1_, tmp2_, tmp3_) != 0) return false;
  jacobian_valid_ = jacobian_current_ = true;
  h_factored_ = 0.0;  // refactor with the new J
  return true;
}

bool EsdirkIntegrator::refresh_jacobian_at(double t, N_Vector z) {
  ++stats_.rhs_evaluations;
  return rhs_(t, z, f_z_, user_data_) == 0 && evaluate_jacobian(t, z, f_z_);
}

bool EsdirkIntegrator::update_matrix(double h) {
  if (h == h_factored_) return true;
  // I - h gamma J, factored by the linear solver (KLU: numeric refactorization on the pattern
  // analysed at the first call)
  SUNMatCopy(jacobian_, matrix_);
  SUNMatScaleAddI(-h * gamma_, matrix_);
  if (SUNLinSolSetup(solver_, matrix_) != 0) {
    // KLU refactors on the pivots of its first factorization, and SUNDIALS' KLU solver fails
    // when one of them has become zero, without pivoting again: the flexible four-bar with
    // adaptive steps failed so at t = 1.38 at every step size down to 1e-12, where I - h gamma J
    // is nearly the identity. A factorization afresh (new analysis and pivots), once.
    SUNLinSolInitialize(solver_);
    if (SUNLinSolSetup(solver_, matrix_) != 0) {
      h_factored_ = 0.0;
      return false;
    }
  }
  h_factored_ = h;
  return true;
}

double EsdirkIntegrator::initial_step(double t_stop) {
  // Hairer, Norsett & Wanner's starting step (Solving ODEs I, II.4) in the weighted norm: the
  // step of an Euler step's error at the method's order, at most 100 times a first guess
  set_weights(cdata(y_));
  const double d0 = weighted_norm(cdata(y_));
  const double d1 = weighted_norm(cdata(f_n_));
  const double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
  double* y1 = data(tmp1_);
  const double* y0 = cdata(y_);
  const double* f0 = cdata(f_n_);
  for (sunindextype i = 0; i < n_; ++i) y1[i] = y0[i] + h0 * f0[i];
  ++stats_.rhs_evaluations;
  double h1 = 100.0 * h0;
  if (rhs_(t_ + h0, tmp1_, tmp2_, user_data_) == 0) {
    const double* f1 = cdata(tmp2_);
    for (sunindextype i = 0; i < n_; ++i) y1[i] = (f1[i] - f0[i]) / h0;
    const double d2 = weighted_norm(y1);
    const double dmax = std::max(d1, d2);
    h1 = dmax <= 1e-15 ? std::max(1e-6, 1e-3 * h0) : std::pow(0.01 / dmax, 1.0 / 5.0);
  }
  double h = std::min({100.0 * h0, h1, t_stop - t_});
  if (settings_.max_step) h = std::min(h, *settings_.max_step);
  return h;
}

void EsdirkIntegrator::predict(int stage, double h, const double* r, double* z) const {
  // Newton's first guess z = r + h gamma F, the stage derivative F interpolated (extrapolated
  // for c_i beyond them) in c by the polynomial through this step's earlier stage derivatives
  // and the last step's first one (not across a restart: the caller changed the state, and a
  // re-basing the meaning of the rotation parameters' rates). Unlike
  // an extrapolation of the last step's interpolant it follows the resolved modes that turn
  // through a radian or more per step (h omega ~ 1). On the steel cantilever at h = 1e-3: 2.9
  // Newton iterations per stage against 3.3 with the last step's Hermite interpolant
  // extrapolated (3.2 to 3.3 for Euler's step, the last stage derivative, or the step's start);
  // without the last step's derivative 2.7, but stages of the flexible four-bar (joints) then
  // diverged.
  const bool extra = history_;
  // nodes: c_0 .. c_stage-1 of this step, and (extra) the last step's start
  std::array<double, kStages + 1> node{}, weight{};
  const int count = stage + (extra ? 1 : 0);
  for (int j = 0; j < stage; ++j) node[j] = c_[j];
  if (extra) node[stage] = (t_prev_ - t_) / h;
  for (int j = 0; j < count; ++j) {
    double l = 1.0;
    for (int m = 0; m < count; ++m)
      if (m != j) l *= (c_[stage] - node[m]) / (node[j] - node[m]);
    weight[j] = l;
  }
  const double hg = h * gamma_;
  const auto stage_f = cdata(stage_f_);
  for (sunindextype i = 0; i < n_; ++i) {
    double f = 0.0;
    for (int j = 0; j < stage; ++j) f += weight[j] * stage_f[j][i];
    if (extra) f += weight[stage] * f_prev_[i];
    z[i] = r[i] + hg * f;
  }
}

bool EsdirkIntegrator::solve_stage(int stage, double h, const double* r, double* z, bool& slow,
                                   bool f_at_z) {
  const double t_stage = t_ + c_[stage] * h;
  const double hg = h * gamma_;
  double* g = data(g_);
  const double* f = cdata(f_z_);
  const double* dz = cdata(delta_);
  double previous = 0.0, last_rate = 1.0;
  for (int k = 1; k <= settings_.max_newton_iterations; ++k) {
    if (k > 1 || !f_at_z) {
      ++stats_.rhs_evaluations;
      if (rhs_(t_stage, z_, f_z_, user_data_) != 0) return false;
    }
    // Newton on g(z) = z - r - h gamma f(t_i, z) = 0: (I - h gamma J) dz = g, z <- z - dz
    for (sunindextype i = 0; i < n_; ++i) g[i] = z[i] - r[i] - hg * f[i];
    if (SUNLinSolSolve(solver_, matrix_, delta_, g_, 0.0) != 0) return false;
    ++stats_.newton_iterations;
    for (sunindextype i = 0; i < n_; ++i) z[i] -= dz[i];
    const double correction = weighted_norm(dz);
    if (!std::isfinite(correction)) return false;
    if (k > 1) {
      const double rate = correction / previous;
      if (rate > settings_.slow_rate && correction > settings_.newton_floor) slow = true;
      if (rate > kDivergingRate && correction > settings_.newton_floor) return false;
      last_rate = rate;
    }
    // the rate is measured from the second iteration on: a first correction is never taken
    // for convergence on the rate of earlier stages (that let Newton's error raise the energy
    // of fixed steps on the steel cantilever and failed joints' stages)
    if (correction <= settings_.newton_floor ||
        (k > 1 && last_rate < 1.0 &&
         last_rate / (1.0 - last_rate) * correction <= settings_.newton_tolerance))
      return true;
    previous = correction;
  }
  slow = true;
  return false;
}

EsdirkIntegrator::Attempt EsdirkIntegrator::attempt(double h) {
  const bool adaptive = !settings_.fixed_step.has_value();
  if (!jacobian_valid_ && !refresh_jacobian()) {
    fatal_ = EsdirkStatus::kJacobianFailure;
    return Attempt::kFatal;
  }
  if (!update_matrix(h)) {
    if (!jacobian_current_) {
      jacobian_valid_ = false;
      return Attempt::kNewtonFailed;
    }
    fatal_ = EsdirkStatus::kSingular;
    return Attempt::kFatal;
  }
  const double* y0 = cdata(y_);
  std::copy(y0, y0 + n_, y_n_.begin());
  set_weights(y_n_.data());
  N_VScale(1.0, f_n_, stage_f_[0]);  // the explicit first stage: f(t_n, y_n)
  bool slow = false;
  double* z = data(z_);
  const double hg = h * gamma_;
  const auto stage_f = cdata(stage_f_);
  for (int i = 1; i < kStages; ++i) {
    // r = y_n + h sum_j<i a_ij F_j: the stage value less its own implicit part
    for (sunindextype k = 0; k < n_; ++k) {
      double sum = 0.0;
      for (int j = 0; j < i; ++j) sum += a_[i][j] * stage_f[j][k];
      r_[k] = y_n_[k] + h * sum;
    }
    predict(i, h, r_.data(), z);
    bool solved = solve_stage(i, h, r_.data(), z, slow);
    if (!solved && jacobian_current_) {
      // J of this step's start (or of an earlier stage), too far from the stage's (a large
      // rotation within the step): J at the stage's first guess, as ARKODE's linear solver
      // setup takes it after a failed stage, and the stage again (once per stage)
      predict(i, h, r_.data(), z);
      if (!refresh_jacobian_at(t_ + c_[i] * h, z_)) {
        fatal_ = EsdirkStatus::kJacobianFailure;
        return Attempt::kFatal;
      }
      if (!update_matrix(h)) {
        fatal_ = EsdirkStatus::kSingular;
        return Attempt::kFatal;
      }
      solved = solve_stage(i, h, r_.data(), z, slow, true);  // f(z) came with the Jacobian
    }
    if (!solved) {
      if (!jacobian_current_) jacobian_valid_ = false;
      return Attempt::kNewtonFailed;
    }
    // the stage derivative from the stage equation z = r + h gamma F (no extra right-hand
    // side; it does not amplify Newton's remaining error by the stiffness as f(z) would)
    double* fi = data(stage_f_[i]);
    for (sunindextype k = 0; k < n_; ++k) fi[k] = (z[k] - r_[k]) / hg;
  }
  double next = h;
  if (adaptive) {
    // the embedded order-3 solution's difference, filtered by (I - h gamma J)^-1: components
    // with h gamma |lambda| >> 1, which both solutions damp, are divided by h gamma |lambda|;
    // resolved ones pass nearly unchanged (Hairer & Wanner, Solving ODEs II, IV.8)
    double* e = data(g_);
    for (sunindextype k = 0; k < n_; ++k) {
      double sum = 0.0;
      for (int j = 0; j < kStages; ++j) sum += (b_[j] - d_[j]) * stage_f[j][k];
      e[k] = h * sum;
    }
    if (SUNLinSolSolve(solver_, matrix_, delta_, g_, 0.0) != 0) {
      fatal_ = EsdirkStatus::kSingular;
      return Attempt::kFatal;
    }
    set_weights(y_n_.data(), z);
    if (!settings_.error_scale.empty())
      for (sunindextype k = 0; k < n_; ++k) weights_[k] *= settings_.error_scale[k];
    const double error = weighted_norm(cdata(delta_));
    constexpr double kOrder = 4.0;  // the embedded solution's order + 1
    if (!(error <= 1.0)) {
      ++stats_.rejected_steps;
      rejected_last_ = true;
      const double shrink = std::isfinite(error)
                                ? std::max(kShrinkMax, kSafety * std::pow(error, -1.0 / kOrder))
                                : kShrinkMax;
      h_ = h * shrink;
      if (slow) jacobian_valid_ = jacobian_current_;  // a new J if this one is old
      return Attempt::kRejected;
    }
    const double e_now = std::max(error, 1e-10);
    double factor = kSafety * std::pow(e_now, -0.7 / kOrder) * std::pow(error_prev_, 0.4 / kOrder);
    factor = std::clamp(factor, kShrinkMax, rejected_last_ ? 1.0 : kGrowthMax);
    if (factor >= 1.0 && factor <= kKeepBelow) factor = 1.0;
    next = h * factor;
    error_prev_ = e_now;
    rejected_last_ = false;
  }
  // accepted
  std::copy(y_n_.begin(), y_n_.end(), y_prev_.begin());
  std::copy(cdata(f_n_), cdata(f_n_) + n_, f_prev_.begin());
  t_prev_ = t_;
  history_ = true;
  std::copy(z, z + n_, data(y_));
  N_VScale(1.0, stage_f_[kStages - 1], f_n_);
  t_ += h;
  ++stats_.steps;
  jacobian_current_ = false;
  if (slow) jacobian_valid_ = false;
  if (adaptive) h_ = settings_.max_step ? std::min(next, *settings_.max_step) : next;
  return Attempt::kAccepted;
}

EsdirkStatus EsdirkIntegrator::step(double t_stop) {
  return settings_.fixed_step ? fixed_step(t_stop) : adaptive_step(t_stop);
}

EsdirkStatus EsdirkIntegrator::adaptive_step(double t_stop) {
  if (h_ == 0.0) h_ = initial_step(t_stop);
  const double h_min = 1e-12 * std::max(std::abs(t_stop), std::abs(t_));
  double h_try = h_;
  for (;;) {
    const double remaining = t_stop - t_;
    // the step that would leave less than a tenth of a step to t_stop goes there at once
    const double h = remaining <= 1.1 * h_try ? remaining : h_try;
    switch (attempt(h)) {
      case Attempt::kAccepted:
        if (h == remaining) t_ = t_stop;  // exactly there
        return EsdirkStatus::kOk;
      case Attempt::kRejected:
        if (h_ < h_min) return EsdirkStatus::kStepUnderflow;
        h_try = h_;
        break;
      case Attempt::kNewtonFailed:
        if (!jacobian_valid_) break;  // again with a new Jacobian at the same step
        h_ = h_try = 0.25 * h;
        if (h_ < h_min) return EsdirkStatus::kNewtonFailure;
        break;
      case Attempt::kFatal:
        return fatal_;
    }
  }
}

EsdirkStatus EsdirkIntegrator::fixed_step(double t_stop) {
  // Newton's region of convergence shrinks with (h omega)^2 times the rotation error of its
  // guess, since the stiff modes' directions turn with the nodes (docs/dynamics.md, "A fixed
  // step that Newton cannot converge"): a step that fails is done in substeps rather than
  // ending the run
  const double step = *settings_.fixed_step;
  if (!grid_.inside(t_)) grid_.begin(t_, step, t_stop);
  for (;;) {
    const double remaining = grid_.end() - t_;
    // the last substep ends on the grid point, whatever the rounding of the ones before
    const double h = remaining <= (1.0 + 1e-6) * grid_.substep() ? remaining : grid_.substep();
    switch (attempt(h)) {
      case Attempt::kAccepted:
        if (h == remaining) t_ = grid_.end();  // exactly there
        return EsdirkStatus::kOk;
      case Attempt::kNewtonFailed:
        if (!jacobian_valid_) break;  // again with a new Jacobian at the same step
        if (!grid_.halve(step)) return EsdirkStatus::kNewtonFailure;
        stats_.split_steps = grid_.splits();
        break;
      case Attempt::kRejected:
        throw std::logic_error("EsdirkIntegrator: an error test on a fixed step");
      case Attempt::kFatal:
        return fatal_;
    }
  }
}

void EsdirkIntegrator::interpolate(double t, double* out) const {
  const double* y1 = cdata(y_);
  const double* f1 = cdata(f_n_);
  const double h = t_ - t_prev_;
  if (!history_ || h <= 0.0) {
    std::copy(y1, y1 + n_, out);
    return;
  }
  // cubic Hermite on the step's ends (values and derivatives): error O(h^4), one order below
  // the method's, no right-hand side
  const double s = (t - t_prev_) / h;
  const double h00 = (2.0 * s - 3.0) * s * s + 1.0, h10 = ((s - 2.0) * s + 1.0) * s;
  const double h01 = (3.0 - 2.0 * s) * s * s, h11 = (s - 1.0) * s * s;
  for (sunindextype i = 0; i < n_; ++i)
    out[i] = h00 * y_prev_[i] + h10 * h * f_prev_[i] + h01 * y1[i] + h11 * h * f1[i];
}

}  // namespace flexdyn::solvers::detail
