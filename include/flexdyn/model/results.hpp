#pragma once
// Plain result data handed from the solvers to the result writers (io/). One Frame per output
// time (dynamic) or per converged load step (static, time = load factor).

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

namespace flexdyn::model {

struct NodeResult {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      // current, global
  Eigen::Vector3d displacement = Eigen::Vector3d::Zero();  // global
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      // global
  Eigen::Vector4d q{1, 0, 0, 0};  // q0 (scalar) q1 q2 q3: orientation b relative to G
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // node axes b1 b2 b3
};

struct ElementResult {                               // at the Gauss point, section-frame components
  Eigen::Vector3d gamma = Eigen::Vector3d::Zero();   // axial, shear strains
  Eigen::Vector3d kappa = Eigen::Vector3d::Zero();   // twist, bending curvatures
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // N1 N2 N3
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // M1 M2 M3
};

struct Reaction {  // on the structure, global components
  int node = -1;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
};

/// What a joint exerts on its first node, at the joint point, global components (the second node
/// receives the opposite), and its coordinate (0 for rigid, spherical, universal).
struct JointResult {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  double q = 0.0;
  double q_dot = 0.0;
};

struct Energy {
  double kinetic = 0.0;
  double strain = 0.0;
  double external_work = 0.0;
  double total() const { return kinetic + strain - external_work; }
};

/// A named 3-vector per model node (model order) for the ParaView files, e.g. a mode shape.
struct PointVectors {
  std::string name;
  std::vector<Eigen::Vector3d> values;
};

struct Frame {
  double time = 0.0;
  std::vector<NodeResult> nodes;        // one per model node, model order
  std::vector<ElementResult> elements;  // one per model element, model order
  std::vector<Reaction> reactions;      // one per supported or prescribed node
  std::vector<JointResult> joints;      // one per model joint, model order
  Energy energy;
  std::vector<PointVectors> point_vectors;  // VTK only; one value per model node
};

struct RunSummary {
  bool ok = true;
  std::string message;
  std::string analysis;  // "static" | "dynamic" | "modal" | "buckling"
  int nodes = 0;
  int elements = 0;
  int dofs = 0;
  /// Text entries after "dofs", e.g. {"integrator", "esdirk"} of `integrator: auto`.
  std::vector<std::pair<std::string, std::string>> texts;
  /// Solver statistics in output order, e.g. {"steps", 6}, {"iterations", 21}.
  std::vector<std::pair<std::string, double>> statistics;
  double wall_seconds = 0.0;
};

}  // namespace flexdyn::model
