#pragma once
// The first-order system of the paper's eqs (75)-(78) for a dynamic analysis.
//
// State layout, per node n (block of `node_block()` entries at `node_offset(n)`: n * node_block()
// in the model's order, or a bandwidth-reducing order for the implicit integrator):
//   [u (3, global displacement), v (3, global velocity), omega (3, node axes b),
//    p (3: modified Rodrigues vector of eq 7, or 4: Euler parameters eps1 eps2 eps3 eps4, or
//    with `switching` 4 entries holding either (phi, 0) or (eps, eps4) as the node's mode says)]
// and one last entry: the external work W of loads, gravity and prescribed motion, integrated
// with the state so that kinetic + strain - W stays constant for a conserving model.
// The node orientation is R = R_base,n C(p), with R_base,n the node's initial orientation,
// re-based (p <- 0) when a Rodrigues vector passes 135 degrees (the paper's section 6 switch,
// done as a change of base). With `switching` (the paper's section 6 literally) the base stays the
// initial orientation and each node's parameters switch from the Rodrigues vector to Euler
// parameters beyond kSwitchToEulerAngle and back below kSwitchToRodriguesAngle. Supported
// components and prescribed nodes keep constant (unused) state entries; their motion comes from the
// supports and the time functions.

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <array>
#include <utility>
#include <vector>

#include "flexdyn/model/model.hpp"
#include "flexdyn/model/results.hpp"
#include "flexdyn/system/structure.hpp"

