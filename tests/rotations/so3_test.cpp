// Tests of the SO(3) maps in so3.hpp: exp/log, the right and left Jacobians and their inverses,
// the small-angle branches, and forward-mode automatic differentiation through all of them.

#include "flexdyn/rotations/so3.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <unsupported/Eigen/AutoDiff>
#include <utility>
#include <vector>

namespace flexdyn::rotations {
namespace {

// ---------------------------------------------------------------------------------------------
// Tolerances. Every quantity tested below has entries of order one, so absolute tolerances are
// used; each is a small multiple of the roundoff or truncation error the test can expect.

/// Closed forms evaluated in double: a few ulps of 1 per entry, summed over 3 terms.
constexpr double kRoundoffTol = 1.0e-14;
/// log(exp(psi)) near theta = pi: the angle comes from atan2 of quantities with absolute
/// errors of a few ulps, so psi is good to a few ulps of pi.
constexpr double kLogNearPiTol = 4.0e-15 * std::numbers::pi;
/// Central differences with step kFdStep: truncation h^2/6 |f'''| ~ 2e-11 and roundoff
/// eps/h ~ 2e-11 for functions with entries and derivatives of order one.
constexpr double kFdStep = 1.0e-5;
constexpr double kFdTol = 1.0e-8;
/// Automatic derivatives are exact up to roundoff of the chain rule; a few hundred ulps of 1
/// covers the cancellation the closed forms have just above the small-angle threshold.
constexpr double kAutodiffTol = 1.0e-12;

using Ad = Eigen::AutoDiffScalar<Vec3>;
using Ad2 = Eigen::AutoDiffScalar<Eigen::Matrix<Ad, 3, 1>>;

/// The one comparison helper: max-norm of (a - b) against an absolute tolerance, reporting both.
template <class A, class B>
::testing::AssertionResult near(const A& a, const B& b, double tol) {
  const double err = (a - b).cwiseAbs().maxCoeff();
  if (err <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "max |a - b| = " << err << " > " << tol << "\na =\n"
                                       << a << "\nb =\n"
                                       << b;
}

/// Rotation vectors of the given norm with random directions (fixed seed: reproducible).
std::vector<Vec3> vectors_of_norm(double norm, int count, unsigned seed = 7) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> dist(0.0, 1.0);
  std::vector<Vec3> out;
  for (int i = 0; i < count; ++i) {
    Vec3 v(dist(gen), dist(gen), dist(gen));
    out.push_back(v.normalized() * norm);
  }
  return out;
}

/// Norms spanning zero, both sides of the small-angle threshold, and up to nearly pi.
/// (exp and the Jacobians switch at theta = 0.1, log_so3 at theta = 0.09992.)
const std::array<double, 14> kNorms = {0.0,    1.0e-12, 1.0e-9, 1.0e-4, 1.99e-3, 2.01e-3, 0.01,
                                       0.0999, 0.1001,  0.5,    1.0,    2.0,     3.0,     3.1};

/// Two vectors along n whose squared norms lie just below and at-or-above `threshold` (a few
/// ulps apart, so the function itself cannot move by more than roundoff between them).
std::pair<Vec3, Vec3> straddle(const Vec3& n, double threshold) {
  Vec3 above = n.normalized() * std::sqrt(threshold);
  while (above.squaredNorm() < threshold) above *= 1.0 + 1.0e-16;
  Vec3 below = above;
  while (below.squaredNorm() >= threshold) below *= 1.0 - 1.0e-16;
  return {below, above};
}

Vec3 ad_value(const Vec3T<Ad>& v) {
  return Vec3(v(0).value(), v(1).value(), v(2).value());
}
Mat3 ad_value(const Mat3T<Ad>& m) {
  Mat3 out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out(i, j) = m(i, j).value();
  return out;
}
/// sum_k d_k dm/dx_k for a matrix of AutoDiffScalar<Vec3> entries.
Mat3 ad_directional(const Mat3T<Ad>& m, const Vec3& d) {
  Mat3 out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out(i, j) = m(i, j).derivatives().dot(d);
  return out;
}
Vec3T<Ad> seeded(const Vec3& x) {
  Vec3T<Ad> out;
  for (int k = 0; k < 3; ++k) out(k) = Ad(x(k), 3, k);
  return out;
}

// ---------------------------------------------------------------------------------------------

TEST(Skew, CrossProductAndAxialVector) {
  const Vec3 v(0.3, -1.2, 2.5), w(-0.7, 0.4, 1.1);
  EXPECT_TRUE(near(skew(v) * w, v.cross(w), kRoundoffTol));
  EXPECT_TRUE(near(unskew(skew(v)), v, 0.0));
  EXPECT_TRUE(near(skew(v).transpose(), -skew(v), 0.0));
}

TEST(ExpSo3, IsARotation) {
  for (double norm : kNorms) {
    for (const Vec3& psi : vectors_of_norm(norm, 5)) {
      const Mat3 r = exp_so3(psi);
      EXPECT_TRUE(near(r.transpose() * r, Mat3::Identity(), kRoundoffTol)) << "|psi| = " << norm;
      EXPECT_NEAR(r.determinant(), 1.0, kRoundoffTol) << "|psi| = " << norm;
    }
  }
}

TEST(ExpSo3, ZeroIsIdentityAndAxisIsFixed) {
  EXPECT_TRUE(near(exp_so3(Vec3(Vec3::Zero())), Mat3::Identity(), 0.0));
  for (double norm : kNorms) {
    for (const Vec3& psi : vectors_of_norm(norm, 3)) {
      EXPECT_TRUE(near(exp_so3(psi) * psi, psi, kRoundoffTol * (1.0 + norm)));
    }
  }
}

TEST(ExpSo3, QuarterTurnAboutZ) {
  const Mat3 r = exp_so3(Vec3(0.0, 0.0, std::numbers::pi / 2));
  Mat3 expected;
  expected << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  EXPECT_TRUE(near(r, expected, kRoundoffTol));
}

TEST(ExpSo3, ComposesAlongOneAxis) {
  // exp(a n) exp(b n) = exp((a + b) n): one-parameter subgroup.
  const Vec3 n = Vec3(1.0, -2.0, 0.5).normalized();
  EXPECT_TRUE(
      near(exp_so3(Vec3(0.7 * n)) * exp_so3(Vec3(1.9 * n)), exp_so3(Vec3(2.6 * n)), kRoundoffTol));
}

TEST(LogSo3, InvertsExpBelowPi) {
  const std::array<double, 12> norms = {1.0e-12, 1.0e-9, 1.0e-4, 1.99e-3,
                                        2.01e-3, 0.0999, 0.1,    1.0,
                                        2.0,     3.0,    3.14,   std::numbers::pi - 1.0e-8};
  for (double norm : norms) {
    for (const Vec3& psi : vectors_of_norm(norm, 8)) {
      EXPECT_TRUE(near(log_so3(exp_so3(psi)), psi, kLogNearPiTol)) << "|psi| = " << norm;
    }
  }
  EXPECT_TRUE(near(log_so3(Mat3(Mat3::Identity())), Vec3::Zero(), 0.0));
}

TEST(LogSo3, AtPiReturnsTheAxisUpToSign) {
  const double pi = std::numbers::pi;
  std::vector<Vec3> axes = vectors_of_norm(1.0, 8);
  axes.push_back(Vec3::UnitX());
  axes.push_back(Vec3::UnitY());
  axes.push_back(Vec3::UnitZ());
  for (const Vec3& n : axes) {
    const Mat3 r = exp_so3(Vec3(pi * n));
    const Vec3 psi = log_so3(r);
    EXPECT_NEAR(psi.norm(), pi, kLogNearPiTol);
    EXPECT_NEAR(std::abs(psi.dot(n)), pi, kLogNearPiTol);
    EXPECT_TRUE(near(exp_so3(psi), r, kRoundoffTol));
  }
}

TEST(LogSo3, BeyondPiGivesTheShorterEquivalent) {
  for (const Vec3& n : vectors_of_norm(1.0, 5)) {
    for (double theta : {std::numbers::pi + 1.0e-8, 3.5, 5.0, 2.0 * std::numbers::pi - 0.1}) {
      const Vec3 psi = log_so3(exp_so3(Vec3(theta * n)));
      EXPECT_TRUE(near(psi, Vec3((theta - 2.0 * std::numbers::pi) * n), kLogNearPiTol))
          << "theta = " << theta;
    }
  }
}

TEST(LogSo3, EveryShepperdPivot) {
  // Rotations whose largest quaternion component is w, x, y and z respectively.
  const double pi = std::numbers::pi;
  const std::array<Vec3, 4> psis = {Vec3(0.3, -0.2, 0.1), Vec3(0.95 * pi, 0.1, -0.05),
                                    Vec3(0.1, -0.95 * pi, 0.05), Vec3(-0.05, 0.1, 0.95 * pi)};
  for (const Vec3& psi : psis) EXPECT_TRUE(near(log_so3(exp_so3(psi)), psi, kLogNearPiTol));
}

TEST(Jacobians, RightJacobianAgainstCentralDifferences) {
  // exp(psi + h e_k) = exp(psi) exp(h J_r e_k + O(h^2)): J_r e_k = d/dh log(exp(psi)^T exp(psi + h
  // e_k)).
  for (double norm : kNorms) {
    for (const Vec3& psi : vectors_of_norm(norm, 3)) {
      const Mat3 r_t = exp_so3(psi).transpose();
      Mat3 fd;
      for (int k = 0; k < 3; ++k) {
        const Vec3 plus = log_so3(Mat3(r_t * exp_so3(Vec3(psi + kFdStep * Vec3::Unit(k)))));
        const Vec3 minus = log_so3(Mat3(r_t * exp_so3(Vec3(psi - kFdStep * Vec3::Unit(k)))));
        fd.col(k) = (plus - minus) / (2.0 * kFdStep);
      }
      EXPECT_TRUE(near(right_jacobian(psi), fd, kFdTol)) << "|psi| = " << norm;
    }
  }
}

TEST(Jacobians, LeftJacobianAgainstCentralDifferences) {
  // exp(psi + h e_k) = exp(h J_l e_k + O(h^2)) exp(psi).
  for (double norm : kNorms) {
    for (const Vec3& psi : vectors_of_norm(norm, 3)) {
      const Mat3 r_t = exp_so3(psi).transpose();
      Mat3 fd;
      for (int k = 0; k < 3; ++k) {
        const Vec3 plus = log_so3(Mat3(exp_so3(Vec3(psi + kFdStep * Vec3::Unit(k))) * r_t));
        const Vec3 minus = log_so3(Mat3(exp_so3(Vec3(psi - kFdStep * Vec3::Unit(k))) * r_t));
        fd.col(k) = (plus - minus) / (2.0 * kFdStep);
      }
      EXPECT_TRUE(near(left_jacobian(psi), fd, kFdTol)) << "|psi| = " << norm;
    }
  }
}

TEST(Jacobians, ExpOfPerturbedVectorIsExpTimesExpOfJrPerturbation) {
  // The form the tasks states it in: exp(psi + h e_k) vs exp(psi) exp(J_r h e_k), O(h^2) apart.
  for (double norm : kNorms) {
    for (const Vec3& psi : vectors_of_norm(norm, 2)) {
      const Mat3 jr = right_jacobian(psi);
      for (int k = 0; k < 3; ++k) {
        const Vec3 d = kFdStep * Vec3::Unit(k);
        EXPECT_TRUE(near(exp_so3(Vec3(psi + d)), Mat3(exp_so3(psi) * exp_so3(Vec3(jr * d))),
                         kFdStep * kFdStep))
            << "|psi| = " << norm;
      }
    }
  }
}

TEST(Jacobians, InversesAndIdentities) {
  for (double norm : kNorms) {
    for (const Vec3& psi : vectors_of_norm(norm, 3)) {
      const Mat3 jr = right_jacobian(psi), jl = left_jacobian(psi);
      EXPECT_TRUE(near(jr * right_jacobian_inverse(psi), Mat3::Identity(), kRoundoffTol))
          << "|psi| = " << norm;
      EXPECT_TRUE(near(right_jacobian_inverse(psi) * jr, Mat3::Identity(), kRoundoffTol));
      EXPECT_TRUE(near(jl * left_jacobian_inverse(psi), Mat3::Identity(), kRoundoffTol));
      EXPECT_TRUE(near(jl, jr.transpose(), kRoundoffTol));
      EXPECT_TRUE(near(jl, Mat3(exp_so3(psi) * jr), kRoundoffTol));   // J_l = exp(psi) J_r
      EXPECT_TRUE(near(jr * psi, psi, kRoundoffTol * (1.0 + norm)));  // the axis is fixed
    }
  }
}

TEST(Jacobians, InverseIsAccurateNearPi) {
  // Near theta = pi the coefficient of K^2 in J_r^-1 is a ratio of two small quantities; it must
  // not lose digits (1 + cos theta does, cos(theta/2) does not).
  for (double delta : {1.0e-4, 1.0e-6, 1.0e-8, 1.0e-10}) {
    for (const Vec3& n : vectors_of_norm(1.0, 4, 31)) {
      const Vec3 psi = (std::numbers::pi - delta) * n;
      EXPECT_TRUE(near(Mat3(right_jacobian(psi) * right_jacobian_inverse(psi)), Mat3::Identity(),
                       kRoundoffTol))
          << "pi - theta = " << delta;
    }
  }
}

TEST(Jacobians, InverseIsFiniteUpToNearlyTwoPi) {
  // J_r^-1 is singular only at theta = 2 pi; at pi its closed form meets 0/0-free values.
  for (double theta : {std::numbers::pi, 4.0, 6.0}) {
    const Vec3 psi = theta * Vec3(0.6, 0.0, 0.8);
    EXPECT_TRUE(
        near(Mat3(right_jacobian(psi) * right_jacobian_inverse(psi)), Mat3::Identity(), 1.0e-12))
        << "theta = " << theta;
  }
}

TEST(SmallAngle, BranchesAgreeAtTheThreshold) {
  // Just below the threshold the series is used, just above the closed form: they must agree
  // to roundoff, or the kernels see a jump (and automatic derivatives a spurious one).
  for (const Vec3& n : vectors_of_norm(1.0, 10)) {
    const auto [psi_b, psi_a] = straddle(n, kSmallAngleSquared);
    EXPECT_TRUE(near(exp_so3(psi_b), exp_so3(psi_a), kRoundoffTol));
    EXPECT_TRUE(near(right_jacobian(psi_b), right_jacobian(psi_a), kRoundoffTol));
    EXPECT_TRUE(near(right_jacobian_inverse(psi_b), right_jacobian_inverse(psi_a), kRoundoffTol));
  }
  // log_so3 branches on tan^2(theta/2) of the matrix it is given: see the LogSeries tests.
}

// ---------------------------------------------------------------------------------------------
// The series branch of log_so3 (below kLogSeriesTanSquared of tan^2(theta/2)) against its closed
// form on the same matrix, in double and in long double.

/// The closed form 2 atan2(|v|, w) v / |v| of the unit quaternion: the general branch.
Vec3 log_closed_form(const Mat3& r) {
  double w;
  Vec3 v;
  detail::unit_quaternion(r, w, v);
  const double s = v.norm();
  return v * (2.0 * std::atan2(s, w) / s);
}

/// The same in long double (11 more bits) for the trace pivot, w = sqrt(1 + tr) / 2 and
/// v = (r21 - r12, r02 - r20, r10 - r01) / (4 w), which the angles below 0.2 all have.
Eigen::Matrix<long double, 3, 1> log_reference(const Mat3& r) {
  using V = Eigen::Matrix<long double, 3, 1>;
  const Eigen::Matrix<long double, 3, 3> m = r.cast<long double>();
  const long double w = std::sqrt(1.0L + m.trace()) / 2;
  const V v = V(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1)) / (4 * w);
  const long double s = v.norm();
  return v * (2 * std::atan2(s, w) / s);
}

/// Angles from the extremes of the series branch through its switch at 2 atan(0.05) = 0.099917
/// and into the closed form of the trace pivot (which holds up to pi/2).
const std::array<double, 15> kLogSeriesAngles = {1.0e-300, 1.0e-150, 1.0e-12, 1.0e-8,  1.0e-4,
                                                 1.0e-2,   0.05,     0.0999,  0.09991, 0.09992,
                                                 0.09993,  0.11,     0.3,     1.0,     1.5};

/// Round-off of log_so3 on either branch: a few ulps of theta. Measured over 20000 directions
/// per angle: log_so3 and the quaternion's closed form differ by at most 2.0 ulps of theta, and
/// log_so3 is within 1.4 ulps of the long-double closed form (the quaternion's closed form in
/// double within 1.8).
constexpr double kLogSeriesUlps = 4.0;

TEST(LogSeries, AgreesWithTheClosedFormAcrossTheSwitch) {
  int series_count = 0;
  for (double theta : kLogSeriesAngles) {
    for (const Vec3& n : vectors_of_norm(1.0, 200, 31)) {
      const Mat3 r = exp_so3(Vec3(theta * n));
      const bool series = log_so3_with_half_angle(r).series;
      series_count += series;
      const Vec3 psi = log_so3(r);
      const double ulp = std::numeric_limits<double>::epsilon() * theta;
      // (the closed form underflows to 0/0 below theta ~ 1e-154, where only the series works)
      if (theta > 1.0e-154) {
        EXPECT_TRUE(near(psi, log_closed_form(r), kLogSeriesUlps * ulp))
            << "theta = " << theta << (series ? " (series)" : " (closed form)");
      }
      EXPECT_TRUE(near(psi.cast<long double>(), log_reference(r), kLogSeriesUlps * ulp))
          << "theta = " << theta;
    }
  }
  // The series for the nine angles through 0.09991, the closed form above: both branches tested.
  EXPECT_EQ(series_count, 200 * 9);
}

TEST(LogSeries, SwitchesAtTheTangentThreshold) {
  // Just below 2 atan(0.05) the series, just above the closed form: tan^2(theta/2) of the matrix
  // against kLogSeriesTanSquared = 0.05^2.
  const double theta_switch = 2.0 * std::atan(std::sqrt(kLogSeriesTanSquared));
  for (const Vec3& n : vectors_of_norm(1.0, 10, 37)) {
    EXPECT_TRUE(log_so3_with_half_angle(exp_so3(Vec3(theta_switch * (1.0 - 1.0e-9) * n))).series);
    EXPECT_FALSE(log_so3_with_half_angle(exp_so3(Vec3(theta_switch * (1.0 + 1.0e-9) * n))).series);
  }
  const LogWithHalfAngle<double> identity = log_so3_with_half_angle(Mat3(Mat3::Identity()));
  EXPECT_TRUE(identity.series);
  EXPECT_TRUE(near(identity.psi, Vec3::Zero(), 0.0));
  // A half turn never takes the series (the trace is not Shepperd's pivot there).
  EXPECT_FALSE(log_so3_with_half_angle(exp_so3(Vec3(std::numbers::pi * Vec3::UnitY()))).series);
}

TEST(LogSeries, HalfAngleVariantGivesTheSameLogAndTheHalfAngle) {
  for (double theta : kLogSeriesAngles) {
    for (const Vec3& n : vectors_of_norm(1.0, 20, 41)) {
      const Mat3 r = exp_so3(Vec3(theta * n));
      const LogWithHalfAngle<double> lg = log_so3_with_half_angle(r);
      EXPECT_TRUE(near(lg.psi, log_so3(r), 0.0)) << "theta = " << theta;
      EXPECT_EQ(lg.series, theta < 0.0999175) << "theta = " << theta;
      if (lg.series) {
        EXPECT_TRUE(std::isnan(lg.eta) && std::isnan(lg.sin_eta) && std::isnan(lg.cos_eta));
        continue;
      }
      const double eta = 0.5 * lg.psi.norm();
      EXPECT_NEAR(lg.eta, eta, 2.0 * std::numeric_limits<double>::epsilon() * eta);
      EXPECT_NEAR(lg.sin_eta, std::sin(eta), kRoundoffTol);
      EXPECT_NEAR(lg.cos_eta, std::cos(eta), kRoundoffTol);
    }
  }
  // Near a half turn too, and for every Shepperd pivot.
  const double pi = std::numbers::pi;
  for (const Vec3& psi : {Vec3(0.95 * pi, 0.1, -0.05), Vec3(0.1, -0.95 * pi, 0.05),
                          Vec3(-0.05, 0.1, 0.95 * pi), Vec3(0.0, 0.0, pi - 1.0e-9)}) {
    const LogWithHalfAngle<double> lg = log_so3_with_half_angle(exp_so3(psi));
    EXPECT_FALSE(lg.series);
    EXPECT_NEAR(lg.eta, 0.5 * psi.norm(), kLogNearPiTol);
    EXPECT_NEAR(lg.sin_eta, std::sin(0.5 * psi.norm()), kRoundoffTol);
    EXPECT_NEAR(lg.cos_eta, std::cos(0.5 * psi.norm()), kRoundoffTol);
  }
}

TEST(LogSeries, HalfAngleIsNormalisedForANearRotation) {
  // A matrix that is a rotation only to 1e-9 (drift): sin and cos of the half angle still square
  // to one, and eta is atan2 of the quaternion's components as before.
  const Mat3 r = exp_so3(Vec3(0.4, -0.3, 0.9)) * (1.0 + 1.0e-9);
  const LogWithHalfAngle<double> lg = log_so3_with_half_angle(r);
  EXPECT_NEAR(lg.sin_eta * lg.sin_eta + lg.cos_eta * lg.cos_eta, 1.0, kRoundoffTol);
  EXPECT_NEAR(lg.sin_eta, std::sin(lg.eta), kRoundoffTol);
  EXPECT_NEAR(lg.cos_eta, std::cos(lg.eta), kRoundoffTol);
}

// ---------------------------------------------------------------------------------------------
// Automatic differentiation (the element kernel differentiates through these maps).

TEST(Autodiff, ExpDerivativeIsExpTimesSkewOfJrDirection) {
  // d/dh exp(psi + h d) at h = 0 equals exp(psi) [J_r(psi) d x].
  std::vector<Vec3> psis = {Vec3::Zero()};
  for (double norm : kNorms) {
    for (const Vec3& psi : vectors_of_norm(norm, 2, 11)) psis.push_back(psi);
  }
  const std::vector<Vec3> directions = vectors_of_norm(1.0, 3, 5);
  for (const Vec3& psi : psis) {
    const Mat3T<Ad> r = exp_so3(seeded(psi));
    EXPECT_TRUE(near(ad_value(r), exp_so3(psi), kRoundoffTol));
    for (const Vec3& d : directions) {
      const Mat3 expected = exp_so3(psi) * skew(Vec3(right_jacobian(psi) * d));
      EXPECT_TRUE(near(ad_directional(r, d), expected, kAutodiffTol)) << "|psi| = " << psi.norm();
    }
  }
}

TEST(Autodiff, LogDerivativeIsInverseRightJacobian) {
  // log(exp(psi0) exp(x)) = psi0 + J_r(psi0)^-1 x + O(x^2): autodiff at x = 0 (which goes through
  // the small-angle branch of exp_so3) gives J_r^-1, also at psi0 = 0 exactly.
  const std::array<double, 11> norms = {0.0,    1.0e-9, 1.0e-4, 1.9e-3, 2.1e-3, 0.0999,
                                        0.1001, 0.3,    1.0,    2.0,    3.0};
  for (double norm : norms) {
    for (const Vec3& psi0 : vectors_of_norm(norm, 3, 13)) {
      const Mat3T<Ad> r = exp_so3(psi0).cast<Ad>() * exp_so3(seeded(Vec3::Zero()));
      const Vec3T<Ad> psi = log_so3(r);
      Mat3 jac;
      for (int i = 0; i < 3; ++i) jac.row(i) = psi(i).derivatives().transpose();
      EXPECT_TRUE(near(ad_value(psi), psi0, kLogNearPiTol));
      EXPECT_TRUE(near(jac, right_jacobian_inverse(psi0), kAutodiffTol)) << "|psi0| = " << norm;
    }
  }
}

TEST(Autodiff, LogDerivativeAgainstFiniteDifferences) {
  // Entries of a general matrix argument perturbed one at a time: d log(R + h E_ij)/dh.
  for (double norm : {0.0, 1.0e-6, 1.0e-3, 0.8, 2.5}) {
    for (const Vec3& psi0 : vectors_of_norm(norm, 2, 17)) {
      const Mat3 r0 = exp_so3(psi0);
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
          Mat3T<Ad> r = r0.cast<Ad>();
          r(i, j) = Ad(r0(i, j), 3, 0);
          const Vec3T<Ad> psi = log_so3(r);
          Vec3 ad;
          for (int k = 0; k < 3; ++k) ad(k) = psi(k).derivatives()(0);
          Mat3 rp = r0, rm = r0;
          rp(i, j) += kFdStep;
          rm(i, j) -= kFdStep;
          const Vec3 fd = (log_so3(rp) - log_so3(rm)) / (2.0 * kFdStep);
          EXPECT_TRUE(near(ad, fd, kFdTol)) << "|psi0| = " << norm << " entry " << i << j;
        }
      }
    }
  }
}

