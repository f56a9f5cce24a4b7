#include "flexdyn/system/dynamics.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/OrderingMethods>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "flexdyn/rotations/parameters.hpp"
#include "flexdyn/rotations/so3.hpp"
#include "parallel.hpp"

namespace flexdyn::system {

namespace {

/// Joint equations up to this count are checked for redundancy by a dense eigen-decomposition
/// of G W G^T (naming the joints), larger sets by the pivots of its sparse factors.
constexpr int kDenseRedundancyCheck = 1500;
/// Nodes per block of the external power's sum in rhs(): a block's terms are a few cache lines
/// of one thread's nodes.
constexpr int kPowerBlock = 256;
/// An eigenvalue (pivot) of G W G^T below this fraction of the largest marks a dependent
/// equation: round-off leaves ~1e-16, the widest spread of masses and arms far more.
constexpr double kRedundantPivot = 1.0e-12;

std::vector<int> identity_positions(int nodes) {
  std::vector<int> position(nodes);
  std::iota(position.begin(), position.end(), 0);
  return position;
}

/// Position of each node in the reverse Cuthill-McKee order of the graph whose edges are the
/// elements: breadth-first from a node of least degree, neighbours by increasing degree, each
/// connected component in turn, the whole order reversed. Nodes that share an element end up
/// close, so df/dy has a narrow band.
std::vector<int> bandwidth_positions(const model::Model& m) {
  const int nodes = static_cast<int>(m.nodes.size());
  std::vector<std::vector<int>> adjacent(nodes);
  for (const auto& e : m.elements) {
    adjacent[e.node_i].push_back(e.node_j);
    adjacent[e.node_j].push_back(e.node_i);
  }
  for (auto& a : adjacent) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
  }
  const auto by_degree = [&](int a, int b) {
    return adjacent[a].size() != adjacent[b].size() ? adjacent[a].size() < adjacent[b].size()
                                                    : a < b;
  };
  std::vector<int> order, by_least_degree = identity_positions(nodes);
  std::stable_sort(by_least_degree.begin(), by_least_degree.end(), by_degree);
  std::vector<bool> placed(nodes, false);
  for (const int start : by_least_degree) {
    if (placed[start]) continue;
    placed[start] = true;
    order.push_back(start);
    // order is the breadth-first queue: order[head] is expanded, its new neighbours appended
    for (std::size_t head = order.size() - 1; head < order.size(); ++head) {
      std::vector<int> next;
      for (const int k : adjacent[order[head]]) {
        if (placed[k]) continue;
        placed[k] = true;
        next.push_back(k);
      }
      std::sort(next.begin(), next.end(), by_degree);
      order.insert(order.end(), next.begin(), next.end());
    }
  }
  std::vector<int> position(nodes);
  for (int k = 0; k < nodes; ++k) position[order[nodes - 1 - k]] = k;
  return position;
}

/// A Rodrigues vector is re-based beyond 135 degrees: |phi| = 2 tan(67.5 deg) = 4.83.
const double kRebaseRodriguesNorm = 2.0 * std::tan(3.0 * M_PI / 8.0);

/// Lumped rotary inertia of one element at each of its nodes, section axes: paper eq (63)
/// extended by the section's own rotary inertia (MODEL_FORMAT.md):
/// diag(rhoJ l0, rhoI2 l0 + rhoA l0^3 / 12, rhoI3 l0 + rhoA l0^3 / 12) / 2; with
/// `rotary_inertia: section` the section's alone, diag(rhoJ, rhoI2, rhoI3) l0 / 2.
Vec3 element_rotary_inertia_diagonal(const model::Section& s, double l0,
                                     model::RotaryInertia lumping) {
  const double bend = lumping == model::RotaryInertia::kPaper ? s.rhoA * l0 * l0 * l0 / 12.0 : 0.0;
  return Vec3(s.rhoJ * l0, s.rhoI2 * l0 + bend, s.rhoI3 * l0 + bend) * 0.5;
}

Mat3 element_rotary_inertia(const model::Section& s, double l0, model::RotaryInertia lumping) {
  return element_rotary_inertia_diagonal(s, l0, lumping).asDiagonal();
}

/// [v x]^2 (= v v^T - |v|^2 I) with the operations of the 3x3 product skew(v) * skew(v) less
/// its terms with a zero factor, which are exact: the off-diagonal entries are the one product
/// v_i v_j, the diagonal ones the sum of the two negative squares. The same bits as the product.
Mat3 skew_square(const Vec3& v) {
  const double x = v(0), y = v(1), z = v(2);
  const double xy = y * x, xz = z * x, yz = z * y;
  Mat3 kk;
  kk << -z * z + -y * y, xy, xz,  //
      xy, -z * z + -x * x, yz,    //
      xz, yz, -y * y + -x * x;
  return kk;
}

/// rotations::rotation_from_rodrigues, C(phi) = I + ([phi x] + [phi x]^2 / 2) / (1 + |phi|^2 / 4),
/// entry by entry: the same operations (and bits) without its 3x3 temporaries.
Mat3 rodrigues_rotation(const Vec3& phi) {
  const double denom = 1.0 + 0.25 * phi.squaredNorm();
  const Mat3 kk = skew_square(phi);
  Mat3 c;
  c << 1.0 + (0.5 * kk(0, 0)) / denom, (-phi(2) + 0.5 * kk(0, 1)) / denom,
      (phi(1) + 0.5 * kk(0, 2)) / denom,  //
      (phi(2) + 0.5 * kk(1, 0)) / denom, 1.0 + (0.5 * kk(1, 1)) / denom,
      (-phi(0) + 0.5 * kk(1, 2)) / denom,  //
      (-phi(1) + 0.5 * kk(2, 0)) / denom, (phi(0) + 0.5 * kk(2, 1)) / denom,
      1.0 + (0.5 * kk(2, 2)) / denom;
  return c;
}

/// The Euler-parameter form of eq (A7) for parameters q = (eps, eps4) of any length,
/// C = ((eps4^2 - eps.eps) I + 2 eps eps^T + 2 eps4 [eps x]) / |q|^2, written as
/// C = I + 2 ([eps x]^2 + eps4 [eps x]) / |q|^2 ([eps x]^2 = eps eps^T - |eps|^2 I): orthogonal
/// for every q != 0 (integration lets |q| drift slightly from 1), one division, no temporaries.
Mat3 euler_rotation(const Vec3& e, double e4) {
  const double s = 2.0 / (e.squaredNorm() + e4 * e4);
  const Mat3 kk = skew_square(e);
  const double a = e4 * e(0), b = e4 * e(1), c = e4 * e(2);
  Mat3 r;
  r << 1.0 + s * kk(0, 0), s * (kk(0, 1) - c), s * (kk(0, 2) + b),  //
      s * (kk(1, 0) + c), 1.0 + s * kk(1, 1), s * (kk(1, 2) - a),   //
      s * (kk(2, 0) - b), s * (kk(2, 1) + a), 1.0 + s * kk(2, 2);
  return r;
}

/// m.inverse() as Eigen 3.4 evaluates it (LU/InverseImpl.h: cofactors, det = their dot
/// product with column 0, entries cofactor * (1 / det)), written out in scalars: the same
/// operations and bits in the project's x86-64 build, without the scalar stores and packet
/// reloads of the inverse that stalled store forwarding.
Mat3 cofactor_inverse(const Mat3& m) {
  const double c00 = m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1);
  const double c10 = m(2, 1) * m(0, 2) - m(2, 2) * m(0, 1);
  const double c20 = m(0, 1) * m(1, 2) - m(0, 2) * m(1, 1);
  const double det = (c00 * m(0, 0) + c10 * m(1, 0)) + c20 * m(2, 0);
  const double invdet = 1.0 / det;
  Mat3 r;
  r(0, 0) = c00 * invdet;
  r(0, 1) = c10 * invdet;
  r(0, 2) = c20 * invdet;
  r(1, 0) = (m(1, 2) * m(2, 0) - m(1, 0) * m(2, 2)) * invdet;  // cofactor (0, 1)
  r(1, 1) = (m(2, 2) * m(0, 0) - m(2, 0) * m(0, 2)) * invdet;  // cofactor (1, 1)
  r(1, 2) = (m(0, 2) * m(1, 0) - m(0, 0) * m(1, 2)) * invdet;  // cofactor (2, 1)
  r(2, 0) = (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0)) * invdet;  // cofactor (0, 2)
  r(2, 1) = (m(2, 0) * m(0, 1) - m(2, 1) * m(0, 0)) * invdet;  // cofactor (1, 2)
  r(2, 2) = (m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0)) * invdet;  // cofactor (2, 2)
  return r;
}

/// r * b with the sums of Eigen 3.4's product in the project's x86-64 build: rows 0 and 1 as
/// one SSE2 packet, (t0 + t1) + t2, row 2 as a scalar sum t0 + (t1 + t2).
Vec3 inverse_product(const Mat3& r, const Vec3& b) {
  return Vec3((r(0, 0) * b(0) + r(0, 1) * b(1)) + r(0, 2) * b(2),
              (r(1, 0) * b(0) + r(1, 1) * b(1)) + r(1, 2) * b(2),
              r(2, 0) * b(0) + (r(2, 1) * b(1) + r(2, 2) * b(2)));
}