namespace flexdyn::system {

/// Eigen's LDL^T without its own ordering, whose factorize() copies the matrix (an allocation at
/// every right-hand side): the numeric factorization of a matrix already in the fill-reducing
/// order, reading its upper triangle in place.
class InPlaceLdlt
    : public Eigen::SimplicialLDLT<SparseMatrix, Eigen::Upper, Eigen::NaturalOrdering<int>> {
 public:
  void factorize_in_place(const SparseMatrix& a) { factorize_preordered<true>(a); }
  /// Solves in place for a right side that lives on `indices` (increasing), a set of equations
  /// that the factors couple only among themselves (a block of a block-diagonal matrix): the
  /// other entries of x are neither read nor written. The cost is that of the block's factors.
  void solve_on(const std::vector<int>& indices, Vector& x) const {
    const SparseMatrix& l = this->m_matrix;  // unit lower triangle, column by column
    for (const int c : indices) {
      const double xc = x(c);
      for (SparseMatrix::InnerIterator it(l, c); it; ++it)
        if (it.index() > c) x(it.index()) -= it.value() * xc;
    }
    for (const int c : indices) x(c) /= this->m_diag(c);
    for (auto k = indices.rbegin(); k != indices.rend(); ++k) {
      double xc = x(*k);
      for (SparseMatrix::InnerIterator it(l, *k); it; ++it)
        if (it.index() > *k) xc -= it.value() * x(it.index());
      x(*k) = xc;
    }
  }
};

/// The multipliers' matrix G W G^T of the joints and its factors (the pattern analysed once).
/// A copy starts without factors.
struct JointSolver {
  SparseMatrix matrix;  // in the fill-reducing order of `order` (AMD, computed once)
  InPlaceLdlt ldlt;
  Eigen::VectorXi order;      // equation i is row order(i) of `matrix`
  Vector permuted, solution;  // right side and solution in that order
  // the value of `matrix` that each entry of the node blocks of G W G^T is added to, in the
  // order of DynamicSystem::solve_joint_matrix's loops (no search per entry)
  std::vector<int> value_index;
  bool analyzed = false;
  JointSolver() = default;
  JointSolver(const JointSolver&) {}
  JointSolver& operator=(const JointSolver&) {
    analyzed = false;
    return *this;
  }
};

/// The Jacobian's pattern (DynamicSystem::jacobian), found by the first call's assembly from
/// triplets, and the value each of its terms is added to: later calls add the same terms, in the
/// same order, into the values in place (node by node, in parallel).
struct JacobianLayout {
  bool ready = false;
  SparseMatrix pattern;
  std::vector<int> diagonal;     // per state entry: the value index of its diagonal entry
  std::vector<int> term_start;   // per node: its first term in term_target
  std::vector<int> term_target;  // per term, node by node in the order of emission
  std::vector<Eigen::Matrix<double, 3, 4>> rotation_per_parameter;  // per node, this call's
  std::vector<Mat3> inverse_inertia;                                // per node, this call's
  /// Joints: per group of joints (DynamicSystem::JointGroup) the value of each entry of its
  /// acceleration rows in its columns, column by column (6 rows per group node).
  std::vector<std::vector<int>> group_target;
};

/// Scratch of the joints' part of the Jacobian (DynamicSystem::jacobian), sized on first use for
/// the largest group of joints; each group works in its top-left corner.
struct JointJacobianScratch {
  Vector rates;                 // f(t, y): the multipliers and accelerations at the state
  Eigen::MatrixXd rows;         // the group's acceleration rows (6 per node) in its columns
  Eigen::MatrixXd equations;    // d(G a - gamma)/dy, then the multipliers' right sides
  Eigen::MatrixXd multipliers;  // their solutions, d lambda / dy
  Eigen::Matrix<double, 6, Eigen::Dynamic> forces;  // one side's G^T d lambda / dy
  Vector permuted;                                  // one column in the joint solver's order
  std::vector<int> solver_row;  // per equation of the group: its row in the solver's order
  std::vector<int> indices;     // those rows, increasing
  std::vector<Eigen::Matrix<double, 6, 1>> acceleration;  // per group node
};

/// Scratch memory of one right-hand-side evaluation: sized once, reused by every call.
struct DynamicWorkspace {
  Poses poses;
  std::vector<Vec3> velocity;  // global
  std::vector<Vec3> omega;     // node axes
  Vector f_int, f_ext;         // full 6N vectors
  AssemblyBuffers assembly;    // per-element forces and tangents (Structure)
  std::vector<Mat3> inertia;   // current rotational inertia per node, node axes
  /// `inertia: paper`: each element's lumped rotary inertia at its two nodes, node axes, summed
  /// node by node in element order.
  std::vector<std::array<Mat3, 2>> element_inertia;
  /// Per node the terms of the external power in rhs() (3 translational, 1 rotational; -0.0,
  /// the exact additive identity, where there is none), summed after the loop in blocks of
  /// 256 nodes, in node order within a block and block by block.
  std::vector<std::array<double, 4>> power_terms;
  std::vector<double> power_blocks;  // the blocks' sums
  SparseMatrix tangent;              // Structure::tangent_at, for the Jacobian
  std::vector<Eigen::Triplet<double>> triplets;
  JacobianLayout jacobian_layout;
  // joints (docs/joints.md)
  std::vector<joints::Equations> joint_equations;     // per joint, at the current state
  std::vector<Eigen::Matrix<double, 6, 6>> mobility;  // per node: W, accelerations per force
  std::vector<Eigen::Matrix<double, 6, 1>> free_acceleration;  // per node, without the joints
  Vector lambda, lambda_rhs;  // multipliers; right sides of G W G^T lambda = rhs
  Vector f_con;               // G^T lambda, full 6N vector
  JointSolver joint_solver;
  JointJacobianScratch joint_jacobian;
};

/// Motion of a node given by prescribed functions at time t.
struct PrescribedState {
  Vec3 x, v, a;           // position, velocity, acceleration (global)
  Mat3 r;                 // orientation
  Vec3 omega, omega_dot;  // node axes
};

/// Where the nodes' blocks sit in the state vector.
enum class StateOrder {
  kNodes,      // node n at n * node_block(): the model's order
  kBandwidth,  // reverse Cuthill-McKee order of the element graph: a narrow band of df/dy for
               // the implicit integrator's band solver, whatever the order of the node list
};

class DynamicSystem {
 public:
  /// Throws std::invalid_argument naming the node when a free component has no inertia.
  DynamicSystem(const Structure& structure, model::RotationParameters parameters,
                model::InertiaModel inertia, StateOrder order = StateOrder::kNodes);

  const Structure& structure() const { return s_; }
  int node_block() const { return block_; }
  /// Index of node n's first state entry (u_x).
  int node_offset(int n) const { return offset_[n]; }
  int state_size() const { return block_ * s_.node_count() + 1; }
  int work_index() const { return block_ * s_.node_count(); }

