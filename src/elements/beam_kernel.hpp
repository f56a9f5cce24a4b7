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
/// of the K_h term. The four coefficients come from one sine and cosine of theta/2.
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

inline RelativeFrames relative_frames(const BeamGeometry& g, const NodePose& i, const NodePose& j) {
  RelativeFrames fr;
  fr.l_i = i.r * g.s_i;
  const Mat3 l_j = j.r * g.s_j;
  fr.q = fr.l_i.transpose() * l_j;
  fr.u = fr.l_i.transpose() * (j.x - i.x) * (1.0 / g.l0);
  return fr;
}

/// a = sin(eta)/eta, b = (1 - cos eta)/eta^2, c = (eta - sin eta)/eta^3 at eta = theta/2, and
/// d = 1/theta^2 - cos(eta)/(2 theta sin eta), the coefficients of rotations::exp_so3,
/// right_jacobian and right_jacobian_inverse. Same branches as those: below
/// rotations::kSmallAngleSquared of eta^2 (a, b, c) and of theta^2 (d) their Taylor series.
/// b = a^2 / (1 + cos eta) since 1 - cos eta = sin^2 eta / (1 + cos eta): no cancellation, and
/// no second sine (so3.hpp takes sin(eta/2)); 1 + cos eta >= 1 for theta <= pi, where log puts it.
template <class S>
void relative_rotation_coefficients(const S& theta2, S& a, S& b, S& c, S& d) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const S eta2 = theta2 * 0.25;
  const bool series_eta = rotations::value_of(eta2) < rotations::kSmallAngleSquared;
  const bool series_theta = rotations::value_of(theta2) < rotations::kSmallAngleSquared;
  if (series_eta) {
    rotations::detail::so3_coefficients(eta2, a, b, c);  // its series branch
  }
  if (series_theta) {
    // |B_2n| theta^(2n-2) / (2n)!, as in rotations::right_jacobian_inverse
    const S& t = theta2;
    d = 1.0 / 12 + t * (1.0 / 720 + t * (1.0 / 30240 + t * (1.0 / 1209600 + t * (1.0 / 47900160))));
    return;
  }
  const S eta = sqrt(eta2);
  const S sin_eta = sin(eta);
  const S cos_eta = cos(eta);
  const S inv_eta = 1.0 / eta;
  d = (inv_eta - cos_eta / sin_eta) * inv_eta * 0.25;  // 1/theta^2 = 1/(4 eta^2)
  if (!series_eta) {
    a = sin_eta * inv_eta;
    b = a * a / (1.0 + cos_eta);
    c = (eta - sin_eta) * (inv_eta * inv_eta * inv_eta);
  }
}

template <class S>
RelativeState<S> relative_kinematics(const Mat3T<S>& q, const Vec3T<S>& u, double l0) {
  RelativeState<S> st;
  st.psi = rotations::log_so3<S>(q);
  st.kappa = st.psi * (1.0 / l0);
  relative_rotation_coefficients<S>(st.psi.squaredNorm(), st.a, st.b, st.c, st.d);
  // v = L_mid^T (x_j - x_i) / l0 = exp(h)^T u
  const Vec3T<S> h = st.psi * 0.5;
  const Vec3T<S> hu = h.cross(u);
  st.v = u - hu * st.a + h.cross(hu) * st.b;
  st.gamma = st.v;
  st.gamma(0) -= 1.0;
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

/// Internal forces of the relative kinematics, [f_i, m_i, f_j, m_j].
inline void relative_forces(const BeamGeometry& g, const BeamStiffness& c, const NodePose& i,
                            const NodePose& j, Vec12& f) {
  const RelativeFrames fr = relative_frames(g, i, j);
  const RelativeResultants<double> res =
      relative_resultants(relative_kinematics<double>(fr.q, fr.u, g.l0), c, g.l0);
  const Vec3 f_j = fr.l_i * res.y;
  f.segment<3>(0) = -f_j;
  f.segment<3>(3) = g.s_i * res.g_i;
  f.segment<3>(6) = f_j;
  f.segment<3>(9) = g.s_j * res.g_j;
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