/// m.inverse() * b as Eigen 3.4 evaluates it, the same bits.
Vec3 inverse_times(const Mat3& m, const Vec3& b) {
  return inverse_product(cofactor_inverse(m), b);
}

/// The inertia with its held rotation components (flags) replaced by identity rows and
/// columns: the matrix whose solve gives the free components and zero for the held ones.
Mat3 free_inertia(const Mat3& inertia, const bool held[3]) {
  Mat3 a = inertia;
  for (int c = 0; c < 3; ++c)
    if (held[c]) {
      a.row(c).setZero();
      a.col(c).setZero();
      a(c, c) = 1.0;
    }
  return a;
}

/// b with its held components (flags) zero.
Vec3 free_part(const Vec3& b, const bool held[3]) {
  Vec3 out = b;
  for (int c = 0; c < 3; ++c)
    if (held[c]) out(c) = 0.0;
  return out;
}

/// The minimal rotation H taking unit vector a to unit vector b (Rodrigues' formula with
/// k = a x b): H = I + [k x] + [k x]^2 / (1 + a.b); used for the current beam-axis frame
/// E = H E0 of the paper's configuration-dependent inertia (Appendix A, eq A4).
Mat3 minimal_rotation(const Vec3& a, const Vec3& b) {
  const Vec3 k = a.cross(b);
  const double s = 1.0 + a.dot(b);
  // (I + [k x]) + [k x]^2 / s entry by entry; [k x]^2 = k k^T - |k|^2 I through skew_square
  const Mat3 kk = skew_square(k);
  Mat3 h;
  h << 1.0 + kk(0, 0) / s, -k(2) + kk(0, 1) / s, k(1) + kk(0, 2) / s,  //
      k(2) + kk(1, 0) / s, 1.0 + kk(1, 1) / s, -k(0) + kk(1, 2) / s,   //
      -k(1) + kk(2, 0) / s, k(0) + kk(2, 1) / s, 1.0 + kk(2, 2) / s;
  return h;
}

/// Solves I w = b for the free components of w; held components (flags) are zero.
Vec3 solve_free(const Mat3& inertia, const Vec3& b, const bool held[3]) {
  if (!held[0] && !held[1] && !held[2]) return inverse_times(inertia, b);
  return inverse_times(free_inertia(inertia, held), free_part(b, held));
}

/// Most nodes keep the global axes as their base (the default orientation, until a re-basing):
/// then R_base C = C and the product, whose terms 1 * c and 0 * c are exact, is skipped.
bool base_is_identity(const Mat3& r) {
  return r(0, 0) == 1.0 && r(1, 1) == 1.0 && r(2, 2) == 1.0 && r(1, 0) == 0.0 && r(2, 0) == 0.0 &&
         r(0, 1) == 0.0 && r(2, 1) == 0.0 && r(0, 2) == 0.0 && r(1, 2) == 0.0;
}

}  // namespace

DynamicSystem::DynamicSystem(const Structure& structure, model::RotationParameters parameters,
                             model::InertiaModel inertia, StateOrder order)
    : s_(structure),
      parameters_(parameters),
      inertia_model_(inertia),
      block_(parameters == model::RotationParameters::kRodrigues ? 12 : 13) {
  const model::Model& m = s_.model();
  const int n_nodes = s_.node_count();
  const std::vector<int> position =
      order == StateOrder::kBandwidth ? bandwidth_positions(m) : identity_positions(n_nodes);
  offset_.resize(n_nodes);
  for (int n = 0; n < n_nodes; ++n) offset_[n] = position[n] * block_;
  base_.resize(n_nodes);
  euler_mode_.assign(n_nodes, parameters == model::RotationParameters::kEuler ? 1 : 0);
  mass_.assign(n_nodes, 0.0);
  inertia_rigid_.resize(n_nodes);
  for (int n = 0; n < n_nodes; ++n) {
    base_[n] = m.nodes[n].orientation;
    mass_[n] = m.nodes[n].mass;                           // eq (33)
    inertia_rigid_[n] = m.nodes[n].inertia.asDiagonal();  // eq (34), principal axes a = b
  }
  inertia_constant_ = inertia_rigid_;
  inverse_inertia_.assign(n_nodes, Mat3::Identity());
  for (int e = 0; e < s_.element_count(); ++e) {
    const model::Element& el = m.elements[e];
    const model::Section& sec = m.sections[el.section];
    const double half_mass = 0.5 * sec.rhoA * el.length;  // eq (62)
    mass_[el.node_i] += half_mass;
    mass_[el.node_j] += half_mass;
    const Mat3 d = element_rotary_inertia(sec, el.length, m.rotary_inertia);
    const auto& g = s_.geometry(e);
    // held fixed in the node axes: S_k D S_k^T with S_k = R_k0^T E0 (eqs 64-65 at t = 0)
    inertia_constant_[el.node_i] += g.s_i * d * g.s_i.transpose();
    inertia_constant_[el.node_j] += g.s_j * d * g.s_j.transpose();
  }
  dof_node_.assign(s_.free_dof_count(), -1);
  dof_component_.assign(s_.free_dof_count(), -1);
  for (int n = 0; n < n_nodes; ++n)
    for (int c = 0; c < 6; ++c)
      if (s_.dof(n, c) >= 0) {
        dof_node_[s_.dof(n, c)] = n;
        dof_component_[s_.dof(n, c)] = c;
      }
  prescribed_of_.assign(n_nodes, -1);
  for (std::size_t k = 0; k < m.prescribed.size(); ++k) prescribed_of_[m.prescribed[k].node] = k;
  for (int n = 0; n < n_nodes; ++n)
    (prescribed_of_[n] >= 0 ? prescribed_nodes_ : unprescribed_nodes_).push_back(n);
  supported_.assign(n_nodes, model::DofFlags{});
  for (const auto& sup : m.supports)
    for (int c = 0; c < 6; ++c) supported_[sup.node][c] = supported_[sup.node][c] || sup.fixed[c];

  // A free component without inertia makes the equations of motion singular.
  for (int n = 0; n < n_nodes; ++n) {
    const int p = prescribed_of_[n];
    bool free_translation = false;
    for (int c = 0; c < 3; ++c) {
      const bool given = p >= 0 && m.prescribed[p].displacement[c].has_value();
      free_translation = free_translation || (!supported_[n][c] && !given);
    }
    if (free_translation && !(mass_[n] > 0.0))
      throw std::invalid_argument("node '" + m.nodes[n].id +
                                  "' can translate but has no mass; expected a node mass or "
                                  "beams with rhoA > 0 (or support the node)");
    if (p >= 0 && m.prescribed[p].rotation) continue;
    const bool held[3] = {supported_[n][3], supported_[n][4], supported_[n][5]};
    if (held[0] && held[1] && held[2]) continue;
    const Mat3 j = free_inertia(inertia_constant_[n], held);
    // the conserving model's node inertia is constant: its inverse once, not at every rhs
    if (inertia_model_ == model::InertiaModel::kConserving)
      inverse_inertia_[n] = cofactor_inverse(j);
    const double smallest = Eigen::SelfAdjointEigenSolver<Mat3>(j).eigenvalues().minCoeff();
    const double largest = std::max(j.norm(), 1e-300);
    if (!(smallest > 1e-12 * largest) || !(smallest > 0.0))
      throw std::invalid_argument(
          "node '" + m.nodes[n].id +
          "' can rotate about an axis without rotary inertia; expected a node `inertia`, or "
          "sections with rhoJ > 0 (torsion) and rhoA or rhoI2/rhoI3 > 0 (bending), or support "
          "that rotation");
  }
  const JointSet& js = s_.joints();
  node_joints_.assign(n_nodes, {});
  for (int j = 0; j < js.joint_count(); ++j)
    for (int side = 0; side < 2; ++side)
      if (js.node(j, side) != model::kGround) node_joints_[js.node(j, side)].push_back({j, side});
  joint_reference_.assign(js.joint_count(), 0.0);
  node_at_.resize(n_nodes);
  for (int n = 0; n < n_nodes; ++n) node_at_[offset_[n] / block_] = n;
  // the shortest element length (1 without elements)
  if (s_.element_count() > 0) length_scale_ = std::numeric_limits<double>::infinity();
  for (int e = 0; e < s_.element_count(); ++e)
    length_scale_ = std::min(length_scale_, s_.geometry(e).l0);
  find_joint_groups();
  if (js.joint_count() > 0) check_joint_redundancy();
}