  DynamicWorkspace make_workspace() const;
  void initial_state(Vector& y) const;
  /// Typical size of each state entry, for difference quotients of the right-hand side: the
  /// shortest element length for displacements (1 without elements), 1 for velocities, angular
  /// velocities, rotation parameters and the work.
  void state_scales(Vector& scale) const;
  /// Half-bandwidth of df/dy in state entries without the work's row (which depends on every
  /// velocity; nothing depends on the work): a node's derivatives depend on its own block and on
  /// the blocks of the nodes it shares an element with, so (b + 1) node_block() - 1 with b the
  /// largest difference of node indices of an element.
  int jacobian_half_bandwidth() const;

  /// dy/dt = f(t, y): eqs (75) u' = v, (76) v' = M^-1 (F_ext - F_int) (eq 71), (77)
  /// omega' = I^-1 (M_ext - M_int - omega x I omega) (eqs 72, 40, 69), (78) p' from eq (13)
  /// or eqs (10)-(11); W' = power of loads and prescribed motion. No allocation.
  void rhs(double t, const double* y, double* ydot, DynamicWorkspace& w) const;

  /// The exact Jacobian df/dy of rhs() at (t, y), column-major: the structure's tangent K
  /// turned into accelerations, the rate matrices of the rotation parameters, the gyroscopic
  /// term. The work's row is left out (nothing depends on W; its diagonal entry is kept, 0, as
  /// is every diagonal entry): the pattern depends on the model only, never on the state.
  /// With joints also the multipliers' part (docs/joints.md, "Implicit integrator"): the rows of
  /// the joint nodes' accelerations in the columns of the nodes that reach them, through the
  /// derivative of G a = gamma; the joint kernels' own terms by central differences.
  /// Only for `inertia: conserving` (has_analytic_jacobian()); the paper's inertia model
  /// depends on the poses in a way this does not differentiate.
  void jacobian(double t, const double* y, DynamicWorkspace& w, SparseMatrix& j) const;
  bool has_analytic_jacobian() const { return inertia_model_ == model::InertiaModel::kConserving; }

  /// Joints: the largest violation of the constraint equations at (t, y), of the positions
  /// (|phi|, in the equations' units: lengths and sines) and of the velocities (|G w + phi_t|).
  struct ConstraintViolation {
    double position = 0.0;
    double velocity = 0.0;
    bool projected = false;  // project(): y was changed
    bool restored = true;    // project(): the state is back within kConstraintRestored
    double left_position = 0.0, left_velocity = 0.0;  // project(): the violation after it
  };
  ConstraintViolation constraint_violation(double t, const double* y, DynamicWorkspace& w) const;
  /// Projects y onto the joint constraints at t (docs/joints.md): the positions by
  /// Gauss-Newton steps of least mass-weighted change, then the velocities by the mass-weighted
  /// projection onto G w + phi_t = 0. Returns the violation found before; y unchanged when it
  /// is within kConstraintTolerance.
  ConstraintViolation project(double t, double* y, DynamicWorkspace& w) const;
  /// Counts the joint coordinates' full turns from the state's coordinates (after a step).
  void update_joint_references(double t, const double* y, DynamicWorkspace& w);

  /// Poses, velocities and angular velocities at (t, y) into the workspace.
  void evaluate_motion(double t, const double* y, DynamicWorkspace& w) const;

  /// Re-bases every Rodrigues vector beyond 135 degrees (`rodrigues`), or switches a node's
  /// parameters between Rodrigues vector and Euler parameters (`switching`); true if y changed.
  bool rebase_if_needed(double* y);

  /// Switches between the parameter kinds so far (`switching`; 0 otherwise).
  long parameter_switches() const { return switches_; }
  /// True when node n's parameters are Euler parameters now (`switching`), or always (`euler`).
  bool uses_euler_parameters(int n) const;

  /// Results at (t, y): node and element results, reactions, energies.
  model::Frame make_frame(double t, const double* y, DynamicWorkspace& w) const;

  double kinetic_energy(const DynamicWorkspace& w) const;

  /// Lumped translational mass of node n (eqs 33, 62).
  double lumped_mass(int n) const { return mass_[n]; }
  /// Lumped rotational inertia of node n in its node axes as `inertia: conserving` holds it:
  /// the rigid body's plus the beams' (eqs 34, 63-65 at t = 0).
  const Mat3& lumped_inertia(int n) const { return inertia_constant_[n]; }

