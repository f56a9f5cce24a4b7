#pragma once
// The two-node Reissner finite-strain beam element (paper sections 3-5), one-point Gauss
// integration. The element sees only node poses (position and orientation), never rotation
// parameters, so the parametrization is a property of the solver state, not of the physics.
//
// Layout of every 12-vector: [f_i, m_i, f_j, m_j]: forces in global components, moments in the
// node's current axes b (conjugate to virtual rotations dtheta in b components, paper eq 26).
// The tangent is the derivative of that vector under the update x <- x + dx, R <- R exp([dtheta
// x]), the update every solver in flexdyn uses.

#include <Eigen/Core>

#include "flexdyn/model/model.hpp"

namespace flexdyn::elements {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat12 = Eigen::Matrix<double, 12, 12>;

enum class Kinematics {
  kRelative,  // objective: strains from the relative rotation of the node section frames
  kPaper,     // the paper's linear interpolation of nodal rotation parameters (eqs 16, 17, 55)
};

/// Constant data of one element, computed once from the model.
struct BeamGeometry {
  double l0 = 1.0;                 // initial length
  Mat3 frame0 = Mat3::Identity();  // E0: initial section frame, columns E1 E2 E3 (global)
  Mat3 r0_i = Mat3::Identity();    // initial orientation of node i (columns a)
  Mat3 r0_j = Mat3::Identity();    // initial orientation of node j
  Mat3 s_i = Mat3::Identity();     // S_i = R0_i^T E0: E0 in node-i axes (constant)
  Mat3 s_j = Mat3::Identity();
};

/// diag(EA, GA2, GA3) and diag(GJ, EI2, EI3) of paper eqs (18) and (19).
struct BeamStiffness {
  Vec3 force = Vec3::Ones();
  Vec3 moment = Vec3::Ones();
};

struct NodePose {
  Vec3 x = Vec3::Zero();      // current position, global
  Mat3 r = Mat3::Identity();  // current orientation: columns b1 b2 b3, global
};

/// Section-frame strains, curvatures and resultants at the Gauss point.
struct BeamSection {
  Vec3 gamma = Vec3::Zero();   // gamma1 axial, gamma2 gamma3 shear
  Vec3 kappa = Vec3::Zero();   // kappa1 twist, kappa2 kappa3 bending
  Vec3 force = Vec3::Zero();   // N = diag(EA, GA2, GA3) gamma
  Vec3 moment = Vec3::Zero();  // M = diag(GJ, EI2, EI3) kappa
};

BeamGeometry make_geometry(const model::Element& element, const model::Node& node_i,
                           const model::Node& node_j);
BeamStiffness make_stiffness(const model::Section& section);

BeamSection section_state(Kinematics kin, const BeamGeometry& g, const BeamStiffness& c,
                          const NodePose& i, const NodePose& j);

/// U = l0/2 (gamma . N + kappa . M), the one-point Gauss rule of eqs (45)-(46).
double strain_energy(Kinematics kin, const BeamGeometry& g, const BeamStiffness& c,
                     const NodePose& i, const NodePose& j);

/// Internal nodal forces and moments: the exact gradient of strain_energy (eq 70).
void internal_forces(Kinematics kin, const BeamGeometry& g, const BeamStiffness& c,
                     const NodePose& i, const NodePose& j, Vec12& f);

/// Internal forces and their exact derivative (tangent stiffness) under the flexdyn update.
void internal_forces_and_tangent(Kinematics kin, const BeamGeometry& g, const BeamStiffness& c,
                                 const NodePose& i, const NodePose& j, Vec12& f, Mat12& k);

/// The geometric stiffness of given section resultants (resultants.force = N, .moment = M at the
/// Gauss point, section frame) held fixed: the tangent of their nodal forces under the flexdyn
/// update, without the material part. The relative kinematics only (returns false for the
/// paper's). Linearized buckling's K_sigma.
bool geometric_stiffness(Kinematics kin, const BeamGeometry& g, const BeamSection& resultants,
                         const NodePose& i, const NodePose& j, Mat12& k);

}  // namespace flexdyn::elements