void DynamicSystem::find_joint_groups() {
  const JointSet& js = s_.joints();
  const model::Model& m = s_.model();
  const int n_nodes = s_.node_count();
  // joints that share a node are in one group (union-find, path halving)
  std::vector<int> parent(js.joint_count());
  std::iota(parent.begin(), parent.end(), 0);
  const auto root = [&parent](int j) {
    while (parent[j] != j) j = parent[j] = parent[parent[j]];
    return j;
  };
  for (int n = 0; n < n_nodes; ++n)
    for (std::size_t k = 1; k < node_joints_[n].size(); ++k)
      parent[root(node_joints_[n][k].first)] = root(node_joints_[n][0].first);
  std::vector<int> group_of_root(js.joint_count(), -1);
  for (int j = 0; j < js.joint_count(); ++j) {
    int& g = group_of_root[root(j)];
    if (g < 0) {
      g = static_cast<int>(joint_groups_.size());
      joint_groups_.emplace_back();
    }
    JointGroup& group = joint_groups_[g];
    group.joints.push_back(j);
    group.equation_start.push_back(group.equations);
    group.equations += js.kernel(j).equations();
  }
  group_of_.assign(n_nodes, -1);
  group_position_.assign(n_nodes, -1);
  const auto sort_unique = [](std::vector<int>& v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  };
  for (std::size_t g = 0; g < joint_groups_.size(); ++g) {
    JointGroup& group = joint_groups_[g];
    for (const int j : group.joints)
      for (int side = 0; side < 2; ++side)
        if (js.node(j, side) != model::kGround) group.nodes.push_back(js.node(j, side));
    sort_unique(group.nodes);
    for (std::size_t k = 0; k < group.nodes.size(); ++k) {
      group_of_[group.nodes[k]] = static_cast<int>(g);
      group_position_[group.nodes[k]] = static_cast<int>(k);
    }
    // a node's accelerations depend on its own state and its element neighbours' (the forces)
    std::vector<int> reach = group.nodes;
    for (const int n : group.nodes)
      for (const NodeElement& ne : s_.elements_of(n)) {
        const model::Element& el = m.elements[ne.element];
        reach.push_back(ne.end == 0 ? el.node_j : el.node_i);
      }
    sort_unique(reach);
    for (const int n : reach)
      for (int c = 0; c < block_; ++c) group.columns.push_back(offset_[n] + c);
    std::sort(group.columns.begin(), group.columns.end());
    max_group_nodes_ = std::max(max_group_nodes_, static_cast<int>(group.nodes.size()));
    max_group_columns_ = std::max(max_group_columns_, static_cast<int>(group.columns.size()));
    max_group_equations_ = std::max(max_group_equations_, group.equations);
  }
}

void DynamicSystem::check_joint_redundancy() const {
  DynamicWorkspace w = make_workspace();
  Vector y;
  initial_state(y);
  evaluate_motion(0.0, y.data(), w);
  update_inertia(w);
  update_mobility(w);
  evaluate_joints(0.0, false, w);
  w.lambda_rhs.setZero();
  solve_joint_matrix(w);
  const JointSet& js = s_.joints();
  const int m = js.equation_count();
  const auto joint_of = [&](int equation) {
    int j = 0;
    while (j + 1 < js.joint_count() && js.equation_offset(j + 1) <= equation) ++j;
    return j;
  };
  std::vector<char> involved(js.joint_count(), 0);
  int dependent = 0;
  if (m <= kDenseRedundancyCheck) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(
        Eigen::MatrixXd(w.joint_solver.matrix));
    const Vector& values = eig.eigenvalues();
    const double largest = std::max(values.cwiseAbs().maxCoeff(), 1e-300);
    for (int i = 0; i < m; ++i) {
      if (values(i) > kRedundantPivot * largest) continue;
      ++dependent;
      const Vector v = eig.eigenvectors().col(i);
      const double vmax = v.cwiseAbs().maxCoeff();
      for (int e = 0; e < m; ++e)  // the matrix's rows are in the solver's order
        if (std::abs(v(w.joint_solver.order(e))) > 0.1 * vmax) involved[joint_of(e)] = 1;
    }
  } else {
    const Vector d = w.joint_solver.ldlt.vectorD();
    const double largest = std::max(d.cwiseAbs().maxCoeff(), 1e-300);
    for (int i = 0; i < m; ++i) dependent += d(i) <= kRedundantPivot * largest ? 1 : 0;
  }
  if (dependent == 0) return;
  std::string names;
  for (int j = 0; j < js.joint_count(); ++j)
    if (involved[j]) names += (names.empty() ? "'" : ", '") + s_.model().joints[j].id + "'";
  throw std::invalid_argument(
      std::to_string(dependent) + " of the joint equations " +
      (names.empty() ? std::string() : "of joints " + names + " ") +
      "depend on the others (redundant joints, e.g. a closed loop of revolute joints with "
      "parallel axes between rigid bodies, or a joint between held nodes); flexdyn refuses "
      "redundant joint equations, whose reactions are not determined: replace a revolute joint "
      "of the loop by a universal or spherical one, or make a link flexible (docs/joints.md)");
}

DynamicWorkspace DynamicSystem::make_workspace() const {
  DynamicWorkspace w;
  const int n = s_.node_count();
  w.poses = s_.initial_poses();
  w.velocity.assign(n, Vec3::Zero());
  w.omega.assign(n, Vec3::Zero());
  w.f_int.setZero(6 * n);
  w.f_ext.setZero(6 * n);
  w.inertia = inertia_constant_;
  if (inertia_model_ == model::InertiaModel::kPaper) w.element_inertia.resize(s_.element_count());
  w.power_terms.resize(n);
  w.power_blocks.resize((n + kPowerBlock - 1) / kPowerBlock);
  w.joint_equations.resize(s_.joints().joint_count());
  w.mobility.resize(n);
  w.free_acceleration.resize(n);
  w.lambda.setZero(s_.constraint_count());
  w.lambda_rhs.setZero(s_.constraint_count());
  w.f_con.setZero(6 * n);
  return w;
}

void DynamicSystem::initial_state(Vector& y) const {
  const model::Model& m = s_.model();
  y.setZero(state_size());
  for (int n = 0; n < s_.node_count(); ++n) {
    double* b = y.data() + offset_[n];
    for (int c = 0; c < 3; ++c) {
      b[3 + c] = supported_[n][c] ? 0.0 : m.nodes[n].velocity(c);
      b[6 + c] = supported_[n][3 + c] ? 0.0 : m.nodes[n].angular_velocity(c);
    }
    // eps4 = cos(0); `switching` starts every node with its Rodrigues vector (phi, 0) = 0
    if (parameters_ == model::RotationParameters::kEuler) b[12] = 1.0;
  }
}

void DynamicSystem::state_scales(Vector& scale) const {
  scale.setOnes(state_size());
  for (int n = 0; n < s_.node_count(); ++n) scale.segment<3>(offset_[n]).setConstant(length_scale_);
}

int DynamicSystem::jacobian_half_bandwidth() const {
  // the multipliers couple every node of a group of joints: no band
  if (s_.constraint_count() > 0) return state_size() - 1;
  int b = 0;
  for (const auto& e : s_.model().elements)
    b = std::max(b, std::abs(offset_[e.node_i] - offset_[e.node_j]) / block_);
  return (b + 1) * block_ - 1;
}

bool DynamicSystem::uses_euler_parameters(int n) const {
  return euler_mode_[n] != 0;
}

Mat3 DynamicSystem::rotation_of(int node, const double* p) const {
  if (euler_mode_[node]) {
    const Mat3 c = euler_rotation(Vec3(p[0], p[1], p[2]), p[3]);
    return base_is_identity(base_[node]) ? c : Mat3(base_[node] * c);
  }
  const Mat3 c = rodrigues_rotation(Vec3(p[0], p[1], p[2]));
  return base_is_identity(base_[node]) ? c : Mat3(base_[node] * c);
}

PrescribedState DynamicSystem::prescribed_state(int node, double t) const {
  const model::Model& m = s_.model();
  const model::Prescribed& p = m.prescribed[prescribed_of_[node]];
  PrescribedState out;
  out.x = m.nodes[node].position;
  out.v = out.a = Vec3::Zero();
  for (int c = 0; c < 3; ++c)
    if (p.displacement[c]) {
      const model::TimeFunction& f = *p.displacement[c];
      out.x(c) += f(t);
      out.v(c) = f.derivative(t);
      out.a(c) = f.second_derivative(t);
    }
  out.r = m.nodes[node].orientation;
  out.omega = out.omega_dot = Vec3::Zero();
  if (p.rotation) {
    // R(t) = Rot(axis, angle(t)) R0: omega_b = R^T axis angle', omega_b' = R^T axis angle''
    // (the term -omega x omega of d(R^T)/dt vanishes)
    const double angle = p.rotation->angle(t);
    out.r = Eigen::AngleAxisd(angle, p.rotation->axis).toRotationMatrix() * out.r;
    const Vec3 axis_b = out.r.transpose() * p.rotation->axis;
    out.omega = axis_b * p.rotation->angle.derivative(t);
    out.omega_dot = axis_b * p.rotation->angle.second_derivative(t);
  }
  return out;
}

void DynamicSystem::evaluate_motion(double t, const double* y, DynamicWorkspace& w) const {
  const model::Model& m = s_.model();
  parallel::for_each(s_.node_count(), parallel::kNodes, [&](int n) {
    const double* b = y + offset_[n];
    for (int c = 0; c < 3; ++c) {
      w.poses.x[n](c) = m.nodes[n].position(c) + b[c];
      w.velocity[n](c) = b[3 + c];
      w.omega[n](c) = b[6 + c];
    }
    w.poses.r[n] = rotation_of(n, b + 9);
  });
  for (const int n : prescribed_nodes_) {
    const int p = prescribed_of_[n];
    const PrescribedState ps = prescribed_state(n, t);
    for (int c = 0; c < 3; ++c)
      if (m.prescribed[p].displacement[c]) {
        w.poses.x[n](c) = ps.x(c);
        w.velocity[n](c) = ps.v(c);
      }
    if (m.prescribed[p].rotation) {
      w.poses.r[n] = ps.r;
      w.omega[n] = ps.omega;
    }
  }
  if (!joint_reference_.empty()) w.poses.joint_reference = joint_reference_;
}

