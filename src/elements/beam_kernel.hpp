#pragma once
// Templated kernels of the Reissner beam element. Scalar S is double or an
// Eigen::AutoDiffScalar (possibly nested), so tangents are the exact derivatives of the
// forces and the forces of the paper's kinematics the exact gradient of its energy.

#include <unsupported/Eigen/AutoDiff>

#include "flexdyn/elements/beam.hpp"
#include "flexdyn/rotations/so3.hpp"

namespace flexdyn::elements::detail {

using rotations::Mat3T;
using rotations::Vec3T;
template <class S>
using Vec12T = Eigen::Matrix<S, 12, 1>;

template <class S>
struct PoseT {
  Vec3T<S> x;
  Mat3T<S> r;
};

/// Relative (objective) kinematics. With the section frames carried by the nodes
/// L_k = R_k R_k0^T E0 (DESIGN.md), psi = log(L_i^T L_j) is the relative rotation, the material
/// curvature is kappa = psi / l0 (components in L_i, L_mid and L_j alike: psi is the axis),
/// the midpoint frame L_mid = L_i exp(psi/2), and the force strain (Reissner, paper eq 17 in
/// material form) gamma = L_mid^T (x_j - x_i) / l0 - e1.
template <class S>
struct RelativeState {
  Vec3T<S> psi;
  Mat3T<S> half_rotation;  // exp(psi / 2)
  Mat3T<S> l_mid;
  Vec3T<S> v;  // L_mid^T (x_j - x_i) / l0 = gamma + e1
  Vec3T<S> gamma;
  Vec3T<S> kappa;
};

template <class S>
RelativeState<S> relative_kinematics(const BeamGeometry& g, const PoseT<S>& i, const PoseT<S>& j) {
  RelativeState<S> st;
  const Mat3T<S> l_i = i.r * g.s_i.cast<S>();
  const Mat3T<S> l_j = j.r * g.s_j.cast<S>();
  st.psi = rotations::log_so3<S>(Mat3T<S>(l_i.transpose() * l_j));
  const S inv_l0 = S(1.0 / g.l0);
  st.kappa = st.psi * inv_l0;
  st.half_rotation = rotations::exp_so3<S>(Vec3T<S>(st.psi * S(0.5)));
  st.l_mid = l_i * st.half_rotation;
  st.v = st.l_mid.transpose() * (j.x - i.x) * inv_l0;
  st.gamma = st.v - Vec3T<S>::UnitX();
  return st;
}

/// Gradient of U = l0/2 (gamma.N + kappa.M) for the relative kinematics, derived by hand:
/// with the material variations dalpha_k = S_k^T dtheta_k of the node section frames,
///   dpsi  = J_r(psi)^-1 dalpha_j - J_l(psi)^-1 dalpha_i,
///   dbeta = exp(-psi/2) dalpha_i + J_r(psi/2) dpsi / 2        (variation of L_mid),
///   dgamma = L_mid^T (dx_j - dx_i) / l0 + v x dbeta,   dkappa = dpsi / l0,
/// so dU = (L_mid N).(dx_j - dx_i) + w.dbeta + M.dpsi with w = l0 N x v. Collecting terms with
/// mu = M + J_r(psi/2)^T w / 2:  g_j = J_r(psi)^-T mu,  g_i = exp(psi/2) w - J_l(psi)^-T mu,
/// and J_r^-T = J_l^-1, J_l^-T = J_r^-1.
template <class S>
Vec12T<S> relative_forces(const BeamGeometry& g, const BeamStiffness& c, const PoseT<S>& i,
                          const PoseT<S>& j, RelativeState<S>* state_out = nullptr) {
  const RelativeState<S> st = relative_kinematics(g, i, j);
  const Vec3T<S> n = c.force.cast<S>().cwiseProduct(st.gamma);
  const Vec3T<S> m = c.moment.cast<S>().cwiseProduct(st.kappa);
  const Vec3T<S> f_j = st.l_mid * n;
  const Vec3T<S> w = n.cross(st.v) * S(g.l0);
  const Vec3T<S> half_psi = st.psi * S(0.5);
  // J_r(psi/2)^T w = J_l(psi/2) w
  const Vec3T<S> mu = m + rotations::left_jacobian<S>(half_psi) * w * S(0.5);
  const Mat3T<S> jr_inv = rotations::right_jacobian_inverse<S>(st.psi);
  const Vec3T<S> g_j = jr_inv.transpose() * mu;
  const Vec3T<S> g_i = st.half_rotation * w - jr_inv * mu;
  Vec12T<S> f;
  f.template segment<3>(0) = -f_j;
  f.template segment<3>(3) = g.s_i.cast<S>() * g_i;
  f.template segment<3>(6) = f_j;
  f.template segment<3>(9) = g.s_j.cast<S>() * g_j;
  if (state_out != nullptr) *state_out = st;
  return f;
}

/// Rotation matrix from the modified Rodrigues vector phi = 2 tan(theta/2) lambda, paper eq (A7):
/// C = I + ([phi x] + [phi x]^2 / 2) / (1 + |phi|^2 / 4).
template <class S>
Mat3T<S> rodrigues_rotation(const Vec3T<S>& phi) {
  const Mat3T<S> k = rotations::skew(phi);
  const S denom = S(1) + phi.squaredNorm() * S(0.25);
  return Mat3T<S>::Identity() + (k + k * k * S(0.5)) / denom;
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
  const Mat3T<S> lambda = rodrigues_rotation(phi);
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