  /// Largest natural frequency estimate of any element (rad/s), for the stable-step estimate.
  double highest_frequency_estimate() const;

  PrescribedState prescribed_state(int node, double t) const;

 private:
  Mat3 rotation_of(int node, const double* p) const;
  bool switch_if_needed(double* y);
  /// d theta / dp of node n (3 x (block - 9)): the rotation increment in node axes per change of
  /// its parameter entries.
  Eigen::Matrix<double, 3, 4> rotation_per_parameter(int n, const double* p) const;
  /// solve_free as a matrix: omega' per unit moment, held components zero (the conserving
  /// model: the right-hand side's precomputed inverse of its constant inertia).
  Mat3 inverse_inertia(int n, const Mat3& inertia) const;
  void update_inertia(DynamicWorkspace& w) const;
  /// Accelerations of node n from the forces in w; the rotational ones in node axes.
  void node_accelerations(int n, double t, const DynamicWorkspace& w, Vec3& a,
                          Vec3& omega_dot) const;
  /// The terms of df/dy in node n's columns, add(row, col, value) each, in a fixed order: K's
  /// columns of n's dofs (through the rows' inverse masses and inertias), then u' = v, the
  /// gyroscopic term and the parameters' rates. Per-node data of w.jacobian_layout at this call.
  template <class Add>
  void jacobian_terms(int n, const double* y, const DynamicWorkspace& w, const Add& add) const;
  /// The first jacobian() call: df/dy by triplets, which also fills w.jacobian_layout.
  void assemble_jacobian_by_triplets(const double* y, DynamicWorkspace& w, SparseMatrix& j) const;
  /// Joints whose multipliers are coupled (joints that share a node: G W G^T is block diagonal
  /// over the groups), their nodes, and the state entries that reach their accelerations.
  struct JointGroup {
    std::vector<int> joints;          // increasing
    std::vector<int> equation_start;  // per joint: its first equation within the group
    int equations = 0;
    std::vector<int> nodes;    // the joints' nodes (not the ground), increasing
    std::vector<int> columns;  // the blocks of the nodes and of their element neighbours
  };
  void find_joint_groups();
  /// The joints' part of the Jacobian into the group entries of j (jacobian() has filled the
  /// rest), at the state of the last rhs() in w.
  void add_joint_jacobian(double t, DynamicWorkspace& w, SparseMatrix& j) const;
  /// The derivatives of the kernel functions of group g's joint q at the state in w into the
  /// scratch: of G a - gamma (accelerations a held) into the equations' rows, and of the joint's
  /// force on its nodes (G^T lambda with lambda held, and the spring-damper) times the mobility
  /// into the acceleration rows; by central differences in the 24 variables of its two sides.
  void add_joint_kernel_derivatives(const JointGroup& g, int q, double t,
                                    DynamicWorkspace& w) const;
  /// Node n's entries of dy/dt (eqs 75-78) and its terms of the external power (w.power_terms).
  void node_rates(int n, double t, const double* y, double* ydot, DynamicWorkspace& w) const;
  /// Joints: their springs and dampers into w.f_int, the multipliers, and their forces G^T lambda
  /// into w.f_ext; returns the dampers' power (for the external work). 0 without joints.
  double add_joint_forces(double t, DynamicWorkspace& w) const;
  /// Joints: the multipliers at the state in w (forces in w.f_int, w.f_ext without the joints):
  /// G W G^T lambda = gamma - G a_free (eqs of docs/joints.md); w.f_con = G^T lambda.
  void solve_multipliers(double t, DynamicWorkspace& w) const;
  /// The joints' equations at the state in w into w.joint_equations; with `motion` their rates
  /// and acceleration terms.
  void evaluate_joints(double t, bool motion, DynamicWorkspace& w) const;
  /// W per node (accelerations per unit generalized force; zero on held and prescribed
  /// components) into w.mobility.
  void update_mobility(DynamicWorkspace& w) const;
  /// Solves G W G^T mu = w.lambda_rhs into w.lambda (the matrix at the state in w).
  void solve_joint_matrix(DynamicWorkspace& w) const;
  /// The largest |phi| and |G w + phi_t| of w.joint_equations (motion evaluated).
  ConstraintViolation violation_of(const DynamicWorkspace& w) const;
  /// y += the state change of a generalized increment dz per node (6 per node, node-major):
  /// displacements, and rotations to first order through the parameters' rate matrices; or
  /// (velocities) v and omega.
  void apply_position_increment(const Vector& dz, double* y) const;
  void apply_velocity_increment(const Vector& dw, double* y) const;
  /// f = G^T mu: the nodal forces (full 6N vector) of multipliers mu on w.joint_equations.
  void joint_forces(const Vector& mu, const DynamicWorkspace& w, Vector& f) const;
  /// G w + phi_t of joint j at the state in w (w.joint_equations evaluated with motion).
  joints::Values joint_rate(int j, const DynamicWorkspace& w) const;
  /// dz = -W G^T mu for the multipliers-like vector mu (per node, 6 entries).
  void mobility_times_forces(const Vector& mu, const DynamicWorkspace& w, Vector& dz) const;