void DynamicSystem::update_inertia(DynamicWorkspace& w) const {
  if (inertia_model_ == model::InertiaModel::kConserving) return;  // constant in node axes
  // The paper's model: each element's lumped inertia is constant in the current beam-axis
  // frame E = H E0 (eq 63) and turned into node axes by D = C T^T H^T (eqs 64-65, A5-A6).
  const model::Model& m = s_.model();
  parallel::for_each(s_.element_count(), parallel::kElementForces, [&](int e) {
    const model::Element& el = m.elements[e];
    const Vec3 d =
        element_rotary_inertia_diagonal(m.sections[el.section], el.length, m.rotary_inertia);
    const Vec3 chord = (w.poses.x[el.node_j] - w.poses.x[el.node_i]).normalized();
    const Mat3 frame = minimal_rotation(el.frame.col(0), chord) * el.frame;
    for (int end = 0; end < 2; ++end) {
      const Mat3 q = w.poses.r[end == 0 ? el.node_i : el.node_j].transpose() * frame;
      // D diagonal: q D scales the columns of q (the zero terms of the full product are exact)
      w.element_inertia[e][end] = q * d.asDiagonal() * q.transpose();
    }
  });
  // node by node in element order: the sums of a serial loop over the elements
  parallel::for_each(s_.node_count(), parallel::kNodes, [&](int n) {
    w.inertia[n] = inertia_rigid_[n];
    for (const NodeElement& ne : s_.elements_of(n))
      w.inertia[n] += w.element_inertia[ne.element][ne.end];
  });
}

void DynamicSystem::node_accelerations(int n, double t, const DynamicWorkspace& w, Vec3& a,
                                       Vec3& omega_dot) const {
  const model::Model& m = s_.model();
  const int p = prescribed_of_[n];
  const Vec3 force = w.f_ext.segment<3>(6 * n) - w.f_int.segment<3>(6 * n);
  for (int c = 0; c < 3; ++c) a(c) = supported_[n][c] ? 0.0 : force(c) / mass_[n];  // eq (71)
  PrescribedState ps;
  if (p >= 0) {
    ps = prescribed_state(n, t);
    for (int c = 0; c < 3; ++c)
      if (m.prescribed[p].displacement[c]) a(c) = ps.a(c);
    if (m.prescribed[p].rotation) {
      omega_dot = ps.omega_dot;
      return;
    }
  }
  // eq (72): I omega' = M_ext - M_int - omega x (I omega), the gyroscopic terms of eqs (40), (69)
  const Mat3& j = w.inertia[n];
  const Vec3& om = w.omega[n];
  const Vec3 rhs = w.f_ext.segment<3>(6 * n + 3) - w.f_int.segment<3>(6 * n + 3) - om.cross(j * om);
  const bool held[3] = {supported_[n][3], supported_[n][4], supported_[n][5]};
  if (held[0] && held[1] && held[2])
    omega_dot = Vec3::Zero();
  else if (inertia_model_ == model::InertiaModel::kConserving)  // the bits of solve_free
    omega_dot = inverse_product(inverse_inertia_[n], free_part(rhs, held));
  else
    omega_dot = solve_free(j, rhs, held);
}

void DynamicSystem::rhs(double t, const double* y, double* ydot, DynamicWorkspace& w) const {
  evaluate_motion(t, y, w);
  update_inertia(w);
  s_.internal_forces(w.poses, w.f_int, w.assembly);
  s_.applied_loads_at(w.poses, t, w.f_ext);
  double power = add_joint_forces(t, w);
  const auto& free_nodes = unprescribed_nodes_;
  parallel::for_each(static_cast<int>(free_nodes.size()), parallel::kNodes,
                     [&](int k) { node_rates(free_nodes[k], t, y, ydot, w); });
  for (const int n : prescribed_nodes_) node_rates(n, t, y, ydot, w);
  // blocks of nodes fixed by the model, not by the threads: the same sum on any thread count,
  // each block summed by the thread that holds its nodes' terms in its cache
  const int n_nodes = s_.node_count();
  const auto sum_block = [&](int b) {
    double sum = -0.0;
    const int end = std::min(n_nodes, (b + 1) * kPowerBlock);
    for (int n = b * kPowerBlock; n < end; ++n)
      for (const double term : w.power_terms[n]) sum += term;
    w.power_blocks[b] = sum;
  };
  const int blocks = static_cast<int>(w.power_blocks.size());
  // over the threads only when the node loop was: handing two blocks to a sleeping worker on
  // every right-hand side made a 256-element implicit run 1.16 times slower on 2 threads
  if (n_nodes < parallel::kNodes.min_count)
    for (int b = 0; b < blocks; ++b) sum_block(b);
  else
    parallel::for_each(blocks, parallel::kNodeBlocks, sum_block);
  for (const double block : w.power_blocks) power += block;
  ydot[work_index()] = power;
}

void DynamicSystem::node_rates(int n, double t, const double* y, double* ydot,
                               DynamicWorkspace& w) const {
  const model::Model& m = s_.model();
  double* d = ydot + offset_[n];
  std::array<double, 4>& power = w.power_terms[n];
  power.fill(-0.0);  // x + -0.0 is x for every x, -0.0 included
  Vec3 a, omega_dot;
  node_accelerations(n, t, w, a, omega_dot);
  const Vec3& v = w.velocity[n];
  const Vec3& om = w.omega[n];
  const int p = prescribed_of_[n];
  for (int c = 0; c < 3; ++c) {
    const bool given = p >= 0 && m.prescribed[p].displacement[c].has_value();
    d[c] = given || supported_[n][c] ? 0.0 : v(c);      // eq (75)
    d[3 + c] = given || supported_[n][c] ? 0.0 : a(c);  // eq (76)
    // power: applied loads on free components, the driving force on prescribed ones
    if (given)
      power[c] = (mass_[n] * a(c) + w.f_int(6 * n + c)) * v(c);
    else if (!supported_[n][c])
      power[c] = w.f_ext(6 * n + c) * v(c);
  }
  if (p >= 0 && m.prescribed[p].rotation) {
    for (int k = 0; k < block_ - 6; ++k) d[6 + k] = 0.0;
    power[3] = (w.inertia[n] * omega_dot + w.f_int.segment<3>(6 * n + 3)).dot(om);
    return;
  }
  for (int c = 0; c < 3; ++c) d[6 + c] = omega_dot(c);  // eq (77)
  power[3] = w.f_ext.segment<3>(6 * n + 3).dot(om);     // held components have om = 0
  const double* q = y + offset_[n] + 9;
  if (!euler_mode_[n]) {  // eq (13): phi' = omega + phi x omega / 2 + phi (phi . omega) / 4
    const Vec3 phi(q[0], q[1], q[2]);
    const Vec3 rate = om + 0.5 * phi.cross(om) + 0.25 * phi * phi.dot(om);
    for (int c = 0; c < 3; ++c) d[9 + c] = rate(c);
    if (block_ == 13) d[12] = 0.0;  // `switching`: the unused fourth entry
  } else {  // eqs (10)-(11): eps' = (eps4 omega + eps x omega) / 2, eps4' = -omega . eps / 2
    const Vec3 e(q[0], q[1], q[2]);
    const Vec3 rate = 0.5 * (q[3] * om + e.cross(om));
    for (int c = 0; c < 3; ++c) d[9 + c] = rate(c);
    d[12] = -0.5 * om.dot(e);
  }
}

bool DynamicSystem::rebase_if_needed(double* y) {
  if (parameters_ == model::RotationParameters::kSwitching) return switch_if_needed(y);
  if (block_ != 12) return false;
  bool changed = false;
  for (int n = 0; n < s_.node_count(); ++n) {
    double* q = y + offset_[n] + 9;
    const Vec3 phi(q[0], q[1], q[2]);
    if (phi.norm() <= kRebaseRodriguesNorm) continue;
    // R = R_base C(phi) = (R_base C(phi)) C(0): same orientation, bounded parameters;
    // omega is in node axes and does not change
    Mat3 r = base_[n] * rotations::rotation_from_rodrigues<double>(phi);
    const Eigen::Quaterniond qn(r);
    base_[n] = qn.normalized().toRotationMatrix();
    q[0] = q[1] = q[2] = 0.0;
    changed = true;
  }
  return changed;
}

bool DynamicSystem::switch_if_needed(double* y) {
  // |phi| = 2 tan(theta / 2) and eps4 = cos(theta / 2) at the two thresholds
  static const double to_euler_norm = 2.0 * std::tan(kSwitchToEulerAngle / 2.0);
  static const double to_rodrigues_eps4 = std::cos(kSwitchToRodriguesAngle / 2.0);
  bool changed = false;
  for (int n = 0; n < s_.node_count(); ++n) {
    double* q = y + offset_[n] + 9;
    if (!euler_mode_[n]) {
      const Vec3 phi(q[0], q[1], q[2]);
      if (!(phi.norm() > to_euler_norm)) continue;
      // eqs (4)-(7): eps = phi / (2 sqrt(1 + |phi|^2 / 4)), eps4 = 1 / sqrt(1 + |phi|^2 / 4)
      const rotations::EulerParameters e = rotations::euler_from_rodrigues(phi);
      for (int c = 0; c < 3; ++c) q[c] = e.vec(c);
      q[3] = e.scalar;
    } else {
      const Vec3 e(q[0], q[1], q[2]);
      const double norm = std::sqrt(e.squaredNorm() + q[3] * q[3]);
      if (!(std::abs(q[3]) > to_rodrigues_eps4 * norm)) continue;
      // phi = 2 eps / eps4 (eq 7), the same for q and -q: the rotation may have passed a turn
      const Vec3 phi = 2.0 * e / q[3];
      for (int c = 0; c < 3; ++c) q[c] = phi(c);
      q[3] = 0.0;
    }
    euler_mode_[n] = euler_mode_[n] ? 0 : 1;
    ++switches_;
    changed = true;
  }
  return changed;
}

