#pragma once
// Exponential and logarithm on SO(3) and their tangent operators, templated on the scalar
// so that element kernels can be differentiated by forward-mode automatic differentiation.
//
// Conventions: psi is a rotation vector (angle theta = |psi|, axis psi/theta);
// K = [psi x] its skew matrix. exp(psi + d) = exp(psi) exp(J_r(psi) d) = exp(J_l(psi) d) exp(psi)
// to first order in d. Every function branches on the value of theta^2 (log_so3: of
// tan^2(theta/2)) only, so the small-angle series stay differentiable at theta = 0, and both
// branches agree with each other, in value and first derivative, to a few ulps at the switch.

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <type_traits>

namespace flexdyn::rotations {

template <class S>
using Vec3T = Eigen::Matrix<S, 3, 1>;
template <class S>
using Mat3T = Eigen::Matrix<S, 3, 3>;
using Vec3 = Vec3T<double>;
using Mat3 = Mat3T<double>;

/// The double value of a scalar that may be an automatic-differentiation type (nested or not).
inline double value_of(double x) {
  return x;
}
template <class S>
double value_of(const S& x) {
  return value_of(x.value());
}

/// Below this theta^2 (theta < 0.1) the coefficients of exp, J_r and J_r^-1 are evaluated by
/// their Taylor series through theta^8 (truncation below 3e-18) instead of the closed forms.
/// The closed forms theta - sin(theta) and 1 - (theta/2) cot(theta/2) lose about
/// log10(1/theta^2) digits to cancellation, and their automatic derivatives (eps/theta^3)
/// lose more: at theta >= 0.1 both values and first derivatives stay within a few ulps.
inline constexpr double kSmallAngleSquared = 1.0e-2;

/// log_so3 takes a series below this tan^2(theta/2) = |v|^2 / w^2 (theta < 2 atan(0.05) =
/// 0.09992): psi = (2 / w) (atan(x) / x) v with x = |v| / w, and atan(x) / x = sum_k (-1)^k
/// x^2k / (2k + 1) through x^10 (truncation x^12 / 13 < 2e-17 relative). The closed form
/// 2 atan2(|v|, w) / |v| has no cancellation there; the series spares its square root, atan2
/// and division, and the 1/|v| at |v| = 0, in the common case of the small relative rotations of
/// a fine mesh. Just below theta = 0.1 so that the maps of psi take their series
/// (kSmallAngleSquared on theta^2) wherever log_so3 does.
inline constexpr double kLogSeriesTanSquared = 2.5e-3;

/// [v x]: skew(v) w = v x w.
template <class S>
Mat3T<S> skew(const Vec3T<S>& v) {
  Mat3T<S> k;
  k << S(0), -v.z(), v.y(), v.z(), S(0), -v.x(), -v.y(), v.x(), S(0);
  return k;
}

/// The axial vector of the skew part of m: unskew(skew(v)) = v.
template <class S>
Vec3T<S> unskew(const Mat3T<S>& m) {
  return Vec3T<S>(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1)) * S(0.5);
}

namespace detail {
/// The Taylor series of the coefficients a, b, c of so3_coefficients (below) in t = theta^2
/// through t^4, for t < kSmallAngleSquared.
template <class S>
void so3_series_coefficients(const S& t, S& a, S& b, S& c) {
  a = S(1) - t * (S(1.0 / 6) - t * (S(1.0 / 120) - t * (S(1.0 / 5040) - t * S(1.0 / 362880))));
  b = S(0.5) - t * (S(1.0 / 24) - t * (S(1.0 / 720) - t * (S(1.0 / 40320) - t * S(1.0 / 3628800))));
  c = S(1.0 / 6) -
      t * (S(1.0 / 120) - t * (S(1.0 / 5040) - t * (S(1.0 / 362880) - t * S(1.0 / 39916800))));
}

/// The coefficient d = 1/theta^2 - (1 + cos theta)/(2 theta sin theta) of J_r^-1 (below) by its
/// series |B_2n| t^(n-1) / (2n)! in t = theta^2 through t^4, for t < kSmallAngleSquared.
template <class S>
S jr_inverse_series_coefficient(const S& t) {
  return S(1.0 / 12) +
         t * (S(1.0 / 720) + t * (S(1.0 / 30240) + t * (S(1.0 / 1209600) + t * S(1.0 / 47900160))));
}

/// Coefficients a = sin(theta)/theta, b = (1 - cos theta)/theta^2, c = (theta - sin theta)/theta^3.
/// b is evaluated as (sin(theta/2)/(theta/2))^2 / 2, which has no cancellation.
template <class S>
void so3_coefficients(const S& theta2, S& a, S& b, S& c) {
  using std::sin;
  using std::sqrt;
  if (value_of(theta2) < kSmallAngleSquared) {
    so3_series_coefficients(theta2, a, b, c);
  } else {
    const S theta = sqrt(theta2);
    const S s = sin(theta);
    const S half = theta * S(0.5);
    const S sinc_half = sin(half) / half;
    a = s / theta;
    b = S(0.5) * sinc_half * sinc_half;
    c = (theta - s) / (theta2 * theta);
  }
}
}  // namespace detail

