#pragma once
// Templated kernels of the Reissner beam element. Scalar S is double or an
// Eigen::AutoDiffScalar (possibly nested), so tangents are the exact derivatives of the
// forces and the forces of the paper's kinematics the exact gradient of its energy.

#include <Eigen/Geometry>
#include <unsupported/Eigen/AutoDiff>

#include "flexdyn/elements/beam.hpp"
#include "flexdyn/rotations/parameters.hpp"
#include "flexdyn/rotations/so3.hpp"

namespace flexdyn::elements::detail {

using rotations::Mat3T;
using rotations::Vec3T;
template <class S>
using Vec12T = Eigen::Matrix<S, 12, 1>;

/// Relative (objective) kinematics. With the section frames carried by the nodes
/// L_k = R_k R_k0^T E0 (DESIGN.md), psi = log(L_i^T L_j) is the relative rotation, the material
/// curvature is kappa = psi / l0 (components in L_i, L_mid and L_j alike: psi is the axis),
/// the midpoint frame L_mid = L_i exp(psi/2), and the force strain (Reissner, paper eq 17 in
/// material form) gamma = L_mid^T (x_j - x_i) / l0 - e1.
///
/// The strains depend on the poses only through Q = L_i^T L_j and u = L_i^T (x_j - x_i) / l0
/// (material components), and the forces on L_i besides. So the kinematics below is a function
/// of (Q, u), and the tangent differentiates it in the material increments of Q and u
/// (beam.cpp), which spares the automatic differentiation every 3x3 product of the frames.
///
/// The maps of psi are applied to vectors, never formed: with h = psi/2 and K_h = [h x],
///   exp(h) = I + a K_h + b K_h^2,   J_l(h) = I + b K_h + c K_h^2,   J_r(psi)^-1 = I + K/2 + d K^2
/// (rotations/so3.hpp), so exp(h) u = u + a h x u + b h x (h x u), and exp(h)^T flips the sign
/// of the K_h term. The four coefficients come from the half angle the logarithm computes.
template <class S>
struct RelativeState {
  Vec3T<S> psi;
  S a, b, c;   // of exp(psi/2) and J_l(psi/2), angle eta = theta/2
  S d;         // of J_r(psi)^-1, angle theta
  Vec3T<S> v;  // L_mid^T (x_j - x_i) / l0 = gamma + e1
  Vec3T<S> gamma;
  Vec3T<S> kappa;
};

/// L_i = R_i S_i, Q = L_i^T L_j and u = L_i^T (x_j - x_i) / l0 of two node poses.
struct RelativeFrames {
  Mat3 l_i;
  Mat3 q;
  Vec3 u;
};

/// a^T b, each entry a dot product of columns, written out: Eigen evaluates a fixed-size
/// Transpose * Matrix product through an out-of-line coefficient kernel.
inline Mat3 transpose_times(const Mat3& a, const Mat3& b) {
  Mat3 out;
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) out(r, c) = a.col(r).dot(b.col(c));
  }
  return out;
}

inline Vec3 transpose_times(const Mat3& a, const Vec3& x) {
  return Vec3(a.col(0).dot(x), a.col(1).dot(x), a.col(2).dot(x));
}

inline RelativeFrames relative_frames(const BeamGeometry& g, const NodePose& i, const NodePose& j) {
  // noalias: Eigen would otherwise evaluate each product into a temporary and copy it, and the
  // copy's packed loads straddle the stores of the product's columns (store-forwarding stalls)
  RelativeFrames fr;
  fr.l_i.noalias() = i.r * g.s_i;
  Mat3 l_j;
  l_j.noalias() = j.r * g.s_j;
  fr.q = transpose_times(fr.l_i, l_j);
  fr.u = transpose_times(fr.l_i, Vec3(j.x - i.x)) * (1.0 / g.l0);
  return fr;
}

/// a = sin(eta)/eta, b = (1 - cos eta)/eta^2, c = (eta - sin eta)/eta^3 at eta = theta/2, and
/// d = 1/theta^2 - cos(eta)/(2 theta sin eta), the coefficients of rotations::exp_so3,
/// right_jacobian and right_jacobian_inverse, from the logarithm that gave psi. Where it took its
/// series (theta < 0.1) all four by their Taylor series, in eta^2 and theta^2 below
/// rotations::kSmallAngleSquared as in so3.hpp; otherwise from the eta, sin eta and cos eta the
/// logarithm computed on the way (no sine or cosine call), a, b, c by their series still below
/// kSmallAngleSquared of eta^2 (theta < 0.2), where their closed forms cancel.
/// b = (sin^2 eta / (1 + cos eta)) / eta^2 since 1 - cos eta = sin^2 eta / (1 + cos eta): no
/// cancellation; 1 + cos eta >= 1 for theta <= pi, where log puts it.
template <class S>
void relative_rotation_coefficients(const rotations::LogWithHalfAngle<S>& lg, S& a, S& b, S& c,
                                    S& d) {
  if (lg.series) {
    const S theta2 = lg.psi.squaredNorm();
    rotations::detail::so3_series_coefficients(S(theta2 * 0.25), a, b, c);
    d = rotations::detail::jr_inverse_series_coefficient(theta2);
    return;
  }
  // The quotients of sin eta and cos eta alone do not wait for eta (atan2), only 1/eta does.
  const S cot_eta = lg.cos_eta / lg.sin_eta;
  const S one_minus_cos = lg.sin_eta * lg.sin_eta / (1.0 + lg.cos_eta);
  const S inv_eta = 1.0 / lg.eta;
  d = (inv_eta - cot_eta) * inv_eta * 0.25;  // 1/theta^2 = 1/(4 eta^2)
  const S eta2 = lg.eta * lg.eta;
  if (rotations::value_of(eta2) < rotations::kSmallAngleSquared) {
    rotations::detail::so3_series_coefficients(eta2, a, b, c);
    return;
  }
  a = lg.sin_eta * inv_eta;
  b = one_minus_cos * (inv_eta * inv_eta);
  c = (lg.eta - lg.sin_eta) * (inv_eta * inv_eta * inv_eta);
}