Eigen::Matrix<double, 3, 4> DynamicSystem::rotation_per_parameter(int n, const double* p) const {
  Eigen::Matrix<double, 3, 4> d = Eigen::Matrix<double, 3, 4>::Zero();
  const Vec3 e(p[0], p[1], p[2]);
  if (!euler_mode_[n]) {  // eq (12): d theta = T(phi)^-1 d phi
    d.leftCols<3>() = rotations::rodrigues_rate_matrix_inverse<double>(e);
    return d;
  }
  return rotations::rotation_increment_per_euler_parameters({e, p[3]});
}

Mat3 DynamicSystem::inverse_inertia(int n, const Mat3& inertia) const {
  const bool held[3] = {supported_[n][3], supported_[n][4], supported_[n][5]};
  const int p = prescribed_of_[n];
  const bool rotation_given = p >= 0 && s_.model().prescribed[p].rotation.has_value();
  if (inertia_model_ == model::InertiaModel::kConserving && !rotation_given) {
    // the right-hand side's inverse of the constant inertia (free components; held ones 0)
    Mat3 s = inverse_inertia_[n];
    for (int c = 0; c < 3; ++c)
      if (held[c]) {
        s.row(c).setZero();
        s.col(c).setZero();
      }
    return s;
  }
  Mat3 s;
  for (int c = 0; c < 3; ++c) s.col(c) = solve_free(inertia, Vec3::Unit(c), held);
  return s;
}

void DynamicSystem::jacobian(double t, const double* y, DynamicWorkspace& w,
                             SparseMatrix& j) const {
  const bool joints = !joint_groups_.empty();
  if (joints) {  // the multipliers, joint equations, mobility and forces at (t, y), and the motion
    w.joint_jacobian.rates.resize(state_size());
    rhs(t, y, w.joint_jacobian.rates.data(), w);
  } else {
    evaluate_motion(t, y, w);
  }
  s_.tangent_at(w.poses, t, w.tangent, w.assembly);
  JacobianLayout& layout = w.jacobian_layout;
  const int n_nodes = s_.node_count();
  layout.rotation_per_parameter.resize(n_nodes);
  layout.inverse_inertia.resize(n_nodes);
  parallel::for_each(n_nodes, parallel::kNodes, [&](int n) {
    layout.rotation_per_parameter[n] = rotation_per_parameter(n, y + offset_[n] + 9);
    layout.inverse_inertia[n] = inverse_inertia(n, w.inertia[n]);
  });
  if (!layout.ready) {
    assemble_jacobian_by_triplets(y, w, j);
    if (joints) add_joint_jacobian(t, w, j);
    return;
  }
  if (j.rows() != state_size() || j.nonZeros() != layout.pattern.nonZeros()) j = layout.pattern;
  // Each node's columns hold its own terms only: nodes fill disjoint values, each value its terms
  // in the order of the triplets, from the first term (-0.0 + x is x; the diagonal's first
  // triplet is +0.0), as setFromTriplets sums them.
  double* values = j.valuePtr();
  const int* outer = j.outerIndexPtr();
  const auto fill_columns = [&](int first, int count) {
    std::fill(values + outer[first], values + outer[first + count], -0.0);
    for (int c = first; c < first + count; ++c) values[layout.diagonal[c]] = 0.0;
  };
  parallel::for_each(n_nodes, parallel::kElementTangents, [&](int n) {
    fill_columns(offset_[n], block_);
    const int* target = layout.term_target.data() + layout.term_start[n];
    jacobian_terms(n, y, w, [&](int, int, double value) { values[*target++] += value; });
  });
  fill_columns(work_index(), 1);
  if (joints) add_joint_jacobian(t, w, j);
}

void DynamicSystem::assemble_jacobian_by_triplets(const double* y, DynamicWorkspace& w,
                                                  SparseMatrix& j) const {
  // The first call: the pattern and where each term lands in it, for the later calls.
  JacobianLayout& layout = w.jacobian_layout;
  auto& tr = w.triplets;
  tr.clear();
  for (int k = 0; k < state_size(); ++k) tr.emplace_back(k, k, 0.0);
  const int n_nodes = s_.node_count();
  layout.term_start.assign(n_nodes + 1, 0);
  for (int n = 0; n < n_nodes; ++n) {
    jacobian_terms(n, y, w,
                   [&](int row, int col, double value) { tr.emplace_back(row, col, value); });
    layout.term_start[n + 1] = static_cast<int>(tr.size()) - state_size();
  }
  const int node_terms = static_cast<int>(tr.size());
  // joints: each group's acceleration rows in its columns (set by add_joint_jacobian)
  for (const JointGroup& g : joint_groups_)
    for (const int col : g.columns)
      for (const int n : g.nodes)
        for (int e = 3; e < 9; ++e) tr.emplace_back(offset_[n] + e, col, 0.0);
  j.resize(state_size(), state_size());
  j.setFromTriplets(tr.begin(), tr.end());
  const auto position = [&](int row, int col) {
    const int* first = j.innerIndexPtr() + j.outerIndexPtr()[col];
    const int* last = j.innerIndexPtr() + j.outerIndexPtr()[col + 1];
    return static_cast<int>(std::lower_bound(first, last, row) - j.innerIndexPtr());
  };
  layout.diagonal.resize(state_size());
  for (int k = 0; k < state_size(); ++k) layout.diagonal[k] = position(k, k);
  layout.term_target.resize(node_terms - state_size());
  for (int k = state_size(); k < node_terms; ++k)
    layout.term_target[k - state_size()] = position(tr[k].row(), tr[k].col());
  layout.group_target.assign(joint_groups_.size(), {});
  for (std::size_t g = 0, k = node_terms; g < joint_groups_.size(); ++g) {
    const std::size_t entries = 6 * joint_groups_[g].nodes.size() * joint_groups_[g].columns.size();
    for (std::size_t e = 0; e < entries; ++e, ++k)
      layout.group_target[g].push_back(position(tr[k].row(), tr[k].col()));
  }
  layout.pattern = j;
  std::vector<Eigen::Triplet<double>>().swap(tr);  // tens of MB for large models
  layout.ready = true;
}

template <class Add>
void DynamicSystem::jacobian_terms(int n, const double* y, const DynamicWorkspace& w,
                                   const Add& add) const {
  const model::Model& m = s_.model();
  const JacobianLayout& layout = w.jacobian_layout;
  const auto& d = layout.rotation_per_parameter;
  const auto& s_inv = layout.inverse_inertia;
  const int rates = block_ - 9;  // parameter entries per node: 3 or 4
  // K (d(f_int - f_ext)/d(x, theta)) into the rows of v' (eq 76) and omega' (eq 77): the columns
  // of node n's dofs, increasing, each row of K in its order
  const SparseMatrix& k = w.tangent;
  const int o = offset_[n];
  for (int cc = 0; cc < 6; ++cc) {
    const int col = s_.dof(n, cc);
    if (col < 0) continue;
    for (SparseMatrix::InnerIterator it(k, col); it; ++it) {
      const int rn = dof_node_[it.row()], rc = dof_component_[it.row()];
      const auto add_k = [&](int row, double factor) {  // factor * K(row dof, col dof) into y
        if (cc < 3) {
          add(row, o + cc, factor * it.value());
          return;
        }
        for (int q = 0; q < rates; ++q) add(row, o + 9 + q, factor * it.value() * d[n](cc - 3, q));
      };
      if (rc < 3) {
        add_k(offset_[rn] + 3 + rc, -1.0 / mass_[rn]);  // v' = (F_ext - F_int) / m
      } else {
        for (int a = 0; a < 3; ++a) add_k(offset_[rn] + 6 + a, -s_inv[rn](a, rc - 3));
      }
    }
  }
  const int p = prescribed_of_[n];
  for (int c = 0; c < 3; ++c) {  // u' = v (eq 75)
    const bool given = p >= 0 && m.prescribed[p].displacement[c].has_value();
    if (!given && !supported_[n][c]) add(o + c, o + 3 + c, 1.0);
  }
  if (p >= 0 && m.prescribed[p].rotation) return;
  // omega' = S (M - omega x I omega): d/d omega = -S ([omega x] I - [(I omega) x])
  const Mat3& inertia = w.inertia[n];
  const Vec3& om = w.omega[n];
  const Mat3 gyro = -s_inv[n] * (rotations::skew<double>(om) * inertia -
                                 rotations::skew<double>(Vec3(inertia * om)));
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) add(o + 6 + a, o + 6 + b, gyro(a, b));
  // the parameters' rates: eq (13), or eqs (10)-(11)
  const double* q = y + o + 9;
  const Vec3 e(q[0], q[1], q[2]);
  Eigen::Matrix<double, 4, 3> by_omega = Eigen::Matrix<double, 4, 3>::Zero();
  Eigen::Matrix4d by_parameters = Eigen::Matrix4d::Zero();
  if (!euler_mode_[n]) {
    by_omega.topRows<3>() = rotations::rodrigues_rate_matrix<double>(e);
    by_parameters.topLeftCorner<3, 3>() =
        -0.5 * rotations::skew<double>(om) +
        0.25 * (e.dot(om) * Mat3::Identity() + e * om.transpose());
  } else {
    by_omega.topRows<3>() = 0.5 * (q[3] * Mat3::Identity() + rotations::skew<double>(e));
    by_omega.row(3) = -0.5 * e.transpose();
    by_parameters.topLeftCorner<3, 3>() = -0.5 * rotations::skew<double>(om);
    by_parameters.block<3, 1>(0, 3) = 0.5 * om;
    by_parameters.block<1, 3>(3, 0) = -0.5 * om.transpose();
  }
  for (int a = 0; a < rates; ++a) {
    for (int b = 0; b < 3; ++b) add(o + 9 + a, o + 6 + b, by_omega(a, b));
    for (int b = 0; b < rates; ++b) add(o + 9 + a, o + 9 + b, by_parameters(a, b));
  }
}