/// Rodrigues' formula: exp(K) = I + sin(theta)/theta K + (1 - cos theta)/theta^2 K^2.
template <class S>
Mat3T<S> exp_so3(const Vec3T<S>& psi) {
  S a, b, c;
  detail::so3_coefficients(S(psi.squaredNorm()), a, b, c);
  const Mat3T<S> k = skew(psi);
  return Mat3T<S>::Identity() + a * k + b * (k * k);
}

/// Right Jacobian J_r(psi) = I - (1 - cos theta)/theta^2 K + (theta - sin theta)/theta^3 K^2.
template <class S>
Mat3T<S> right_jacobian(const Vec3T<S>& psi) {
  S a, b, c;
  detail::so3_coefficients(S(psi.squaredNorm()), a, b, c);
  const Mat3T<S> k = skew(psi);
  return Mat3T<S>::Identity() - b * k + c * (k * k);
}

/// Left Jacobian J_l(psi) = J_r(-psi) = J_r(psi)^T.
template <class S>
Mat3T<S> left_jacobian(const Vec3T<S>& psi) {
  return right_jacobian(Vec3T<S>(-psi));
}

/// J_r(psi)^-1 = I + K/2 + (1/theta^2 - (1 + cos theta)/(2 theta sin theta)) K^2.
/// The coefficient is evaluated as 1/theta^2 - cos(theta/2)/(2 theta sin(theta/2)), which keeps
/// full precision near theta = pi (1 + cos theta loses it); singular at theta = 2 pi. Near 0 it is
/// the series |B_2n| theta^(2n-2) / (2n)! = 1/12 + theta^2/720 + theta^4/30240 + ...
template <class S>
Mat3T<S> right_jacobian_inverse(const Vec3T<S>& psi) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const S theta2 = psi.squaredNorm();
  S d;
  if (value_of(theta2) < kSmallAngleSquared) {
    d = detail::jr_inverse_series_coefficient(theta2);
  } else {
    const S theta = sqrt(theta2);
    const S half = theta * S(0.5);
    d = S(1) / theta2 - cos(half) / (S(2) * theta * sin(half));
  }
  const Mat3T<S> k = skew(psi);
  return Mat3T<S>::Identity() + S(0.5) * k + d * (k * k);
}

/// J_l(psi)^-1 = J_r(-psi)^-1.
template <class S>
Mat3T<S> left_jacobian_inverse(const Vec3T<S>& psi) {
  return right_jacobian_inverse(Vec3T<S>(-psi));
}

/// The logarithm and the half angle eta = theta/2 with its sine and cosine, which the closed
/// form computes on the way: callers that also need functions of eta (the maps of psi/2) are
/// spared a sincos. When `series` is set, psi came from the series (theta < 0.1, see
/// kLogSeriesTanSquared) and eta, sin_eta, cos_eta are NaN: there the maps' own series in
/// theta^2 = |psi|^2 apply.
template <class S>
struct LogWithHalfAngle {
  Vec3T<S> psi;
  bool series = false;
  S eta, sin_eta, cos_eta;
};

