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

/// The pose after the update x + dx, R exp([dtheta x]) with the 12 increments as
/// differentiation variables (node i: 0..5, node j: 6..11), evaluated at zero increment: value
/// R, derivative d/d dtheta_k of R exp([dtheta x]) = R [e_k x], whose column c is R (e_k x e_c)
/// (a column of R, its negative or zero: the same bits as differentiating exp_so3 at zero).
detail::PoseT<Ad> seeded_pose(const NodePose& p, int offset) {
  detail::PoseT<Ad> out;
  for (int k = 0; k < 3; ++k) out.x(k) = Ad(p.x(k), 12, offset + k);
  for (int c = 0; c < 3; ++c) {
    for (int row = 0; row < 3; ++row) out.r(row, c) = Ad(p.r(row, c), Vec12::Zero());
    for (int k = 0; k < 3; ++k) {
      const Vec3 dcol = p.r * Vec3::Unit(k).cross(Vec3::Unit(c));
      for (int row = 0; row < 3; ++row) out.r(row, c).derivatives()(offset + 3 + k) = dcol(row);
    }
  }
  return out;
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
    const auto st = detail::relative_kinematics<double>(g, i, j);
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
    f = detail::relative_forces<double>(g, c, i, j);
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
  const detail::Vec12T<Ad> fa =
      detail::relative_forces<Ad>(g, c, seeded_pose(i, 0), seeded_pose(j, 6));
  for (int r = 0; r < 12; ++r) {
    f(r) = fa(r).value();
    k.row(r) = fa(r).derivatives().transpose();
  }
}

}  // namespace flexdyn::elements