// The joints' part of the Jacobian (docs/joints.md, "Implicit integrator"). The accelerations are
// a = a_free + W G^T lambda, with lambda such that G a = gamma at every state. With B = da/dy at
// lambda held (d a_free / dy from the rest of the Jacobian, and W d(G^T lambda + f_spring)/dy
// from the kernels) and D = d(G a - gamma)/dy at a held, differentiating G a = gamma gives
// G W G^T d lambda / dy = -(D + G B), and da/dy = B + W G^T d lambda / dy.

void DynamicSystem::add_joint_jacobian(double t, DynamicWorkspace& w, SparseMatrix& j) const {
  const JointSet& js = s_.joints();
  JointJacobianScratch& sc = w.joint_jacobian;
  const JointSolver& solver = w.joint_solver;  // factored at the state by rhs()
  if (sc.rows.rows() < 6 * max_group_nodes_ || sc.rows.cols() < max_group_columns_) {
    // sized once for the largest group; each group works in the top-left corner
    sc.rows.resize(6 * max_group_nodes_, max_group_columns_);
    sc.equations.resize(max_group_equations_, max_group_columns_);
    sc.multipliers.resize(max_group_equations_, max_group_columns_);
    sc.forces.resize(6, max_group_columns_);
    sc.permuted.setZero(js.equation_count());
    sc.acceleration.resize(max_group_nodes_);
    sc.indices.reserve(max_group_equations_);
    sc.solver_row.reserve(max_group_equations_);
  }
  double* values = j.valuePtr();
  for (std::size_t gi = 0; gi < joint_groups_.size(); ++gi) {
    const JointGroup& g = joint_groups_[gi];
    const int nodes = static_cast<int>(g.nodes.size());
    const int rows = 6 * nodes, cols = static_cast<int>(g.columns.size());
    // d a_free / dy: the acceleration rows of the group's nodes as jacobian() filled them
    sc.rows.topLeftCorner(rows, cols).setZero();
    for (int k = 0; k < cols; ++k)
      for (SparseMatrix::InnerIterator it(j, g.columns[k]); it; ++it) {
        const int r = static_cast<int>(it.row());
        if (r >= work_index()) continue;
        const int n = node_at_[r / block_], e = r - offset_[n];
        if (e >= 3 && e < 9 && group_of_[n] == static_cast<int>(gi))
          sc.rows(6 * group_position_[n] + e - 3, k) = it.value();
      }
    for (int k = 0; k < nodes; ++k) {
      Vec3 a, omega_dot;
      node_accelerations(g.nodes[k], t, w, a, omega_dot);  // the joints' forces included
      sc.acceleration[k] << a, omega_dot;
    }
    sc.equations.topLeftCorner(g.equations, cols).setZero();
    for (std::size_t q = 0; q < g.joints.size(); ++q)
      add_joint_kernel_derivatives(g, static_cast<int>(q), t, w);
    // D + G B
    for (std::size_t q = 0; q < g.joints.size(); ++q) {
      const joints::Equations& eq = w.joint_equations[g.joints[q]];
      for (int side = 0; side < 2; ++side) {
        const int n = js.node(g.joints[q], side);
        if (n == model::kGround) continue;
        sc.equations.block(g.equation_start[q], 0, eq.phi.size(), cols).noalias() +=
            eq.jacobian.middleCols<6>(6 * side) * sc.rows.block(6 * group_position_[n], 0, 6, cols);
      }
    }
    // d lambda / dy, column by column with the joint solver's factors on the group's equations
    // alone (G W G^T is block diagonal over the groups, and so are its factors)
    sc.solver_row.clear();  // the group's equations in order: their rows in the solver's order
    for (std::size_t q = 0; q < g.joints.size(); ++q)
      for (int i = 0; i < js.kernel(g.joints[q]).equations(); ++i)
        sc.solver_row.push_back(solver.order(js.equation_offset(g.joints[q]) + i));
    sc.indices = sc.solver_row;
    std::sort(sc.indices.begin(), sc.indices.end());
    for (int k = 0; k < cols; ++k) {
      for (int e = 0; e < g.equations; ++e) sc.permuted(sc.solver_row[e]) = -sc.equations(e, k);
      solver.ldlt.solve_on(sc.indices, sc.permuted);
      for (int e = 0; e < g.equations; ++e) sc.multipliers(e, k) = sc.permuted(sc.solver_row[e]);
    }
    // da/dy = B + W G^T d lambda / dy
    for (std::size_t q = 0; q < g.joints.size(); ++q) {
      const joints::Equations& eq = w.joint_equations[g.joints[q]];
      for (int side = 0; side < 2; ++side) {
        const int n = js.node(g.joints[q], side);
        if (n == model::kGround) continue;
        sc.forces.leftCols(cols).noalias() =
            eq.jacobian.middleCols<6>(6 * side).transpose() *
            sc.multipliers.block(g.equation_start[q], 0, eq.phi.size(), cols);
        sc.rows.block(6 * group_position_[n], 0, 6, cols).noalias() +=
            w.mobility[n] * sc.forces.leftCols(cols);
      }
    }
    const int* target = w.jacobian_layout.group_target[gi].data();
    for (int k = 0; k < cols; ++k)
      for (int r = 0; r < rows; ++r) values[*target++] = sc.rows(r, k);
  }
}

namespace {

/// Side s with its variable `var` of (x, theta, v, omega) changed by h; theta as the update
/// R <- R exp([h e x]) of the joint kernels (joints/joint.hpp).
joints::Side perturbed_side(const joints::Side& s, int var, double h) {
  joints::Side p = s;
  if (var < 3)
    p.x(var) += h;
  else if (var < 6)
    p.r = s.r * Eigen::AngleAxisd(h, Vec3::Unit(var - 3)).toRotationMatrix();
  else if (var < 9)
    p.v(var - 6) += h;
  else
    p.w(var - 9) += h;
  return p;
}

}  // namespace

