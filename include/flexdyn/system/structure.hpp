#pragma once
// The assembled structure: dof numbering with supports, internal and applied nodal forces,
// the sparse tangent, reactions and result frames. Built once from a const Model; every
// function is const and writes into caller-owned vectors, so two analyses can share it.
//
// Nodal 6-vectors are [f (global components), m (node axes b1 b2 b3)], the components
// ux uy uz rx ry rz of MODEL_FORMAT.md. Full vectors hold 6 entries per node, node-major.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <span>
#include <string>
#include <vector>

#include "flexdyn/elements/beam.hpp"
#include "flexdyn/model/model.hpp"
#include "flexdyn/model/results.hpp"
#include "flexdyn/system/joint_set.hpp"

namespace flexdyn::system {

/// 170 degrees: there |phi| = 2 tan(85 deg) = 23, growing like 4 / (pi - theta).
inline constexpr double kPaperKinematicsMaxAngle = 170.0 * 3.14159265358979323846 / 180.0;

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vector = Eigen::VectorXd;
using SparseMatrix = Eigen::SparseMatrix<double>;

/// Current node positions and orientations (columns b1 b2 b3, global components).
struct Poses {
  std::vector<Vec3> x;
  std::vector<Mat3> r;
  /// Joints (docs/joints.md): the multipliers of the constraint equations, one per equation in
  /// the joints' order (empty: all zero), whose forces G^T lambda act on the nodes; and per joint
  /// the reference from which its coordinate counts full turns (empty: 0).
  Vector multipliers;
  std::vector<double> joint_reference;
};

/// One element at one of its nodes: which element, and which end the node is (0: node_i, 1:
/// node_j).
struct NodeElement {
  int element;
  int end;
};

/// Per-element results of one assembly. The elements write their own entries (in parallel,
/// system/threads.hpp), then each node sums its elements' entries in element order, the order of
/// a serial loop: the sums have the same bits for any thread count. Sized on first use; keep one
/// per analysis (DynamicWorkspace does) so that repeated calls allocate nothing.
struct AssemblyBuffers {
  std::vector<elements::Vec12> forces;    // per element: [f_i, m_i, f_j, m_j]
  std::vector<elements::Mat12> tangents;  // per element: its 12 x 12 tangent
};

class Structure {
 public:
  explicit Structure(const model::Model& model);

  const model::Model& model() const { return model_; }
  int node_count() const { return static_cast<int>(model_.nodes.size()); }
  int element_count() const { return static_cast<int>(model_.elements.size()); }
  /// Number of unknowns: 6 per node less supported (and prescribed) components.
  int free_dof_count() const { return free_dofs_; }
  /// Index of a node component in the free vector, or -1 when it is held.
  int dof(int node, int component) const { return dof_[node][component]; }
  elements::Kinematics kinematics() const { return kinematics_; }
  const elements::BeamGeometry& geometry(int e) const { return geometry_[e]; }
  const elements::BeamStiffness& stiffness(int e) const { return stiffness_[e]; }
  const JointSet& joints() const { return joints_; }
  /// The elements of node n in increasing order: the order in which every sum over a node's
  /// elements is taken, whatever the thread count.
  std::span<const NodeElement> elements_of(int node) const {
    return {node_elements_.data() + node_element_start_[node],
            node_elements_.data() + node_element_start_[node + 1]};
  }
  /// Number of joint constraint equations (the multipliers of Poses::multipliers).
  int constraint_count() const { return joints_.equation_count(); }

  Poses initial_poses() const;

  /// Internal nodal forces of all elements, full vector.
  void internal_forces(const Poses& poses, Vector& f_full) const;
  /// The same with caller-owned per-element buffers: no allocation once they are sized.
  void internal_forces(const Poses& poses, Vector& f_full, AssemblyBuffers& buffers) const;
  /// Strain energy of the elements and of the joint springs.
  double strain_energy(const Poses& poses) const;

  /// Applied loads and gravity scaled by `factor` (static load factor), full vector.
  void applied_loads(const Poses& poses, double factor, Vector& f_full) const;

  /// Dynamic loads at time t: each load times its `scale(t)`, gravity as given, full vector.
  void applied_loads_at(const Poses& poses, double t, Vector& f_full) const;

  /// Residual r = f_int - f_ext on the free dofs; the full vector (all dofs) optionally. With
  /// joints f_int includes the joint springs and r the joints' forces, r = f_int - f_ext -
  /// G^T lambda with lambda = poses.multipliers.
  void residual(const Poses& poses, double factor, Vector& r_free, Vector* r_full) const;

  /// Residual and its exact derivative (tangent) on the free dofs under the update
  /// x <- x + dx, R <- R exp([dtheta x]). The sparsity pattern is fixed at construction;
  /// `k` is resized to it on first use. `force_scale` receives a magnitude of the internal
  /// forces (root of the sum of squared element force norms), the round-off floor of r. With
  /// joints the tangent includes the springs' and the multipliers' terms (JointSet::static_tangent)
  /// and its pattern the blocks coupling the two nodes of each joint.
  void residual_and_tangent(const Poses& poses, double factor, Vector& r_free, SparseMatrix& k,
                            double& force_scale, Vector* r_full = nullptr) const;