TEST(Autodiff, JacobiansAgainstFiniteDifferences) {
  // d J(psi)/dpsi_k by autodiff against central differences of J, for J_r, J_l, J_r^-1, J_l^-1.
  for (double norm : kNorms) {
    for (const Vec3& psi : vectors_of_norm(norm, 2, 19)) {
      const Vec3T<Ad> a = seeded(psi);
      const std::array<Mat3T<Ad>, 4> ads = {right_jacobian(a), left_jacobian(a),
                                            right_jacobian_inverse(a), left_jacobian_inverse(a)};
      for (int k = 0; k < 3; ++k) {
        const Vec3 p = psi + kFdStep * Vec3::Unit(k), m = psi - kFdStep * Vec3::Unit(k);
        const std::array<Mat3, 4> fds = {
            (right_jacobian(p) - right_jacobian(m)) / (2.0 * kFdStep),
            (left_jacobian(p) - left_jacobian(m)) / (2.0 * kFdStep),
            (right_jacobian_inverse(p) - right_jacobian_inverse(m)) / (2.0 * kFdStep),
            (left_jacobian_inverse(p) - left_jacobian_inverse(m)) / (2.0 * kFdStep)};
        for (int f = 0; f < 4; ++f) {
          EXPECT_TRUE(near(ad_directional(ads[f], Vec3::Unit(k)), fds[f], kFdTol))
              << "|psi| = " << norm << " map " << f << " k " << k;
        }
      }
    }
  }
}