void DynamicSystem::add_joint_kernel_derivatives(const JointGroup& g, int q, double t,
                                                 DynamicWorkspace& w) const {
  // central differences: step eps^(1/3) of the variable's scale, error ~ eps^(2/3) relative
  static const double root3_eps = std::cbrt(std::numeric_limits<double>::epsilon());
  const JointSet& js = s_.joints();
  JointJacobianScratch& sc = w.joint_jacobian;
  const int jt = g.joints[q];
  const joints::Joint& kernel = js.kernel(jt);
  const int count = kernel.equations();
  const joints::Drive drive = js.drive(jt, t, true);
  const double reference = joint_reference_[jt];
  const joints::Values lambda = w.lambda.segment(js.equation_offset(jt), count);
  const int node[2] = {js.node(jt, 0), js.node(jt, 1)};
  joints::Side side[2];
  js.sides(jt, w.poses, {&w.velocity, &w.omega}, side[0], side[1]);
  joints::Vec12 acceleration = joints::Vec12::Zero();  // held: D is at fixed accelerations
  for (int s = 0; s < 2; ++s)
    if (node[s] != model::kGround)
      acceleration.segment<6>(6 * s) = sc.acceleration[group_position_[node[s]]];
  joints::Equations eq;
  // G a - gamma, and the joint's force on its 12 variables at lambda held
  const auto kernel_functions = [&](const joints::Side& a, const joints::Side& b, joints::Values& h,
                                    joints::Vec12& f) {
    kernel.evaluate(a, b, drive, true, eq);
    h = eq.jacobian * acceleration - eq.gamma;
    f = eq.jacobian.transpose() * lambda + js.spring_damper_force(jt, a, b, reference);
  };
  joints::Values h_plus, h_minus;
  joints::Vec12 f_plus, f_minus;
  for (int s = 0; s < 2; ++s) {
    const int n = node[s];
    if (n == model::kGround) continue;
    // node n's block is whole and contiguous in the group's columns, from `first` on
    const int first = static_cast<int>(
        std::lower_bound(g.columns.begin(), g.columns.end(), offset_[n]) - g.columns.begin());
    const Eigen::Matrix<double, 3, 4>& d_theta = w.jacobian_layout.rotation_per_parameter[n];
    for (int var = 0; var < 12; ++var) {
      const int component = var < 6 ? var : var - 6;  // 0-2 translation, 3-5 rotation
      if (s_.dof(n, component) < 0) continue;         // held or prescribed: no state entry
      double value = 0.0, scale = 1.0;
      if (var < 3) {
        value = side[s].x(var);
        scale = length_scale_;
      } else if (var >= 6) {
        value = var < 9 ? side[s].v(var - 6) : side[s].w(var - 9);
      }
      const double h = root3_eps * std::max(std::abs(value), scale);
      joints::Side plus[2] = {side[0], side[1]}, minus[2] = {side[0], side[1]};
      plus[s] = perturbed_side(side[s], var, h);
      minus[s] = perturbed_side(side[s], var, -h);
      kernel_functions(plus[0], plus[1], h_plus, f_plus);
      kernel_functions(minus[0], minus[1], h_minus, f_minus);
      const joints::Values dh = (h_plus - h_minus) / (2.0 * h);
      const joints::Vec12 df = (f_plus - f_minus) / (2.0 * h);
      const auto add_column = [&](int entry, double weight) {  // node n's state entry
        const int k = first + entry;
        sc.equations.block(g.equation_start[q], k, count, 1) += weight * dh;
        for (int s2 = 0; s2 < 2; ++s2)
          if (node[s2] != model::kGround)
            sc.rows.block<6, 1>(6 * group_position_[node[s2]], k) +=
                weight * (w.mobility[node[s2]] * df.segment<6>(6 * s2));
      };
      if (var < 3) {
        add_column(var, 1.0);  // u
      } else if (var < 6) {    // the parameters: d theta = T dp (rotation_per_parameter)
        for (int p = 0; p < block_ - 9; ++p)
          if (d_theta(var - 3, p) != 0.0) add_column(9 + p, d_theta(var - 3, p));
      } else {
        add_column(3 + (var - 6), 1.0);  // v, then omega
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Joints (docs/joints.md): Lagrange multipliers from the acceleration-level equations at every
// right-hand side, G W G^T lambda = gamma - G a_free, with W the lumped mobility (inverse mass
// and inertia on the free components), and projection of the state back onto phi = 0 and
// G w + phi_t = 0 after each step.

double DynamicSystem::add_joint_forces(double t, DynamicWorkspace& w) const {
  if (s_.joints().joint_count() == 0) return 0.0;
  const NodeRates rates{&w.velocity, &w.omega};
  s_.joints().add_spring_forces(w.poses, rates, w.f_int);
  solve_multipliers(t, w);
  w.f_ext += w.f_con;  // the joints' forces act on the nodes like applied ones
  return s_.joints().damper_power(w.poses, rates);
}

void DynamicSystem::update_mobility(DynamicWorkspace& w) const {
  const model::Model& m = s_.model();
  for (int n = 0; n < s_.node_count(); ++n) {
    Eigen::Matrix<double, 6, 6>& wn = w.mobility[n];
    wn.setZero();
    const int p = prescribed_of_[n];
    for (int c = 0; c < 3; ++c) {
      const bool given = p >= 0 && m.prescribed[p].displacement[c].has_value();
      if (!given && !supported_[n][c]) wn(c, c) = 1.0 / mass_[n];
    }
    if (p >= 0 && m.prescribed[p].rotation) continue;
    const bool held[3] = {supported_[n][3], supported_[n][4], supported_[n][5]};
    if (!(held[0] && held[1] && held[2])) wn.block<3, 3>(3, 3) = inverse_inertia(n, w.inertia[n]);
  }
}

void DynamicSystem::evaluate_joints(double t, bool motion, DynamicWorkspace& w) const {
  const JointSet& js = s_.joints();
  const NodeRates rates{&w.velocity, &w.omega};
  for (int j = 0; j < js.joint_count(); ++j) {
    joints::Side a, b;
    js.sides(j, w.poses, rates, a, b);
    js.kernel(j).evaluate(a, b, js.drive(j, t, motion), motion, w.joint_equations[j]);
  }
}

void DynamicSystem::solve_joint_matrix(DynamicWorkspace& w) const {
  // G W G^T: blocks of the joints that share a node, summed over the shared nodes. The first
  // call builds the pattern (every block, and the diagonal); later calls only refill its values.
  const JointSet& js = s_.joints();
  JointSolver& solver = w.joint_solver;
  const int m = js.equation_count();
  if (!solver.analyzed) {
    // the pattern (every block of joints sharing a node, and the diagonal), ordered by AMD once:
    // the factorization then needs no permutation of its own, which would allocate every time
    std::vector<Eigen::Triplet<double>> pattern;
    for (int i = 0; i < m; ++i) pattern.emplace_back(i, i, 1.0);
    for (int n = 0; n < s_.node_count(); ++n)
      for (const auto& [j, sj] : node_joints_[n])
        for (const auto& [k, sk] : node_joints_[n])
          for (int r = 0; r < js.kernel(j).equations(); ++r)
            for (int c = 0; c < js.kernel(k).equations(); ++c)
              pattern.emplace_back(js.equation_offset(j) + r, js.equation_offset(k) + c, 1.0);
    SparseMatrix natural(m, m);
    natural.setFromTriplets(pattern.begin(), pattern.end());
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> amd;
    Eigen::AMDOrdering<int>()(natural.selfadjointView<Eigen::Lower>(), amd);
    // AMD's P maps new to old rows (P^-1 A P is factored); order maps old to new
    solver.order.resize(m);
    for (int i = 0; i < m; ++i) solver.order(amd.indices()(i)) = i;
    for (auto& t : pattern)
      t = Eigen::Triplet<double>(solver.order(t.row()), solver.order(t.col()), 0.0);
    solver.matrix.resize(m, m);
    solver.matrix.setFromTriplets(pattern.begin(), pattern.end());
    solver.ldlt.analyzePattern(solver.matrix);
    // the node blocks' entries follow the m diagonal ones in the order of the fill below
    solver.value_index.clear();
    for (std::size_t k = m; k < pattern.size(); ++k)
      solver.value_index.push_back(static_cast<int>(
          &solver.matrix.coeffRef(pattern[k].row(), pattern[k].col()) - solver.matrix.valuePtr()));
    solver.permuted.resize(m);
    solver.solution.resize(m);
    solver.analyzed = true;
  }
  SparseMatrix& a = solver.matrix;
  double* values = a.valuePtr();
  std::fill(values, values + a.nonZeros(), 0.0);
  const int* target = solver.value_index.data();
  using Block = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, joints::kMaxEquations,
                              joints::kMaxEquations>;
  for (int n = 0; n < s_.node_count(); ++n)
    for (const auto& [j, sj] : node_joints_[n]) {
      const auto gj = w.joint_equations[j].jacobian.middleCols<6>(6 * sj);
      const Eigen::Matrix<double, Eigen::Dynamic, 6, 0, joints::kMaxEquations, 6> gw =
          gj * w.mobility[n];
      for (const auto& [k, sk] : node_joints_[n]) {
        const Block block = gw * w.joint_equations[k].jacobian.middleCols<6>(6 * sk).transpose();
        for (int r = 0; r < block.rows(); ++r)
          for (int c = 0; c < block.cols(); ++c) values[*target++] += block(r, c);
      }
    }
  solver.ldlt.factorize_in_place(a);
  for (int i = 0; i < m; ++i) solver.permuted(solver.order(i)) = w.lambda_rhs(i);
  solver.solution = solver.ldlt.solve(solver.permuted);
  for (int i = 0; i < m; ++i) w.lambda(i) = solver.solution(solver.order(i));
}

void DynamicSystem::solve_multipliers(double t, DynamicWorkspace& w) const {
  const JointSet& js = s_.joints();
  for (int n = 0; n < s_.node_count(); ++n) {
    Vec3 a, omega_dot;
    node_accelerations(n, t, w, a, omega_dot);
    w.free_acceleration[n] << a, omega_dot;
  }
  update_mobility(w);
  evaluate_joints(t, true, w);
  for (int j = 0; j < js.joint_count(); ++j) {
    const joints::Equations& eq = w.joint_equations[j];
    auto rhs = w.lambda_rhs.segment(js.equation_offset(j), eq.phi.size());
    rhs = eq.gamma;
    for (int side = 0; side < 2; ++side) {
      const int n = js.node(j, side);
      if (n != model::kGround) rhs -= eq.jacobian.middleCols<6>(6 * side) * w.free_acceleration[n];
    }
  }
  solve_joint_matrix(w);
  joint_forces(w.lambda, w, w.f_con);
}

void DynamicSystem::joint_forces(const Vector& mu, const DynamicWorkspace& w, Vector& f) const {
  const JointSet& js = s_.joints();
  f.setZero(6 * s_.node_count());
  for (int j = 0; j < js.joint_count(); ++j) {
    const joints::Equations& eq = w.joint_equations[j];
    const auto mu_j = mu.segment(js.equation_offset(j), eq.phi.size());
    for (int side = 0; side < 2; ++side) {
      const int n = js.node(j, side);
      if (n != model::kGround)
        f.segment<6>(6 * n) += eq.jacobian.middleCols<6>(6 * side).transpose() * mu_j;
    }
  }
}

joints::Values DynamicSystem::joint_rate(int j, const DynamicWorkspace& w) const {
  joints::Side a, b;
  s_.joints().sides(j, w.poses, {&w.velocity, &w.omega}, a, b);
  Eigen::Matrix<double, 12, 1> z;
  z << a.v, a.w, b.v, b.w;
  const joints::Equations& eq = w.joint_equations[j];
  return eq.jacobian * z + eq.phi_t;
}

void DynamicSystem::mobility_times_forces(const Vector& mu, const DynamicWorkspace& w,
                                          Vector& dz) const {
  Vector f;
  joint_forces(mu, w, f);
  dz.resize(f.size());
  for (int n = 0; n < s_.node_count(); ++n)
    dz.segment<6>(6 * n) = -(w.mobility[n] * f.segment<6>(6 * n));
}

void DynamicSystem::apply_position_increment(const Vector& dz, double* y) const {
  for (int n = 0; n < s_.node_count(); ++n) {
    double* b = y + offset_[n];
    for (int c = 0; c < 3; ++c) b[c] += dz(6 * n + c);
    const Vec3 dtheta = dz.segment<3>(6 * n + 3);
    if (dtheta == Vec3::Zero()) continue;
    double* q = b + 9;
    const Vec3 e(q[0], q[1], q[2]);
    if (!euler_mode_[n]) {  // eq (13) as a map of increments: d phi = T(phi) d theta
      const Vec3 d = rotations::rodrigues_rate_matrix<double>(e) * dtheta;
      for (int c = 0; c < 3; ++c) q[c] += d(c);
    } else {  // eqs (10)-(11)
      const Vec3 d = 0.5 * (q[3] * dtheta + e.cross(dtheta));
      q[3] -= 0.5 * dtheta.dot(e);
      for (int c = 0; c < 3; ++c) q[c] += d(c);
    }
  }
}

void DynamicSystem::apply_velocity_increment(const Vector& dw, double* y) const {
  for (int n = 0; n < s_.node_count(); ++n) {
    double* b = y + offset_[n];
    for (int c = 0; c < 6; ++c) b[3 + c] += dw(6 * n + c);
  }
}

DynamicSystem::ConstraintViolation DynamicSystem::violation_of(const DynamicWorkspace& w) const {
  ConstraintViolation v;
  for (int j = 0; j < s_.joints().joint_count(); ++j) {
    v.position = std::max(v.position, w.joint_equations[j].phi.cwiseAbs().maxCoeff());
    v.velocity = std::max(v.velocity, joint_rate(j, w).cwiseAbs().maxCoeff());
  }
  return v;
}

DynamicSystem::ConstraintViolation DynamicSystem::constraint_violation(double t, const double* y,
                                                                       DynamicWorkspace& w) const {
  if (s_.constraint_count() == 0) return {};
  evaluate_motion(t, y, w);
  evaluate_joints(t, true, w);
  return violation_of(w);
}

DynamicSystem::ConstraintViolation DynamicSystem::project(double t, double* y,
                                                          DynamicWorkspace& w) const {
  if (s_.constraint_count() == 0) return {};
  constexpr int kIterations = 4;
  ConstraintViolation before = constraint_violation(t, y, w);
  double size = 1.0, speed = 0.0;
  for (int n = 0; n < s_.node_count(); ++n) size = std::max(size, w.poses.x[n].norm());
  for (int n = 0; n < s_.node_count(); ++n)
    speed = std::max({speed, w.velocity[n].norm(), size * w.omega[n].norm()});
  update_inertia(w);
  update_mobility(w);
  Vector dz;
  ConstraintViolation now = before;
  for (int it = 0; it < kIterations && now.position > kConstraintTolerance * size; ++it) {
    for (int j = 0; j < s_.joints().joint_count(); ++j)
      w.lambda_rhs.segment(s_.joints().equation_offset(j), w.joint_equations[j].phi.size()) =
          w.joint_equations[j].phi;
    solve_joint_matrix(w);
    mobility_times_forces(w.lambda, w, dz);
    apply_position_increment(dz, y);
    before.projected = true;
    now = constraint_violation(t, y, w);
  }
  for (int it = 0; it < 2 && now.velocity > kConstraintTolerance * speed; ++it) {
    const JointSet& js = s_.joints();
    for (int j = 0; j < js.joint_count(); ++j)
      w.lambda_rhs.segment(js.equation_offset(j), w.joint_equations[j].phi.size()) =
          joint_rate(j, w);
    solve_joint_matrix(w);
    mobility_times_forces(w.lambda, w, dz);
    apply_velocity_increment(dz, y);
    before.projected = true;
    now = constraint_violation(t, y, w);
  }
  // the projection corrects drift, small by nature; a state it cannot bring back (a drive that
  // jumps within a step, a step far too long for the motion) is not a solution
  before.restored = now.position <= kConstraintRestored * size &&
                    now.velocity <= kConstraintRestored * std::max(speed, 1.0);
  before.left_position = now.position;
  before.left_velocity = now.velocity;
  return before;
}

void DynamicSystem::update_joint_references(double t, const double* y, DynamicWorkspace& w) {
  if (s_.joints().joint_count() == 0) return;
  evaluate_motion(t, y, w);
  s_.joints().update_references(w.poses);
  joint_reference_ = w.poses.joint_reference;
}

double DynamicSystem::kinetic_energy(const DynamicWorkspace& w) const {
  double k = 0.0;
  for (int n = 0; n < s_.node_count(); ++n)
    k += 0.5 * mass_[n] * w.velocity[n].squaredNorm() +
         0.5 * w.omega[n].dot(w.inertia[n] * w.omega[n]);
  return k;
}

model::Frame DynamicSystem::make_frame(double t, const double* y, DynamicWorkspace& w) const {
  const model::Model& m = s_.model();
  evaluate_motion(t, y, w);
  update_inertia(w);
  s_.internal_forces(w.poses, w.f_int, w.assembly);
  s_.applied_loads_at(w.poses, t, w.f_ext);
  add_joint_forces(t, w);
  // residual of the held components: inertia force minus the net applied force
  Vector r_full = Vector::Zero(6 * s_.node_count());
  for (int n = 0; n < s_.node_count(); ++n) {
    Vec3 a, omega_dot;
    node_accelerations(n, t, w, a, omega_dot);
    r_full.segment<3>(6 * n) = mass_[n] * a - w.f_ext.segment<3>(6 * n) + w.f_int.segment<3>(6 * n);
    r_full.segment<3>(6 * n + 3) = w.inertia[n] * omega_dot +
                                   w.omega[n].cross(w.inertia[n] * w.omega[n]) -
                                   w.f_ext.segment<3>(6 * n + 3) + w.f_int.segment<3>(6 * n + 3);
  }
  model::Frame frame = s_.make_frame(t, w.poses, r_full);
  for (int n = 0; n < s_.node_count(); ++n) {
    frame.nodes[n].velocity = w.velocity[n];
    frame.nodes[n].angular_velocity = w.omega[n];
  }
  frame.energy.kinetic = kinetic_energy(w);
  frame.energy.strain = s_.strain_energy(w.poses);
  frame.energy.external_work = y[work_index()];
  if (s_.joints().joint_count() > 0)
    frame.joints = s_.joints().results(w.poses, {&w.velocity, &w.omega}, t, true, w.lambda);
  (void)m;
  return frame;
}

double DynamicSystem::highest_frequency_estimate() const {
  // Each element as springs between lumped inertias, each stiffness paired with the inertia of
  // its own axis. A chain of equal masses m and springs k has its highest mode at 2 sqrt(k / m);
  // omega = sqrt(2 k (1/m_i + 1/m_j)) gives that for equal neighbours.
  const model::Model& m = s_.model();
  double omega_max = 0.0;
  auto pair = [&omega_max](double k, double inv_i, double inv_j) {
    if (k > 0.0 && inv_i + inv_j > 0.0)
      omega_max = std::max(omega_max, std::sqrt(2.0 * k * (inv_i + inv_j)));
  };
  auto inverse = [](double x) { return x > 0.0 ? 1.0 / x : 0.0; };
  for (int e = 0; e < s_.element_count(); ++e) {
    const model::Element& el = m.elements[e];
    const model::Section& sec = m.sections[el.section];
    const double l0 = el.length;
    const double mi = inverse(mass_[el.node_i]), mj = inverse(mass_[el.node_j]);
    pair(sec.EA / l0, mi, mj);                      // axial
    pair(std::max(sec.GA2, sec.GA3) / l0, mi, mj);  // shear
    // rotational inertia of each node about the element's section axes E1 E2 E3
    const auto& g = s_.geometry(e);
    const Mat3 ji = g.s_i.transpose() * inertia_constant_[el.node_i] * g.s_i;
    const Mat3 jj = g.s_j.transpose() * inertia_constant_[el.node_j] * g.s_j;
    pair(sec.GJ / l0, inverse(ji(0, 0)), inverse(jj(0, 0)));  // torsion
    // bending about E2 and E3, stiffened by the shear of the one-point element (GA l0 / 4)
    pair(sec.EI2 / l0 + sec.GA3 * l0 / 4.0, inverse(ji(1, 1)), inverse(jj(1, 1)));
    pair(sec.EI3 / l0 + sec.GA2 * l0 / 4.0, inverse(ji(2, 2)), inverse(jj(2, 2)));
  }
  return omega_max;
}

}  // namespace flexdyn::system