template <class S>
RelativeState<S> relative_kinematics(const Mat3T<S>& q, const Vec3T<S>& u, double l0) {
  RelativeState<S> st;
  const rotations::LogWithHalfAngle<S> lg = rotations::log_so3_with_half_angle<S>(q);
  st.psi = lg.psi;
  st.kappa = st.psi * (1.0 / l0);
  relative_rotation_coefficients<S>(lg, st.a, st.b, st.c, st.d);
  // v = L_mid^T (x_j - x_i) / l0 = exp(h)^T u
  const Vec3T<S> h = st.psi * 0.5;
  const Vec3T<S> hu = h.cross(u);
  st.v = u - hu * st.a + h.cross(hu) * st.b;
  // all three components at once: a store into one lane of v would stall the packed loads of
  // gamma that follow (store forwarding)
  st.gamma = Vec3T<S>(st.v(0) - 1.0, st.v(1), st.v(2));
  return st;
}

/// Resultants of the relative kinematics as material vectors: the forces are
/// f_j = -f_i = L_i y and the moments S_i g_i, S_j g_j (node axes).
template <class S>
struct RelativeResultants {
  Vec3T<S> y;  // exp(psi/2) N: L_mid N in L_i components
  Vec3T<S> g_i;
  Vec3T<S> g_j;
};

/// Gradient of U = l0/2 (gamma.N + kappa.M) for the relative kinematics, derived by hand:
/// with the material variations dalpha_k = S_k^T dtheta_k of the node section frames,
///   dpsi  = J_r(psi)^-1 dalpha_j - J_l(psi)^-1 dalpha_i,
///   dbeta = exp(-psi/2) dalpha_i + J_r(psi/2) dpsi / 2        (variation of L_mid),
///   dgamma = L_mid^T (dx_j - dx_i) / l0 + v x dbeta,   dkappa = dpsi / l0,
/// so dU = (L_mid N).(dx_j - dx_i) + w.dbeta + M.dpsi with w = l0 N x v. Collecting terms with
/// mu = M + J_r(psi/2)^T w / 2:  g_j = J_r(psi)^-T mu,  g_i = exp(psi/2) w - J_l(psi)^-T mu,
/// and J_r^-T = J_l^-1, J_l^-T = J_r^-1.
/// With `prestress`, its resultants are added to N and M (held fixed: the geometric stiffness of
/// a stress state, for linearized buckling).
template <class S>
RelativeResultants<S> relative_resultants(const RelativeState<S>& st, const BeamStiffness& c,
                                          double l0, const BeamSection* prestress = nullptr) {
  Vec3T<S> n = st.gamma.cwiseProduct(c.force);
  Vec3T<S> m = st.kappa.cwiseProduct(c.moment);
  if (prestress) {
    n += prestress->force.cast<S>();
    m += prestress->moment.cast<S>();
  }
  const Vec3T<S> h = st.psi * 0.5;
  RelativeResultants<S> out;
  const Vec3T<S> hn = h.cross(n);
  out.y = n + hn * st.a + h.cross(hn) * st.b;
  const Vec3T<S> w = n.cross(st.v) * l0;
  const Vec3T<S> hw = h.cross(w);
  const Vec3T<S> hhw = h.cross(hw);
  // mu = M + J_r(h)^T w / 2 = M + J_l(h) w / 2
  const Vec3T<S> mu = m + (w + hw * st.b + hhw * st.c) * 0.5;
  const Vec3T<S> pm = st.psi.cross(mu);
  const Vec3T<S> ppm = st.psi.cross(pm) * st.d;
  // g_j = J_r(psi)^-T mu,  g_i = exp(h) w - J_r(psi)^-1 mu
  out.g_j = mu - pm * 0.5 + ppm;
  out.g_i = w + hw * st.a + hhw * st.b - (mu + pm * 0.5 + ppm);
  return out;
}

