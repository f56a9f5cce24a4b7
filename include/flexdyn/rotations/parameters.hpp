#pragma once
// Rotation parameters of the paper (seed/000_297067e6f5617de9.txt, section 2 and Appendix A):
// Euler parameters (eqs 4-6), the modified Rodrigues vector (eq 7), their rotation matrices
// (eq A7), their kinematic equations with the angular velocity (eqs 9-13), the curvature of an
// interpolated Rodrigues field (eq 16), conversions to and from rotation matrices and rotation
// vectors, and the re-basing ("switch") that keeps the Rodrigues vector away from theta = pi
// (section 6). Notation and frames: docs/notation.md.
//
// Conventions. A rotation C of angle theta about the unit axis lambda maps initial axes to
// current axes, b_alpha = C a_alpha (eq A1); dR/dt = R [omega_b x] with omega_b in current (b)
// axes. The parameters have the same components in a and b (eq 8), since C lambda = lambda.
//   Rodrigues vector  phi = 2 tan(theta/2) lambda                              (eq 7)
//   Euler parameters  eps = sin(theta/2) lambda, eps4 = cos(theta/2)            (eqs 4, 6)
// Euler parameters are stored as EulerParameters{vec = (eps1, eps2, eps3), scalar = eps4}: the
// paper's order, scalar last. Output files use (q0, q1, q2, q3) = (eps4, eps1, eps2, eps3):
// to_q0123. q and -q are the same rotation; functions that return Euler parameters from a
// rotation choose eps4 >= 0.
//
// Functions the element kernel may differentiate (rotation matrices, rate matrices, curvature)
// are templates on the scalar (double or Eigen::AutoDiffScalar, nested or not); the others are
// plain double functions in parameters.cpp.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "flexdyn/rotations/so3.hpp"

