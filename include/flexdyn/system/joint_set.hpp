#pragma once
// The joints of a model (docs/joints.md): each joint's kernel (joints/joint.hpp) with its two
// sides taken from the poses, the equations stacked in the joints' order, the constraint forces
// G^T lambda and the spring-dampers on joint coordinates as nodal 6-vectors (full vectors, 6
// entries per node: force global, moment in node axes), and the joints' results.

#include <vector>

#include "flexdyn/joints/joint.hpp"
#include "flexdyn/model/model.hpp"
#include "flexdyn/model/results.hpp"

namespace flexdyn::system {

struct Poses;
using Vector = Eigen::VectorXd;

/// Node velocities (global) and angular velocities (node axes), model order; none in statics.
struct NodeRates {
  const std::vector<Eigen::Vector3d>* v = nullptr;
  const std::vector<Eigen::Vector3d>* w = nullptr;
};

class JointSet {
 public:
  explicit JointSet(const model::Model& model);

  int joint_count() const { return static_cast<int>(kernels_.size()); }
  int equation_count() const { return equations_; }
  /// Index of joint j's first equation in the stacked equations.
  int equation_offset(int j) const { return offset_[j]; }
  const joints::Joint& kernel(int j) const { return kernels_[j]; }
  /// The model's node index of joint j's side 0 (first) or 1 (second), or model::kGround.
  int node(int j, int side) const;

  /// The two sides of joint j at the poses, with velocities when `rates` has them.
  void sides(int j, const Poses& poses, const NodeRates& rates, joints::Side& a,
             joints::Side& b) const;
  /// Joint j's drive at `arg`: with `motion` (dynamics) g(t), g'(t), g''(t); else g(load factor).
  joints::Drive drive(int j, double arg, bool motion) const;
  /// Joint j's coordinate, counted from the poses' reference.
  joints::Coordinate coordinate(int j, const Poses& poses, const NodeRates& rates,
                                bool second) const;

  /// f_full += the joints' spring-damper forces as internal forces (+ dq/dz^T (k (q - rest) +
  /// c q'); damping only with rates). Returns the springs' energy sum k (q - rest)^2 / 2.
  double add_spring_forces(const Poses& poses, const NodeRates& rates, Vector& f_full) const;
  double spring_energy(const Poses& poses) const;
  /// Joint j's spring-damper as a force on its 12 variables at the sides a, b (the force on the
  /// nodes, -(k (q - rest) + c q') dq/dz; zero without a spring), q counted from `reference`.
  joints::Vec12 spring_damper_force(int j, const joints::Side& a, const joints::Side& b,
                                    double reference) const;
  /// Power of the joint dampers (-c q'^2 summed, <= 0).
  double damper_power(const Poses& poses, const NodeRates& rates) const;

  /// f_full += G^T lambda: the forces of the joints on the nodes (lambda: stacked multipliers).
  void add_constraint_forces(const Poses& poses, double arg, const Vector& lambda,
                             Vector& f_full) const;

  /// Joint j's 12x12 static tangent block: the spring's k dq^T dq + k (q - rest) d2q less the
  /// multipliers' term sum lambda_i d2 phi_i (the tangent of f_int + f_spring - G^T lambda).
  joints::Mat12 static_tangent(int j, const Poses& poses, double factor,
                               const Vector& lambda) const;

  /// Results of every joint: force and moment on the first node at its joint point (global;
  /// constraint forces and springs), coordinate and rate.
  std::vector<model::JointResult> results(const Poses& poses, const NodeRates& rates, double arg,
                                          bool motion, const Vector& lambda) const;

  /// poses.joint_reference <- the current coordinates (after an accepted step or load step).
  void update_references(Poses& poses) const;

 private:
  /// Joint j's reference for counting turns: the poses', or 0 when they have none.
  double reference(int j, const Poses& poses) const;
  /// The generalized force of joint j on its 12 variables: G_j^T lambda_j + spring-damper
  /// (as a force on the nodes, i.e. minus the internal force).
  joints::Vec12 joint_force(int j, const Poses& poses, const NodeRates& rates, double arg,
                            bool motion, const Vector& lambda) const;

  const model::Model& model_;
  std::vector<joints::Joint> kernels_;
  std::vector<int> offset_;
  int equations_ = 0;
};

}  // namespace flexdyn::system
