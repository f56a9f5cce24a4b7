#include "flexdyn/elements/beam.hpp"

#include <Eigen/Geometry>

#include "beam_kernel.hpp"

namespace flexdyn::elements {

namespace {

using Ad = Eigen::AutoDiffScalar<Vec12>;
using detail::Vec3T;

/// Modified Rodrigues vector (paper eq 7) of the rotation C_k = R_k0^T R_k of a node:
/// phi = 2 tan(theta/2) lambda = 2 q_vec / q_0 for the unit quaternion q of C_k.
/// Singular at theta = pi: the paper's kinematics is limited to nodal rotations below 180 deg.
Vec3 nodal_rodrigues(const Mat3& r0, const Mat3& r) {
  const Eigen::Quaterniond q(Mat3(r0.transpose() * r));
  return 2.0 * q.vec() / q.w();
}

/// Forces of the relative kinematics and their derivative in z = (dx_i, alpha_i, dx_j, alpha_j),
/// alpha_k = S_k^T dtheta_k the material increments of the node section frames
/// (L_k <- L_k exp([alpha_k x]) under R_k <- R_k exp([dtheta_k x])), by forward-mode automatic
/// differentiation of the kernel from its inputs Q and u, whose first-order variations are
///   Q <- exp(-alpha_i) Q exp(alpha_j):  dQ = -[alpha_i x] Q + Q [alpha_j x],
///   u <- exp(-alpha_i) L_i^T (x_j - x_i) / l0:  du = u x alpha_i + L_i^T (dx_j - dx_i) / l0,
/// and f_j = L_i exp(alpha_i) y adds L_i (alpha_i x y). The rotation columns of the tangent
/// are then taken back to the node increments: d/d dtheta_k = (d/d alpha_k) S_k^T.
void relative_forces_and_tangent(const BeamGeometry& g, const BeamStiffness& c, const NodePose& i,
                                 const NodePose& j, Vec12& f, Mat12& k,
                                 const BeamSection* prestress = nullptr) {
  const detail::RelativeFrames fr = detail::relative_frames(g, i, j);
  const double inv_l0 = 1.0 / g.l0;
  detail::Mat3T<Ad> q;
  Vec3T<Ad> u;
  for (int r = 0; r < 3; ++r) u(r) = Ad(fr.u(r), Vec12::Zero());
  for (int col = 0; col < 3; ++col)
    for (int r = 0; r < 3; ++r) q(r, col) = Ad(fr.q(r, col), Vec12::Zero());
  for (int a = 0; a < 3; ++a) {
    const Vec3 e_a = Vec3::Unit(a);
    const Vec3 du_alpha = fr.u.cross(e_a);
    for (int r = 0; r < 3; ++r) {
      u(r).derivatives()(a) = -fr.l_i(a, r) * inv_l0;
      u(r).derivatives()(3 + a) = du_alpha(r);
      u(r).derivatives()(6 + a) = fr.l_i(a, r) * inv_l0;
    }
    for (int col = 0; col < 3; ++col) {
      const Vec3 dq_i = -e_a.cross(fr.q.col(col));          // column of -[e_a x] Q
      const Vec3 dq_j = fr.q * e_a.cross(Vec3::Unit(col));  // column of Q [e_a x]
      for (int r = 0; r < 3; ++r) {
        q(r, col).derivatives()(3 + a) = dq_i(r);
        q(r, col).derivatives()(9 + a) = dq_j(r);
      }
    }
  }
  detail::RelativeResultants<Ad> res =
      detail::relative_resultants(detail::relative_kinematics<Ad>(q, u, g.l0), c, g.l0, prestress);
  Vec3 y;
  for (int r = 0; r < 3; ++r) y(r) = res.y(r).value();
  for (int a = 0; a < 3; ++a) {
    const Vec3 dy = Vec3::Unit(a).cross(y);
    for (int r = 0; r < 3; ++r) res.y(r).derivatives()(3 + a) += dy(r);
  }
  const Vec3T<Ad> f_j = fr.l_i * res.y;
  const Vec3T<Ad> m_i = g.s_i * res.g_i;
  const Vec3T<Ad> m_j = g.s_j * res.g_j;
  for (int r = 0; r < 3; ++r) {
    f(r) = -f_j(r).value();
    f(3 + r) = m_i(r).value();
    f(6 + r) = f_j(r).value();
    f(9 + r) = m_j(r).value();
    k.row(r) = -f_j(r).derivatives().transpose();
    k.row(3 + r) = m_i(r).derivatives().transpose();
    k.row(6 + r) = f_j(r).derivatives().transpose();
    k.row(9 + r) = m_j(r).derivatives().transpose();
  }
  k.middleCols<3>(3) = k.middleCols<3>(3) * g.s_i.transpose();
  k.middleCols<3>(9) = k.middleCols<3>(9) * g.s_j.transpose();
}

void paper_forces_double(const BeamGeometry& g, const BeamStiffness& c, const NodePose& i,
                         const NodePose& j, Vec12& f) {
  f = detail::paper_forces<double>(g, c, i.x, nodal_rodrigues(g.r0_i, i.r), j.x,
                                   nodal_rodrigues(g.r0_j, j.r));
}

/// Tangent of the paper's forces: phi_k(dtheta) = phi_k + T(phi_k) dtheta_k is exact to first
/// order (eq 13), which is all a first derivative needs.
void paper_forces_and_tangent(const BeamGeometry& g, const BeamStiffness& c, const NodePose& i,
                              const NodePose& j, Vec12& f, Mat12& k) {
  const Vec3 phi_i = nodal_rodrigues(g.r0_i, i.r);
  const Vec3 phi_j = nodal_rodrigues(g.r0_j, j.r);
  Vec3T<Ad> x_i, x_j, d_i, d_j;
  for (int a = 0; a < 3; ++a) {
    x_i(a) = Ad(i.x(a), 12, a);
    d_i(a) = Ad(0.0, 12, 3 + a);
    x_j(a) = Ad(j.x(a), 12, 6 + a);
    d_j(a) = Ad(0.0, 12, 9 + a);
  }
  const Vec3T<Ad> p_i = phi_i.cast<Ad>() + detail::rodrigues_rate_matrix(phi_i).cast<Ad>() * d_i;
  const Vec3T<Ad> p_j = phi_j.cast<Ad>() + detail::rodrigues_rate_matrix(phi_j).cast<Ad>() * d_j;
  const detail::Vec12T<Ad> fa = detail::paper_forces<Ad>(g, c, x_i, p_i, x_j, p_j);
  for (int r = 0; r < 12; ++r) {
    f(r) = fa(r).value();
    k.row(r) = fa(r).derivatives().transpose();
  }
}

}  // namespace

BeamGeometry make_geometry(const model::Element& element, const model::Node& node_i,
                           const model::Node& node_j) {
  BeamGeometry g;
  g.l0 = element.length;
  g.frame0 = element.frame;
  g.r0_i = node_i.orientation;
  g.r0_j = node_j.orientation;
  g.s_i = node_i.orientation.transpose() * element.frame;
  g.s_j = node_j.orientation.transpose() * element.frame;
  return g;
}

BeamStiffness make_stiffness(const model::Section& s) {
  return {Vec3(s.EA, s.GA2, s.GA3), Vec3(s.GJ, s.EI2, s.EI3)};
}

BeamSection section_state(Kinematics kin, const BeamGeometry& g, const BeamStiffness& c,
                          const NodePose& i, const NodePose& j) {
  BeamSection out;
  if (kin == Kinematics::kRelative) {
    const detail::RelativeFrames fr = detail::relative_frames(g, i, j);
    const auto st = detail::relative_kinematics<double>(fr.q, fr.u, g.l0);
    out.gamma = st.gamma;
    out.kappa = st.kappa;
  } else {
    detail::paper_kinematics<double>(g, i.x, nodal_rodrigues(g.r0_i, i.r), j.x,
                                     nodal_rodrigues(g.r0_j, j.r), out.gamma, out.kappa);
  }
  out.force = c.force.cwiseProduct(out.gamma);
  out.moment = c.moment.cwiseProduct(out.kappa);
  return out;
}

double strain_energy(Kinematics kin, const BeamGeometry& g, const BeamStiffness& c,
                     const NodePose& i, const NodePose& j) {
  const BeamSection s = section_state(kin, g, c, i, j);
  return 0.5 * g.l0 * (s.gamma.dot(s.force) + s.kappa.dot(s.moment));
}

void internal_forces(Kinematics kin, const BeamGeometry& g, const BeamStiffness& c,
                     const NodePose& i, const NodePose& j, Vec12& f) {
  if (kin == Kinematics::kRelative) {
    detail::relative_forces(g, c, i, j, f);
  } else {
    paper_forces_double(g, c, i, j, f);
  }
}

void internal_forces_and_tangent(Kinematics kin, const BeamGeometry& g, const BeamStiffness& c,
                                 const NodePose& i, const NodePose& j, Vec12& f, Mat12& k) {
  if (kin == Kinematics::kPaper) {
    paper_forces_and_tangent(g, c, i, j, f, k);
    return;
  }
  relative_forces_and_tangent(g, c, i, j, f, k);
}

bool geometric_stiffness(Kinematics kin, const BeamGeometry& g, const BeamSection& resultants,
                         const NodePose& i, const NodePose& j, Mat12& k) {
  if (kin != Kinematics::kRelative) return false;
  const BeamStiffness none{Vec3::Zero(), Vec3::Zero()};  // no material part: N, M are given
  Vec12 f;
  relative_forces_and_tangent(g, none, i, j, f, k, &resultants);
  return true;
}

}  // namespace flexdyn::elements