namespace flexdyn::rotations {

using Vec4 = Eigen::Matrix<double, 4, 1>;

/// Euler parameters (eps1, eps2, eps3; eps4) = (sin(theta/2) lambda; cos(theta/2)), eqs (4)-(6).
/// A unit quaternion with the scalar last. Aggregate: EulerParameters{Vec3(...), 1.0}.
template <class S>
struct EulerParametersT {
  Vec3T<S> vec;  // eps = sin(theta/2) lambda, components in a (= b), eq (5)
  S scalar;      // eps4 = cos(theta/2)
};
using EulerParameters = EulerParametersT<double>;

/// Below this squared norm (|phi|^2, |psi|^2, or |eps|^2/eps4^2) the conversions between
/// Rodrigues vector, Euler parameters and rotation vector use Taylor series of their scale
/// factors (three terms, truncation below x^6/7 < 2e-19) instead of closed forms with 0/0 at 0.
inline constexpr double kConversionSmallSquared = 1.0e-6;

/// Default re-basing threshold of the Rodrigues chart: re-base once eps4 < cos(3 pi / 8), i.e.
/// once the rotation from the chart's base exceeds theta = 3 pi / 4 (|phi| > 2 tan(3 pi / 8)
/// = 4.83). Far enough from pi that |phi| stays moderate (the rate matrix T(phi) of eq 13 has
/// singular values sqrt(g), sqrt(g), g with g = 1 + |phi|^2/4, condition number 1/eps4 <= 2.6),
/// far enough from 0 that re-basing is rare.
inline constexpr double kRodriguesRebaseEps4 = 0.38268343236508977;  // cos(3 pi / 8)

// ---------------------------------------------------------------------------------------------
// Rotation matrices

/// Paper eq (A7): C(phi) = I + ([phi x] + [phi x]^2 / 2) / (1 + |phi|^2 / 4). Exact and
/// branch-free for every finite phi (theta = pi only at |phi| = infinity).
template <class S>
Mat3T<S> rotation_from_rodrigues(const Vec3T<S>& phi) {
  const Mat3T<S> k = skew(phi);
  const S denom = S(1) + S(0.25) * phi.squaredNorm();
  return Mat3T<S>::Identity() + (k + S(0.5) * (k * k)) / denom;
}

/// Euler-parameter form of eq (A7): C = (eps4^2 - eps.eps) I + 2 eps eps^T + 2 eps4 [eps x].
/// Orthogonal only for unit q; call normalized() first if q may have drifted.
template <class S>
Mat3T<S> rotation_from_euler(const EulerParametersT<S>& q) {
  const Vec3T<S>& e = q.vec;
  const S& e4 = q.scalar;
  return (e4 * e4 - e.squaredNorm()) * Mat3T<S>::Identity() + S(2) * (e * e.transpose()) +
         S(2) * e4 * skew(e);
}

/// Unit Euler parameters of a rotation matrix, eps4 >= 0, by Shepperd's method (the largest of
/// |eps1..4| is taken from the diagonal, the others from off-diagonal sums): accurate for every
/// rotation, including theta = pi. For a slightly non-orthogonal r the result is normalised.
EulerParameters euler_from_rotation(const Mat3& r);

/// Rodrigues vector of a rotation matrix, via euler_from_rotation: phi = 2 eps / eps4 with
/// eps4 >= 0, so |theta| <= pi. At theta = pi exactly (eps4 = 0) the components are +-infinity
/// (or NaN on the axis-orthogonal ones); near it |phi| = 2 cot((pi - theta)/2) ~ 4/(pi - theta).
/// Check rodrigues_is_safe(euler_from_rotation(r), ...) first where pi can occur.
Vec3 rodrigues_from_rotation(const Mat3& r);

// ---------------------------------------------------------------------------------------------
// Conversions between parameters

/// phi = 2 eps / eps4 (eqs 4, 6, 7). Non-finite for eps4 = 0 (theta = pi). Valid for either sign
/// of q (phi(-q) = phi(q)).
Vec3 rodrigues_from_euler(const EulerParameters& q);

/// eps4 = 1 / sqrt(1 + |phi|^2 / 4), eps = eps4 phi / 2: unit, eps4 > 0.
EulerParameters euler_from_rodrigues(const Vec3& phi);

/// Rotation vector psi = theta lambda of phi: theta = 2 atan(|phi| / 2), |psi| < pi.
Vec3 rotation_vector_from_rodrigues(const Vec3& phi);

/// phi = 2 tan(|psi| / 2) psi / |psi|. Non-finite at |psi| = pi; for pi < |psi| < 2 pi it is
/// the Rodrigues vector of the same rotation (tan changes sign).
Vec3 rodrigues_from_rotation_vector(const Vec3& psi);

/// eps = sin(|psi|/2) psi / |psi|, eps4 = cos(|psi|/2). For |psi| > pi this gives eps4 < 0: the
/// same rotation, on the other sheet (continuous in psi, which integrators may want).
EulerParameters euler_from_rotation_vector(const Vec3& psi);

/// psi with |psi| <= pi: theta = 2 atan2(|eps|, |eps4|), axis sign(eps4) eps / |eps|. Accepts
/// non-unit q (only the direction of (eps, eps4) matters).
Vec3 rotation_vector_from_euler(const EulerParameters& q);

/// (q0, q1, q2, q3) = (eps4, eps1, eps2, eps3): the scalar-first order of output files.
Vec4 to_q0123(const EulerParameters& q);
/// Inverse of to_q0123.
EulerParameters from_q0123(const Vec4& q0123);

// ---------------------------------------------------------------------------------------------
// Algebra of Euler parameters

/// Quaternion product, defined so that C(compose(q1, q2)) = C(q1) C(q2):
/// eps = eps4_1 eps_2 + eps4_2 eps_1 + eps_1 x eps_2, eps4 = eps4_1 eps4_2 - eps_1 . eps_2.
EulerParameters compose(const EulerParameters& q1, const EulerParameters& q2);

/// The inverse rotation of a unit q: (-eps, eps4), C(conjugate(q)) = C(q)^T.
EulerParameters conjugate(const EulerParameters& q);

/// q / |q| (|q|^2 = eps.eps + eps4^2). Precondition: q != 0.
EulerParameters normalized(const EulerParameters& q);

/// True when the Rodrigues vector of q is well conditioned: |eps4| >= eps4_min (> 0). The sign
/// of eps4 does not matter (q and -q give the same phi); |phi| = 2 sqrt(1 - eps4^2) / |eps4|.
bool rodrigues_is_safe(const EulerParameters& q, double eps4_min = kRodriguesRebaseEps4);

// ---------------------------------------------------------------------------------------------
// Kinematic equations (omega_b: angular velocity in current axes b, eq 3; rates in frame B)

/// Paper eqs (10)-(11): d eps/dt = (eps4 omega + eps x omega) / 2, d eps4/dt = -omega . eps / 2.
/// (= q * (omega, 0) / 2 in the quaternion product of compose.) Preserves |q| exactly.
EulerParameters euler_rate(const EulerParameters& q, const Vec3& omega_b);

/// Paper eq (9), inverse of eqs (10)-(11) for unit q:
///   omega = 2 (eps4 d eps/dt - (d eps4/dt) eps - eps x d eps/dt).
/// The paper as printed reads "- eps4 eps" in the middle term; substituting eqs (10)-(11) shows
/// the factor must be d eps4/dt: then omega = (eps4^2 + eps.eps) omega = omega.
Vec3 omega_from_euler_rate(const EulerParameters& q, const EulerParameters& q_dot);

/// d theta / d(eps1, eps2, eps3, eps4) for the rotation of the normalised q / |q|, theta the
/// rotation increment in current axes: eq (9) divided by |q|^2,
///   d theta = 2 (eps4 d eps - d eps4 eps - eps x d eps) / |q|^2
/// (the radial part of dq does not turn the frame).
Eigen::Matrix<double, 3, 4> rotation_increment_per_euler_parameters(const EulerParameters& q);

/// T(phi) of eq (13): d phi/dt = T(phi) omega_b, T = I + [phi x] / 2 + phi phi^T / 4.
/// The same matrix maps a rotation increment in b axes to the increment of phi.
template <class S>
Mat3T<S> rodrigues_rate_matrix(const Vec3T<S>& phi) {
  return Mat3T<S>::Identity() + S(0.5) * skew(phi) + S(0.25) * (phi * phi.transpose());
}

/// T(phi)^-1 of eq (12): omega_b = T^-1 d phi/dt, T^-1 = (I - [phi x] / 2) / (1 + |phi|^2 / 4).
template <class S>
Mat3T<S> rodrigues_rate_matrix_inverse(const Vec3T<S>& phi) {
  const S denom = S(1) + S(0.25) * phi.squaredNorm();
  return (Mat3T<S>::Identity() - S(0.5) * skew(phi)) / denom;
}

/// Paper eq (13): d phi/dt = omega + phi x omega / 2 + phi (phi . omega) / 4.
Vec3 rodrigues_rate(const Vec3& phi, const Vec3& omega_b);

/// Paper eq (12): omega = (d phi/dt - phi x d phi/dt / 2) / (1 + |phi|^2 / 4).
Vec3 omega_from_rodrigues_rate(const Vec3& phi, const Vec3& phi_dot);

/// Paper eq (16): curvature of a section frame field C(phi(s)) in its own (e) axes,
/// chi = (phi' - phi x phi' / 2) / (1 + |phi|^2 / 4), i.e. C^T dC/ds = [chi x]: eq (12) with the
/// arc length s in place of time.
template <class S>
Vec3T<S> rodrigues_curvature(const Vec3T<S>& phi, const Vec3T<S>& dphi_ds) {
  const S denom = S(1) + S(0.25) * phi.squaredNorm();
  return (dphi_ds - S(0.5) * phi.cross(dphi_ds)) / denom;
}

/// The Euler-parameter form of the curvature (section 6: "writing the curvatures ... in terms of
/// Euler parameters"), eq (9) with s in place of t: chi = 2 (eps4 eps' - eps4' eps - eps x eps').
/// Exact for a unit field q(s); C(q)^T dC(q)/ds = [chi x].
template <class S>
Vec3T<S> euler_curvature(const EulerParametersT<S>& q, const EulerParametersT<S>& dq_ds) {
  return S(2) * (q.scalar * dq_ds.vec - dq_ds.scalar * q.vec - q.vec.cross(dq_ds.vec));
}

// ---------------------------------------------------------------------------------------------
// Re-basing near 180 degrees (paper section 6)
//
// The paper integrates phi and notes the singularity at theta = pi, suggesting a switch to Euler
// parameters near it. Instead (to keep three parameters per node and eq 13 unchanged), the
// Rodrigues vector is kept as a local chart around a moving base orientation: R = base * C(phi).
// When the rotation from the base grows past a threshold (eps4 < eps4_min, default theta > 3 pi /
// 4) the chart is re-based, base <- base * C(phi), phi <- 0, which leaves R unchanged. Because phi
// has the same components in the base frame and in the current frame b (eq 8), omega_b needs no
// transformation. phi jumps, so an ODE integrator must restart (re-initialise) after a re-base; a
// static solver must re-base only between iterations or steps. The paper's interpolated element
// kinematics (eqs 16, 17, 55) needs phi relative to R0 and so cannot see a re-based phi; the
// relative kinematics, which sees only poses R, can.

/// R = base * C(phi). base: global components of the chart's reference axes (initially the
/// node's R0); phi: Rodrigues vector of base^T R, components in b.
struct RodriguesChart {
  Mat3 base = Mat3::Identity();
  Vec3 phi = Vec3::Zero();
};

/// base * C(phi).
Mat3 chart_rotation(const RodriguesChart& chart);

/// True when eps4(phi) = 1 / sqrt(1 + |phi|^2 / 4) < eps4_min (also for non-finite phi).
bool chart_needs_rebase(const RodriguesChart& chart, double eps4_min = kRodriguesRebaseEps4);

/// base <- base * C(phi) (re-orthonormalised through unit Euler parameters so that repeated
/// re-basing does not accumulate drift), phi <- 0. Precondition: phi finite.
void rebase(RodriguesChart& chart);

/// Re-bases when chart_needs_rebase; returns whether it did. Precondition: phi finite (a step
/// that carried phi through theta = pi is a failed step, to be rejected and retried shorter).
bool rebase_if_needed(RodriguesChart& chart, double eps4_min = kRodriguesRebaseEps4);

}  // namespace flexdyn::rotations
