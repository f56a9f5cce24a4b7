#pragma once
// Exponential and logarithm on SO(3) and their tangent operators, templated on the scalar
// so that element kernels can be differentiated by forward-mode automatic differentiation.
//
// Conventions: psi is a rotation vector (angle theta = |psi|, axis psi/theta);
// K = [psi x] its skew matrix. exp(psi + d) = exp(psi) exp(J_r(psi) d) = exp(J_l(psi) d) exp(psi)
// to first order in d. Every function branches on the value of theta^2 (log_so3: of
// sin^2(theta/2)) only, so the small-angle series stay differentiable at theta = 0, and both
// branches agree with each other, in value and first derivative, to a few ulps at the switch.

#include <Eigen/Core>
#include <cmath>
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

/// log_so3 switches to a series below this |v|^2 = sin^2(theta/2): there the closed form
/// 2 atan2(|v|, w) / |v| has no cancellation, and the series (three terms of atan(x)/x,
/// truncation x^6/7 < 2e-19) only avoids the 1/|v| at |v| = 0 and its derivative.
inline constexpr double kSmallHalfSineSquared = 1.0e-6;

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
/// Coefficients a = sin(theta)/theta, b = (1 - cos theta)/theta^2, c = (theta - sin theta)/theta^3.
/// b is evaluated as (sin(theta/2)/(theta/2))^2 / 2, which has no cancellation.
template <class S>
void so3_coefficients(const S& theta2, S& a, S& b, S& c) {
  using std::sin;
  using std::sqrt;
  if (value_of(theta2) < kSmallAngleSquared) {
    const S& t = theta2;
    a = S(1) - t * (S(1.0 / 6) - t * (S(1.0 / 120) - t * (S(1.0 / 5040) - t * S(1.0 / 362880))));
    b = S(0.5) -
        t * (S(1.0 / 24) - t * (S(1.0 / 720) - t * (S(1.0 / 40320) - t * S(1.0 / 3628800))));
    c = S(1.0 / 6) -
        t * (S(1.0 / 120) - t * (S(1.0 / 5040) - t * (S(1.0 / 362880) - t * S(1.0 / 39916800))));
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
    const S& t = theta2;
    d = S(1.0 / 12) +
        t * (S(1.0 / 720) + t * (S(1.0 / 30240) + t * (S(1.0 / 1209600) + t * S(1.0 / 47900160))));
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

/// Logarithm: the rotation vector psi with |psi| in [0, pi] and exp(psi) = r. Goes through the
/// unit quaternion (Shepperd's choice of the largest pivot) so it stays accurate near 0 and pi:
/// psi = 2 atan2(|v|, w) v / |v| with w >= 0.
template <class S>
Vec3T<S> log_so3(const Mat3T<S>& r) {
  using std::atan2;
  using std::sqrt;
  const S tr = r.trace();
  S w;
  Vec3T<S> v;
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
  const S s2 = v.squaredNorm();
  S f;  // psi = f v with f = 2 atan2(|v|, w) / |v|
  if (value_of(s2) < kSmallHalfSineSquared) {
    const S w2 = w * w;
    f = (S(2) / w) * (S(1) - s2 / (S(3) * w2) + s2 * s2 / (S(5) * w2 * w2));
  } else {
    const S s = sqrt(s2);
    f = S(2) * atan2(s, w) / s;
  }
  return v * f;
}

}  // namespace flexdyn::rotations