  /// The tangent of f_int - f_ext(t) of a dynamic analysis (each load times its scale(t),
  /// gravity as given) under the same update, on the free dofs, with the same pattern.
  void tangent_at(const Poses& poses, double t, SparseMatrix& k) const;
  void tangent_at(const Poses& poses, double t, SparseMatrix& k, AssemblyBuffers& buffers) const;

  /// The geometric stiffness on the free dofs of element resultants held fixed (one BeamSection
  /// per element: N and M at its Gauss point), at `poses`, with the tangent's pattern: the
  /// linearized buckling's K_sigma. False (k unset) for the paper's kinematics.
  bool geometric_stiffness(const Poses& poses, const std::vector<elements::BeamSection>& resultants,
                           SparseMatrix& k) const;

  /// The joints' constraint equations at a load factor (drives of the factor): phi (one entry
  /// per equation) and G = d phi / d(free dofs) under the update, g resized to
  /// constraint_count() x free_dof_count().
  void constraints(const Poses& poses, double factor, Vector& phi, SparseMatrix& g) const;

  /// x <- x + alpha dx, R <- R exp([alpha dtheta x]) for the free components of delta.
  void apply_increment(Poses& poses, const Vector& delta_free, double alpha) const;

  /// The paper's kinematics interpolates total Rodrigues vectors (eq 55), infinite at 180
  /// degrees: beyond kPaperKinematicsMaxAngle a node's rotation from its initial orientation
  /// cannot be represented. Returns a one-line reason naming the node, or empty when every node
  /// is within the limit (always empty for the relative kinematics).
  std::string kinematics_limit_violation(const Poses& poses) const;

  /// Frame of results at `time`: nodes, elements, reactions from the full residual.
  model::Frame make_frame(double time, const Poses& poses, const Vector& r_full) const;

  /// Reactions on the structure, global components, from the full residual at held components.
  std::vector<model::Reaction> reactions(const Poses& poses, const Vector& r_full) const;

 private:
  void build_pattern();
  /// Every element's internal forces into buffers.forces (in parallel).
  void compute_element_forces(const Poses& poses, AssemblyBuffers& buffers) const;
  /// f_full += the element forces of buffers (f_full = them with zero_first), node by node in
  /// element order.
  void add_element_forces(const AssemblyBuffers& buffers, Vector& f_full, bool zero_first) const;
  /// Adds every element's tangent into the pattern's values and, when f is given, its internal
  /// forces into the full vector f; returns the sum of the squared element force norms.
  double add_element_tangents(const Poses& poses, double* values, Vector* f,
                              AssemblyBuffers& buffers) const;
  /// values += the element tangents of buffers, each node's columns summing its elements' blocks
  /// in element order.
  void add_tangent_blocks(const AssemblyBuffers& buffers, double* values) const;
  /// f_full += joint springs - G^T lambda (statics: no damping), the joints' part of f_int - f_ext.
  void add_joint_forces(const Poses& poses, double factor, Vector& f_full) const;
  void add_joint_tangents(const Poses& poses, double factor, double* values) const;
  template <class LoadScale>
  void add_load_tangents(const Poses& poses, const LoadScale& scale, double* values) const;
  template <class LoadScale>
  void assemble_loads(const Poses& poses, double gravity_factor, const LoadScale& scale,
                      Vector& f_full) const;

  const model::Model& model_;
  elements::Kinematics kinematics_;
  std::vector<elements::BeamGeometry> geometry_;
  std::vector<elements::BeamStiffness> stiffness_;
  std::vector<std::array<int, 6>> dof_;
  std::vector<int> held_nodes_;  // nodes with at least one held component, model order
  /// The elements of node n, increasing: node_elements_[node_element_start_[n] ...
  /// node_element_start_[n + 1]).
  std::vector<int> node_element_start_;
  std::vector<NodeElement> node_elements_;
  std::vector<double> node_element_half_mass_;  // per node_elements_ entry: rhoA l0 / 2
  std::vector<Vec3> node_weight_;               // weight(n, gravity) per node
  /// Node n's lumped mass (its own and half of each element's, eq 62) times g, summed in the
  /// node's element order (AssemblyBuffers' order).
  Vec3 weight(int n, const Vec3& g) const;
  int free_dofs_ = 0;
  SparseMatrix pattern_;
  std::vector<std::array<int, 144>> element_slots_;  // value index in pattern_, -1 if held
  std::vector<std::array<int, 36>> node_slots_;      // 6x6 node blocks (load tangents)
  JointSet joints_;
  std::vector<std::array<int, 144>> joint_slots_;  // as element_slots_; -1 also for the ground
};

}  // namespace flexdyn::system