namespace detail {
/// atan(x) / x = 1 - x^2/3 + x^4/5 - ... through x^10, in x2 = x^2 < kLogSeriesTanSquared.
template <class S>
S atan_over_x_series(const S& x2) {
  return S(1) - x2 * (S(1.0 / 3) -
                      x2 * (S(1.0 / 5) - x2 * (S(1.0 / 7) - x2 * (S(1.0 / 9) - x2 * S(1.0 / 11)))));
}

/// Whether the trace is Shepperd's pivot (w the largest component of the unit quaternion):
/// always so for theta <= pi/2, since then 1 + cos theta >= (1 - cos theta) n_k^2, i.e.
/// tr >= r_kk.
template <class S>
bool trace_is_pivot(const Mat3T<S>& r) {
  const double t = value_of(r.trace());
  return t >= value_of(r(0, 0)) && t >= value_of(r(1, 1)) && t >= value_of(r(2, 2));
}

/// The logarithm for the trace pivot. The skew part k = (r21 - r12, r02 - r20, r10 - r01) = 4 w v
/// and c = 1 + tr = 4 w^2 of the unit quaternion (w, v) = (cos eta, sin eta n) are
/// (|k|, c) = 4 w (sin eta, cos eta), so without w itself: eta = atan2(|k|, c),
/// psi = 2 eta k / |k|, and tan^2 eta = |k|^2 / c^2. Below kLogSeriesTanSquared of it,
/// psi = 2 (atan(x) / x) k / c with x = |k| / c: no square root and no atan2. c >= 1 whenever the
/// trace is the pivot.
template <class S>
void log_trace_pivot(const Mat3T<S>& r, LogWithHalfAngle<S>& out) {
  using std::atan2;
  using std::sqrt;
  const S c = S(1) + r.trace();
  const Vec3T<S> k(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
  const S k2 = k.squaredNorm();
  const double c_value = value_of(c);
  out.series = value_of(k2) < kLogSeriesTanSquared * c_value * c_value;
  if (out.series) {
    const S inv_c = S(1) / c;
    out.psi = k * (S(2) * atan_over_x_series(S(k2 * inv_c * inv_c)) * inv_c);
    out.eta = out.sin_eta = out.cos_eta = S(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  const S k_norm = sqrt(k2);
  const S two_over_k = S(2) / k_norm;  // evaluated while atan2 runs, not after it
  out.eta = atan2(k_norm, c);
  out.psi = k * (out.eta * two_over_k);
  // normalised, so that they are sin and cos of eta to round-off even for a matrix that is a
  // rotation only to round-off
  const S inv_norm = S(1) / sqrt(k2 + c * c);
  out.sin_eta = k_norm * inv_norm;
  out.cos_eta = c * inv_norm;
}

/// The unit quaternion (w, v), w >= 0, of a rotation matrix by Shepperd's method: the largest of
/// w, |v_x|, |v_y|, |v_z| is taken from the diagonal, so it stays accurate near 0 and pi.
template <class S>
void unit_quaternion(const Mat3T<S>& r, S& w, Vec3T<S>& v) {
  using std::sqrt;
  const S tr = r.trace();
  const double t = value_of(tr);
  const double d0 = value_of(r(0, 0)), d1 = value_of(r(1, 1)), d2 = value_of(r(2, 2));
  if (t >= d0 && t >= d1 && t >= d2) {
    const S s = sqrt(S(1) + tr) * S(2);  // s = 4 w
    w = s / S(4);
    v = Vec3T<S>(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1)) / s;
  } else if (d0 >= d1 && d0 >= d2) {
    const S s = sqrt(S(1) + r(0, 0) - r(1, 1) - r(2, 2)) * S(2);  // s = 4 v_x
    w = (r(2, 1) - r(1, 2)) / s;
    v = Vec3T<S>(s / S(4), (r(0, 1) + r(1, 0)) / s, (r(0, 2) + r(2, 0)) / s);
  } else if (d1 >= d2) {
    const S s = sqrt(S(1) + r(1, 1) - r(0, 0) - r(2, 2)) * S(2);  // s = 4 v_y
    w = (r(0, 2) - r(2, 0)) / s;
    v = Vec3T<S>((r(0, 1) + r(1, 0)) / s, s / S(4), (r(1, 2) + r(2, 1)) / s);
  } else {
    const S s = sqrt(S(1) + r(2, 2) - r(0, 0) - r(1, 1)) * S(2);  // s = 4 v_z
    w = (r(1, 0) - r(0, 1)) / s;
    v = Vec3T<S>((r(0, 2) + r(2, 0)) / s, (r(1, 2) + r(2, 1)) / s, s / S(4));
  }
  if (value_of(w) < 0.0) {
    w = -w;
    v = -v;
  }
}

/// The logarithm for the other pivots (theta > pi/2): psi = 2 atan2(|v|, w) v / |v| of the unit
/// quaternion, which stays accurate up to pi.
template <class S>
void log_other_pivot(const Mat3T<S>& r, LogWithHalfAngle<S>& out) {
  using std::atan2;
  using std::sqrt;
  S w;
  Vec3T<S> v;
  unit_quaternion(r, w, v);
  const S s2 = v.squaredNorm();
  const S s = sqrt(s2);
  out.series = false;
  out.eta = atan2(s, w);
  out.psi = v * (S(2) * out.eta / s);
  const S inv_norm = S(1) / sqrt(s2 + w * w);
  out.sin_eta = s * inv_norm;
  out.cos_eta = w * inv_norm;
}
}  // namespace detail

/// log_so3 with the half angle (LogWithHalfAngle).
template <class S>
LogWithHalfAngle<S> log_so3_with_half_angle(const Mat3T<S>& r) {
  LogWithHalfAngle<S> out;
  if (detail::trace_is_pivot(r)) {
    detail::log_trace_pivot(r, out);
  } else {
    detail::log_other_pivot(r, out);
  }
  return out;
}

/// Logarithm: the rotation vector psi with |psi| in [0, pi] and exp(psi) = r. Goes through the
/// unit quaternion (w, v) (Shepperd's choice of the largest pivot) so it stays accurate near 0 and
/// pi: psi = 2 atan2(|v|, w) v / |v| with w >= 0, by the series of atan(x)/x, x = |v| / w, below
/// kLogSeriesTanSquared of x^2.
template <class S>
Vec3T<S> log_so3(const Mat3T<S>& r) {
  return log_so3_with_half_angle(r).psi;
}

}  // namespace flexdyn::rotations