  const Structure& s_;
  model::RotationParameters parameters_;
  model::InertiaModel inertia_model_;
  int block_ = 12;
  std::vector<int> offset_;             // node_offset
  std::vector<Mat3> base_;              // R_base per node
  std::vector<double> mass_;            // lumped translational mass (eqs 33, 62, 73)
  std::vector<Mat3> inertia_constant_;  // node axes: rigid body + beams held fixed (conserving)
  std::vector<Mat3> inertia_rigid_;     // node axes: the rigid body alone (eq 34)
  std::vector<Mat3> inverse_inertia_;   // conserving: the inverse of the free components' inertia
  std::vector<int> prescribed_of_;      // index into model.prescribed, or -1
  /// Nodes with prescribed motion, whose time functions (parsed expressions) are evaluated on
  /// the calling thread only; the other nodes' loops run in parallel.
  std::vector<int> prescribed_nodes_, unprescribed_nodes_;
  std::vector<model::DofFlags> supported_;
  std::vector<char> euler_mode_;  // `switching`: node n's parameters are Euler parameters
  std::vector<int> dof_node_, dof_component_;  // a free dof's node and component
  long switches_ = 0;
  std::vector<double> joint_reference_;  // per joint: Poses::joint_reference during the run
  std::vector<std::vector<std::pair<int, int>>> node_joints_;  // per node: (joint, side)
  std::vector<JointGroup> joint_groups_;
  int max_group_nodes_ = 0, max_group_columns_ = 0, max_group_equations_ = 0;
  std::vector<int> group_of_, group_position_;  // per node: its joint group and place, or -1
  std::vector<int> node_at_;                    // per node block of the state: the node
  double length_scale_ = 1.0;                   // state_scales' displacement scale
  /// Throws std::invalid_argument naming the joints when the joint equations are dependent at
  /// the initial state (G W G^T singular: redundant joints, or a joint whose nodes are held).
  void check_joint_redundancy() const;
};

/// `switching` (paper section 6, which leaves the vicinity of 180 degrees open): a node's
/// Rodrigues vector gives way to Euler parameters once its rotation from the initial orientation
/// exceeds 120 degrees (|phi| > 2 tan 60 deg = 3.46) and returns once it is below 90 degrees
/// (|eps4| > cos 45 deg): a gap against chattering, and a Rodrigues node may still turn by 60
/// degrees within one static increment before it meets the singularity.
/// The joint equations hold when |phi| <= kConstraintTolerance times the model's size (largest
/// |x|, at least 1) and |G w + phi_t| <= kConstraintTolerance times its speed scale: DynamicSystem
/// projects a state only beyond it (~50 ulps of the model's size).
inline constexpr double kConstraintTolerance = 1.0e-14;
/// A projection that leaves more than this (relative as kConstraintTolerance, the speed scale at
/// least 1) has not restored the joints: the run stops instead of going on from a wrong state.
inline constexpr double kConstraintRestored = 1.0e-10;

inline constexpr double kSwitchToEulerAngle = 2.0 * 3.14159265358979323846 / 3.0;
inline constexpr double kSwitchToRodriguesAngle = 3.14159265358979323846 / 2.0;

}  // namespace flexdyn::system