/// Internal forces of the relative kinematics, [f_i, m_i, f_j, m_j]. Flattened (every call
/// inlined: the logarithm, the coefficients, the frames and the resultants) so that the
/// intermediate vectors stay in registers instead of passing through returned structs.
[[gnu::flatten]] inline void relative_forces(const BeamGeometry& g, const BeamStiffness& c,
                                             const NodePose& i, const NodePose& j, Vec12& f) {
  const RelativeFrames fr = relative_frames(g, i, j);
  const RelativeResultants<double> res =
      relative_resultants(relative_kinematics<double>(fr.q, fr.u, g.l0), c, g.l0);
  const Vec3 f_j = fr.l_i * res.y;
  f.segment<3>(0) = -f_j;
  f.segment<3>(3).noalias() = g.s_i * res.g_i;
  f.segment<3>(6) = f_j;
  f.segment<3>(9).noalias() = g.s_j * res.g_j;
}

/// The paper's kinematics: nodal Rodrigues vectors phi_k (of C_k = R_k0^T R_k, components in a_k)
/// turned into E0 components (T_k of eq 55), linearly interpolated (eqs 55, 61) and evaluated at
/// the Gauss point: section rotation Lambda = C(phi_mid) (eq A7), curvature eq (16)
/// chi = (phi' - phi x phi' / 2) / (1 + |phi|^2 / 4), strain eq (17)
/// gamma = Lambda^T (E1_0 + u') - e1 (E0 components of u' = (u_j - u_i) / l0).
template <class S>
void paper_kinematics(const BeamGeometry& g, const Vec3T<S>& x_i, const Vec3T<S>& phi_i,
                      const Vec3T<S>& x_j, const Vec3T<S>& phi_j, Vec3T<S>& gamma,
                      Vec3T<S>& kappa) {
  const Vec3T<S> p_i = g.s_i.transpose().cast<S>() * phi_i;
  const Vec3T<S> p_j = g.s_j.transpose().cast<S>() * phi_j;
  const S inv_l0 = S(1.0 / g.l0);
  const Vec3T<S> phi = (p_i + p_j) * S(0.5);
  const Vec3T<S> dphi = (p_j - p_i) * inv_l0;
  const S denom = S(1) + phi.squaredNorm() * S(0.25);
  kappa = (dphi - phi.cross(dphi) * S(0.5)) / denom;
  const Mat3T<S> lambda = rotations::rotation_from_rodrigues(phi);  // eq (A7)
  gamma = lambda.transpose() * (g.frame0.transpose().cast<S>() * (x_j - x_i) * inv_l0) -
          Vec3T<S>::UnitX();
}

template <class S>
S energy_from_strains(const BeamGeometry& g, const BeamStiffness& c, const Vec3T<S>& gamma,
                      const Vec3T<S>& kappa) {
  const S e = gamma.dot(c.force.cast<S>().cwiseProduct(gamma)) +
              kappa.dot(c.moment.cast<S>().cwiseProduct(kappa));
  return e * S(0.5 * g.l0);
}

/// T(phi) of paper eq (13): d phi/dt = T(phi) omega with T = I + [phi x]/2 + phi phi^T / 4.
template <class S>
Mat3T<S> rodrigues_rate_matrix(const Vec3T<S>& phi) {
  return Mat3T<S>::Identity() + rotations::skew(phi) * S(0.5) + phi * phi.transpose() * S(0.25);
}

/// Forces of the paper's kinematics: gradient of its energy by forward-mode automatic
/// differentiation in (x_i, phi_i, x_j, phi_j), then moments conjugate to dtheta in node axes,
/// m_k = T(phi_k)^T dU/dphi_k, since a rotation increment dtheta changes phi by T(phi) dtheta.
template <class S>
Vec12T<S> paper_forces(const BeamGeometry& g, const BeamStiffness& c, const Vec3T<S>& x_i,
                       const Vec3T<S>& phi_i, const Vec3T<S>& x_j, const Vec3T<S>& phi_j) {
  using Inner = Eigen::AutoDiffScalar<Vec12T<S>>;
  Vec3T<Inner> ax_i, aphi_i, ax_j, aphi_j;
  for (int k = 0; k < 3; ++k) {
    ax_i(k) = Inner(x_i(k), 12, k);
    aphi_i(k) = Inner(phi_i(k), 12, 3 + k);
    ax_j(k) = Inner(x_j(k), 12, 6 + k);
    aphi_j(k) = Inner(phi_j(k), 12, 9 + k);
  }
  Vec3T<Inner> gamma, kappa;
  paper_kinematics(g, ax_i, aphi_i, ax_j, aphi_j, gamma, kappa);
  const Inner u = energy_from_strains(g, c, gamma, kappa);
  const Vec12T<S>& d = u.derivatives();
  Vec12T<S> f = d;
  f.template segment<3>(3) = rodrigues_rate_matrix(phi_i).transpose() * d.template segment<3>(3);
  f.template segment<3>(9) = rodrigues_rate_matrix(phi_j).transpose() * d.template segment<3>(9);
  return f;
}

}  // namespace flexdyn::elements::detail