TEST(Autodiff, DerivativesAreContinuousAcrossTheThreshold) {
  // The first derivatives of exp, J_r and J_r^-1 from the two branches agree at the threshold.
  for (const Vec3& n : vectors_of_norm(1.0, 6, 23)) {
    const auto [psi_b, psi_a] = straddle(n, kSmallAngleSquared);
    const Vec3T<Ad> b = seeded(psi_b), a = seeded(psi_a);
    for (int k = 0; k < 3; ++k) {
      const Vec3 e = Vec3::Unit(k);
      EXPECT_TRUE(near(ad_directional(exp_so3(b), e), ad_directional(exp_so3(a), e), kAutodiffTol));
      EXPECT_TRUE(near(ad_directional(right_jacobian(b), e), ad_directional(right_jacobian(a), e),
                       kAutodiffTol));
      EXPECT_TRUE(near(ad_directional(right_jacobian_inverse(b), e),
                       ad_directional(right_jacobian_inverse(a), e), kAutodiffTol));
    }
  }
}

TEST(Autodiff, NestedSecondDerivativeOfExp) {
  // The element tangent differentiates forces that are themselves autodiff gradients: nested
  // AutoDiffScalar. Check d^2 exp(psi)_{01} / dpsi_i dpsi_j against central differences of the
  // first derivatives, including psi = 0.
  for (double norm : {0.0, 1.0e-4, 0.7, 2.0}) {
    for (const Vec3& psi : vectors_of_norm(norm, 2, 29)) {
      Vec3T<Ad2> x;
      for (int k = 0; k < 3; ++k) {
        x(k).value() = Ad(psi(k), 3, k);
        for (int j = 0; j < 3; ++j) x(k).derivatives()(j) = Ad(k == j ? 1.0 : 0.0, Vec3::Zero());
      }
      const Mat3T<Ad2> r = exp_so3(x);
      Mat3 hess;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) hess(i, j) = r(0, 1).derivatives()(i).derivatives()(j);
      Mat3 fd;
      for (int j = 0; j < 3; ++j) {
        const Vec3 p = psi + kFdStep * Vec3::Unit(j), m = psi - kFdStep * Vec3::Unit(j);
        const Mat3T<Ad> rp = exp_so3(seeded(p)), rm = exp_so3(seeded(m));
        fd.col(j) = (rp(0, 1).derivatives() - rm(0, 1).derivatives()) / (2.0 * kFdStep);
      }
      EXPECT_TRUE(near(hess, fd, kFdTol)) << "|psi| = " << norm;
      EXPECT_TRUE(near(hess, hess.transpose(), kAutodiffTol));
    }
  }
}

}  // namespace
}  // namespace flexdyn::rotations
