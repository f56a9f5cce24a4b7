#include "flexdyn/system/structure.hpp"

#include <Eigen/Geometry>
#include <algorithm>

#include "flexdyn/rotations/parameters.hpp"
#include "flexdyn/rotations/so3.hpp"
#include "parallel.hpp"

namespace flexdyn::system {

namespace {

elements::NodePose pose(const Poses& p, int node) {
  return {p.x[node], p.r[node]};
}

elements::Kinematics element_kinematics(model::Kinematics k) {
  return k == model::Kinematics::kPaper ? elements::Kinematics::kPaper
                                        : elements::Kinematics::kRelative;
}

}  // namespace

Structure::Structure(const model::Model& model)
    : model_(model), kinematics_(element_kinematics(model.kinematics)), joints_(model) {
  geometry_.reserve(model.elements.size());
  stiffness_.reserve(model.elements.size());
  for (const auto& e : model.elements) {
    geometry_.push_back(elements::make_geometry(e, model.nodes[e.node_i], model.nodes[e.node_j]));
    stiffness_.push_back(elements::make_stiffness(model.sections[e.section]));
  }
  const std::vector<model::DofFlags> held = model::constrained_components(model);
  dof_.resize(model.nodes.size());
  for (std::size_t n = 0; n < model.nodes.size(); ++n) {
    bool any = false;
    for (int c = 0; c < 6; ++c) {
      dof_[n][c] = held[n][c] ? -1 : free_dofs_++;
      any = any || held[n][c];
    }
    if (any) held_nodes_.push_back(static_cast<int>(n));
  }
  // each node's elements in increasing order: the order of the serial sums (AssemblyBuffers)
  node_element_start_.assign(model.nodes.size() + 1, 0);
  for (const auto& e : model.elements) {
    ++node_element_start_[e.node_i + 1];
    ++node_element_start_[e.node_j + 1];
  }
  for (std::size_t n = 0; n < model.nodes.size(); ++n)
    node_element_start_[n + 1] += node_element_start_[n];
  node_elements_.resize(2 * model.elements.size());
  std::vector<int> next(node_element_start_.begin(), node_element_start_.end() - 1);
  for (int k = 0; k < element_count(); ++k) {
    node_elements_[next[model.elements[k].node_i]++] = {k, 0};
    node_elements_[next[model.elements[k].node_j]++] = {k, 1};
  }
  node_element_half_mass_.reserve(node_elements_.size());
  for (const NodeElement& ne : node_elements_) {
    const model::Element& e = model.elements[ne.element];
    node_element_half_mass_.push_back(0.5 * model.sections[e.section].rhoA * e.length);
  }
  // the weights at gravity factor 1, which every dynamic run uses
  node_weight_.resize(model.nodes.size());
  for (int n = 0; n < node_count(); ++n) node_weight_[n] = weight(n, model.gravity);
  build_pattern();
}

/// The pattern is the union of the 12x12 element blocks and the 6x6 node blocks on the free
/// dofs. It is built column by column, without triplets: the rows of a column of node n are the
/// free dofs of n and of the nodes that share an element with n, in increasing node order, which
/// is increasing dof order because dofs are numbered node by node. A value's slot is then the
/// column start, plus the offset of the row node's block in that column, plus the rank of the
/// row component among the free components of its node.
void Structure::build_pattern() {
  const int nodes = node_count();
  struct Neighbour {
    int node;
    int row_offset;  // position of this node's rows within a column of the owning node
  };
  std::vector<std::vector<Neighbour>> adjacent(nodes);  // sorted by node, self included
  for (int n = 0; n < nodes; ++n) adjacent[n].push_back({n, 0});
  for (const auto& e : model_.elements) {
    adjacent[e.node_i].push_back({e.node_j, 0});
    adjacent[e.node_j].push_back({e.node_i, 0});
  }
  for (const auto& j : model_.joints)
    if (j.node_a != model::kGround && j.node_b != model::kGround) {
      adjacent[j.node_a].push_back({j.node_b, 0});
      adjacent[j.node_b].push_back({j.node_a, 0});
    }
  std::vector<std::array<int, 6>> rank(nodes);  // index among the node's free components
  std::vector<int> free_count(nodes, 0);
  for (int n = 0; n < nodes; ++n)
    for (int c = 0; c < 6; ++c) rank[n][c] = dof_[n][c] >= 0 ? free_count[n]++ : -1;
  std::vector<int> column_size(nodes, 0);
  for (int n = 0; n < nodes; ++n) {
    auto& adj = adjacent[n];
    std::sort(adj.begin(), adj.end(),
              [](const Neighbour& a, const Neighbour& b) { return a.node < b.node; });
    adj.erase(std::unique(adj.begin(), adj.end(),
                          [](const Neighbour& a, const Neighbour& b) { return a.node == b.node; }),
              adj.end());
    for (auto& m : adj) {
      m.row_offset = column_size[n];
      column_size[n] += free_count[m.node];
    }
  }
  // the compressed arrays are filled in place: outer (column starts), inner (rows), zero values
  pattern_.resize(free_dofs_, free_dofs_);
  int* outer = pattern_.outerIndexPtr();
  outer[0] = 0;
  for (int n = 0; n < nodes; ++n)
    for (int c = 0; c < 6; ++c)
      if (dof_[n][c] >= 0) outer[dof_[n][c] + 1] = outer[dof_[n][c]] + column_size[n];
  pattern_.resizeNonZeros(outer[free_dofs_]);
  int* inner = pattern_.innerIndexPtr();
  std::fill(pattern_.valuePtr(), pattern_.valuePtr() + pattern_.nonZeros(), 0.0);
  for (int n = 0; n < nodes; ++n)
    for (int c = 0; c < 6; ++c) {
      if (dof_[n][c] < 0) continue;
      int pos = outer[dof_[n][c]];
      for (const auto& m : adjacent[n])
        for (int r = 0; r < 6; ++r)
          if (dof_[m.node][r] >= 0) inner[pos++] = dof_[m.node][r];
    }

  const auto row_offset = [&](int column_node, int row_node) {
    const auto& adj = adjacent[column_node];
    const auto it = std::lower_bound(adj.begin(), adj.end(), row_node,
                                     [](const Neighbour& a, int node) { return a.node < node; });
    return it->row_offset;
  };
  // slot of (row: node a component ca) in the column of (node b component cb), -1 if held
  const auto slot = [&](int a, int ca, int b, int cb, int offset) {
    return (dof_[a][ca] >= 0 && dof_[b][cb] >= 0) ? outer[dof_[b][cb]] + offset + rank[a][ca] : -1;
  };
  element_slots_.resize(model_.elements.size());
  for (std::size_t k = 0; k < model_.elements.size(); ++k) {
    const std::array<int, 2> ends = {model_.elements[k].node_i, model_.elements[k].node_j};
    for (int ea = 0; ea < 2; ++ea)
      for (int eb = 0; eb < 2; ++eb) {
        const int offset = row_offset(ends[eb], ends[ea]);
        for (int ca = 0; ca < 6; ++ca)
          for (int cb = 0; cb < 6; ++cb)
            element_slots_[k][(6 * ea + ca) * 12 + 6 * eb + cb] =
                slot(ends[ea], ca, ends[eb], cb, offset);
      }
  }
  joint_slots_.resize(model_.joints.size());
  for (std::size_t k = 0; k < model_.joints.size(); ++k) {
    const std::array<int, 2> ends = {model_.joints[k].node_a, model_.joints[k].node_b};
    for (int ea = 0; ea < 2; ++ea)
      for (int eb = 0; eb < 2; ++eb) {
        const bool ground = ends[ea] == model::kGround || ends[eb] == model::kGround;
        const int offset = ground ? 0 : row_offset(ends[eb], ends[ea]);
        for (int ca = 0; ca < 6; ++ca)
          for (int cb = 0; cb < 6; ++cb)
            joint_slots_[k][(6 * ea + ca) * 12 + 6 * eb + cb] =
                ground ? -1 : slot(ends[ea], ca, ends[eb], cb, offset);
      }
  }
  node_slots_.resize(model_.nodes.size());
  for (int n = 0; n < nodes; ++n) {
    const int offset = row_offset(n, n);
    for (int a = 0; a < 6; ++a)
      for (int b = 0; b < 6; ++b) node_slots_[n][a * 6 + b] = slot(n, a, n, b, offset);
  }
}

Poses Structure::initial_poses() const {
  Poses p;
  p.x.reserve(model_.nodes.size());
  p.r.reserve(model_.nodes.size());
  for (const auto& n : model_.nodes) {
    p.x.push_back(n.position);
    p.r.push_back(n.orientation);
  }
  p.multipliers = Vector::Zero(joints_.equation_count());
  p.joint_reference.assign(model_.joints.size(), 0.0);
  return p;
}

void Structure::internal_forces(const Poses& poses, Vector& f_full) const {
  AssemblyBuffers buffers;
  internal_forces(poses, f_full, buffers);
}

void Structure::internal_forces(const Poses& poses, Vector& f_full,
                                AssemblyBuffers& buffers) const {
  compute_element_forces(poses, buffers);
  f_full.resize(6 * node_count());
  add_element_forces(buffers, f_full, /*zero_first=*/true);
}

void Structure::compute_element_forces(const Poses& poses, AssemblyBuffers& buffers) const {
  buffers.forces.resize(model_.elements.size());
  parallel::for_each(element_count(), parallel::kElementForces, [&](int k) {
    const auto& e = model_.elements[k];
    elements::internal_forces(kinematics_, geometry_[k], stiffness_[k], pose(poses, e.node_i),
                              pose(poses, e.node_j), buffers.forces[k]);
  });
}

void Structure::add_element_forces(const AssemblyBuffers& buffers, Vector& f_full,
                                   bool zero_first) const {
  parallel::for_each(node_count(), parallel::kNodes, [&](int n) {
    // zeros here rather than before the loop: each thread writes the nodes it sums, and no
    // core's cache lines go to another's (parallel.cpp)
    if (zero_first) f_full.segment<6>(6 * n).setZero();
    for (const NodeElement& ne : elements_of(n))
      f_full.segment<6>(6 * n) += buffers.forces[ne.element].segment<6>(6 * ne.end);
  });
}

double Structure::strain_energy(const Poses& poses) const {
  double u = 0.0;
  for (int k = 0; k < element_count(); ++k) {
    const auto& e = model_.elements[k];
    u += elements::strain_energy(kinematics_, geometry_[k], stiffness_[k], pose(poses, e.node_i),
                                 pose(poses, e.node_j));
  }
  return u + joints_.spring_energy(poses);
}

Vec3 Structure::weight(int n, const Vec3& g) const {
  Vec3 w = Vec3::Zero();
  w += model_.nodes[n].mass * g;
  for (int a = node_element_start_[n]; a < node_element_start_[n + 1]; ++a)
    w += node_element_half_mass_[a] * g;
  return w;
}

template <class LoadScale>
void Structure::assemble_loads(const Poses& poses, double gravity_factor, const LoadScale& scale,
                               Vector& f_full) const {
  f_full.resize(6 * node_count());
  const bool gravity = gravity_factor != 0.0 && model_.gravity != Vec3::Zero();
  // lumped masses: node masses plus half of each element's rhoA l0 (paper eq 62)
  // node by node, its elements in increasing order: the sums of a loop over the elements; the
  // zeros in the same loop, so that each thread writes the nodes it sums (parallel.cpp)
  const Vec3 g = gravity_factor * model_.gravity;
  const bool full_gravity = gravity_factor == 1.0;  // every dynamic run: the sums made once
  parallel::for_each(node_count(), parallel::kNodes, [&](int n) {
    f_full.segment<3>(6 * n + 3).setZero();
    if (!gravity)
      f_full.segment<3>(6 * n).setZero();
    else
      f_full.segment<3>(6 * n) = full_gravity ? node_weight_[n] : weight(n, g);
  });
  for (const auto& load : model_.loads) {
    const double factor = scale(load);
    const Mat3& r = poses.r[load.node];
    if (load.frame == model::LoadFrame::kNode) {  // follower: components in b1 b2 b3
      f_full.segment<3>(6 * load.node) += factor * (r * load.force);
      f_full.segment<3>(6 * load.node + 3) += factor * load.moment;
    } else {  // fixed global directions; moments are taken into node axes (eq 29)
      f_full.segment<3>(6 * load.node) += factor * load.force;
      f_full.segment<3>(6 * load.node + 3) += factor * (r.transpose() * load.moment);
    }
  }
}

void Structure::applied_loads(const Poses& poses, double factor, Vector& f_full) const {
  assemble_loads(
      poses, factor, [factor](const model::Load&) { return factor; }, f_full);
}

void Structure::applied_loads_at(const Poses& poses, double t, Vector& f_full) const {
  assemble_loads(
      poses, 1.0, [t](const model::Load& load) { return load.scale(t); }, f_full);
}

void Structure::residual(const Poses& poses, double factor, Vector& r_free, Vector* r_full) const {
  Vector f_int, f_ext;
  internal_forces(poses, f_int);
  applied_loads(poses, factor, f_ext);
  f_int -= f_ext;
  add_joint_forces(poses, factor, f_int);
  r_free.resize(free_dofs_);
  for (int n = 0; n < node_count(); ++n)
    for (int c = 0; c < 6; ++c)
      if (dof_[n][c] >= 0) r_free(dof_[n][c]) = f_int(6 * n + c);
  if (r_full != nullptr) *r_full = std::move(f_int);
}

void Structure::residual_and_tangent(const Poses& poses, double factor, Vector& r_free,
                                     SparseMatrix& k, double& force_scale, Vector* r_full) const {
  if (k.rows() != free_dofs_ || k.nonZeros() != pattern_.nonZeros()) k = pattern_;
  double* values = k.valuePtr();
  std::fill(values, values + k.nonZeros(), 0.0);
  Vector f;
  applied_loads(poses, factor, f);
  f = -f;
  AssemblyBuffers buffers;
  force_scale = std::sqrt(add_element_tangents(poses, values, &f, buffers));
  add_joint_forces(poses, factor, f);
  add_joint_tangents(poses, factor, values);
  r_free.resize(free_dofs_);
  for (int n = 0; n < node_count(); ++n)
    for (int c = 0; c < 6; ++c)
      if (dof_[n][c] >= 0) r_free(dof_[n][c]) = f(6 * n + c);
  if (r_full != nullptr) *r_full = std::move(f);
  add_load_tangents(
      poses, [factor](const model::Load&) { return factor; }, values);
}

template <class LoadScale>
void Structure::add_load_tangents(const Poses& poses, const LoadScale& scale,
                                  double* values) const {
  // Load tangents (of -f_ext): a follower force R F_b changes by -R [F_b x] dtheta; a fixed
  // global moment in node axes R^T M changes by [m_b x] dtheta.
  for (const auto& load : model_.loads) {
    const double factor = scale(load);
    Eigen::Matrix<double, 6, 6> kn = Eigen::Matrix<double, 6, 6>::Zero();
    const Mat3& r = poses.r[load.node];
    if (load.frame == model::LoadFrame::kNode) {
      kn.block<3, 3>(0, 3) = factor * r * rotations::skew<double>(load.force);
    } else {
      kn.block<3, 3>(3, 3) = -factor * rotations::skew<double>(Vec3(r.transpose() * load.moment));
    }
    const auto& slots = node_slots_[load.node];
    for (int a = 0; a < 36; ++a)
      if (slots[a] >= 0) values[slots[a]] += kn(a / 6, a % 6);
  }
}

double Structure::add_element_tangents(const Poses& poses, double* values, Vector* f,
                                       AssemblyBuffers& buffers) const {
  buffers.forces.resize(model_.elements.size());
  buffers.tangents.resize(model_.elements.size());
  parallel::for_each(element_count(), parallel::kElementTangents, [&](int e) {
    const auto& el = model_.elements[e];
    elements::internal_forces_and_tangent(kinematics_, geometry_[e], stiffness_[e],
                                          pose(poses, el.node_i), pose(poses, el.node_j),
                                          buffers.forces[e], buffers.tangents[e]);
  });
  if (f != nullptr) add_element_forces(buffers, *f, /*zero_first=*/false);
  add_tangent_blocks(buffers, values);
  double scale2 = 0.0;  // in element order, as the serial sums
  for (const elements::Vec12& fe : buffers.forces) scale2 += fe.squaredNorm();
  return scale2;
}

void Structure::add_tangent_blocks(const AssemblyBuffers& buffers, double* values) const {
  // The columns of node n hold the blocks of n's elements only (those of its end, eb), so nodes
  // write disjoint values, and each value gets its elements' terms in increasing element order.
  parallel::for_each(node_count(), parallel::kElementTangents, [&](int n) {
    for (const NodeElement& ne : elements_of(n)) {
      const auto& slots = element_slots_[ne.element];
      const elements::Mat12& ke = buffers.tangents[ne.element];
      for (int row = 0; row < 12; ++row)
        for (int col = 6 * ne.end; col < 6 * ne.end + 6; ++col)
          if (const int slot = slots[row * 12 + col]; slot >= 0) values[slot] += ke(row, col);
    }
  });
}

void Structure::add_joint_forces(const Poses& poses, double factor, Vector& f_full) const {
  if (joints_.joint_count() == 0) return;
  joints_.add_spring_forces(poses, {}, f_full);
  if (poses.multipliers.size() == joints_.equation_count()) {
    Vector g = Vector::Zero(f_full.size());
    joints_.add_constraint_forces(poses, factor, poses.multipliers, g);
    f_full -= g;
  }
}

void Structure::add_joint_tangents(const Poses& poses, double factor, double* values) const {
  for (int j = 0; j < joints_.joint_count(); ++j) {
    const joints::Mat12 t = joints_.static_tangent(j, poses, factor, poses.multipliers);
    const auto& slots = joint_slots_[j];
    for (int a = 0; a < 144; ++a)
      if (slots[a] >= 0) values[slots[a]] += t(a / 12, a % 12);
  }
}

void Structure::constraints(const Poses& poses, double factor, Vector& phi, SparseMatrix& g) const {
  const int m = joints_.equation_count();
  phi.resize(m);
  std::vector<Eigen::Triplet<double>> triplets;
  joints::Equations eq;
  for (int j = 0; j < joints_.joint_count(); ++j) {
    joints::Side a, b;
    joints_.sides(j, poses, {}, a, b);
    joints_.kernel(j).evaluate(a, b, joints_.drive(j, factor, false), false, eq);
    const int row0 = joints_.equation_offset(j);
    phi.segment(row0, eq.phi.size()) = eq.phi;
    for (int side = 0; side < 2; ++side) {
      const int n = joints_.node(j, side);
      if (n == model::kGround) continue;
      for (int c = 0; c < 6; ++c) {
        const int d = dof_[n][c];
        if (d < 0) continue;
        for (int i = 0; i < eq.phi.size(); ++i)
          if (eq.jacobian(i, 6 * side + c) != 0.0)
            triplets.emplace_back(row0 + i, d, eq.jacobian(i, 6 * side + c));
      }
    }
  }
  g.resize(m, free_dofs_);
  g.setFromTriplets(triplets.begin(), triplets.end());
}

void Structure::tangent_at(const Poses& poses, double t, SparseMatrix& k) const {
  AssemblyBuffers buffers;
  tangent_at(poses, t, k, buffers);
}

void Structure::tangent_at(const Poses& poses, double t, SparseMatrix& k,
                           AssemblyBuffers& buffers) const {
  if (k.rows() != free_dofs_ || k.nonZeros() != pattern_.nonZeros()) k = pattern_;
  double* values = k.valuePtr();
  std::fill(values, values + k.nonZeros(), 0.0);
  add_element_tangents(poses, values, nullptr, buffers);
  add_load_tangents(
      poses, [t](const model::Load& load) { return load.scale(t); }, values);
}

bool Structure::geometric_stiffness(const Poses& poses,
                                    const std::vector<elements::BeamSection>& resultants,
                                    SparseMatrix& k) const {
  if (k.rows() != free_dofs_ || k.nonZeros() != pattern_.nonZeros()) k = pattern_;
  double* values = k.valuePtr();
  std::fill(values, values + k.nonZeros(), 0.0);
  elements::Mat12 ke;
  for (int e = 0; e < element_count(); ++e) {
    const auto& el = model_.elements[e];
    if (!elements::geometric_stiffness(kinematics_, geometry_[e], resultants[e],
                                       pose(poses, el.node_i), pose(poses, el.node_j), ke))
      return false;
    const auto& slots = element_slots_[e];
    for (int a = 0; a < 144; ++a)
      if (slots[a] >= 0) values[slots[a]] += ke(a / 12, a % 12);
  }
  return true;
}

void Structure::apply_increment(Poses& poses, const Vector& delta, double alpha) const {
  for (int n = 0; n < node_count(); ++n) {
    Vec3 dtheta = Vec3::Zero();
    for (int c = 0; c < 3; ++c) {
      if (dof_[n][c] >= 0) poses.x[n](c) += alpha * delta(dof_[n][c]);
      if (dof_[n][3 + c] >= 0) dtheta(c) = alpha * delta(dof_[n][3 + c]);
    }
    if (dtheta != Vec3::Zero()) poses.r[n] = poses.r[n] * rotations::exp_so3<double>(dtheta);
  }
}

std::vector<model::Reaction> Structure::reactions(const Poses& poses, const Vector& r_full) const {
  std::vector<model::Reaction> out;
  out.reserve(held_nodes_.size());
  for (int n : held_nodes_) {
    model::Reaction rx;
    rx.node = n;
    Vec3 m_b = Vec3::Zero();
    for (int c = 0; c < 3; ++c) {
      if (dof_[n][c] < 0) rx.force(c) = r_full(6 * n + c);
      if (dof_[n][3 + c] < 0) m_b(c) = r_full(6 * n + 3 + c);
    }
    rx.moment = poses.r[n] * m_b;
    out.push_back(rx);
  }
  return out;
}

std::string Structure::kinematics_limit_violation(const Poses& poses) const {
  if (kinematics_ != elements::Kinematics::kPaper) return {};
  // cos(theta) = (tr(R0^T R) - 1) / 2
  const double cos_max = std::cos(kPaperKinematicsMaxAngle);
  for (int n = 0; n < node_count(); ++n) {
    const double c = 0.5 * ((model_.nodes[n].orientation.transpose() * poses.r[n]).trace() - 1.0);
    if (c < cos_max)
      return "node '" + model_.nodes[n].id + "' turned by " +
             std::to_string(static_cast<int>(std::acos(std::max(-1.0, c)) * 180.0 / M_PI)) +
             " degrees from its initial orientation: the paper's kinematics (total Rodrigues "
             "vectors) is limited to 170 degrees; use kinematics: relative";
  }
  return {};
}

model::Frame Structure::make_frame(double time, const Poses& poses, const Vector& r_full) const {
  model::Frame frame;
  frame.time = time;
  frame.nodes.resize(model_.nodes.size());
  for (int n = 0; n < node_count(); ++n) {
    auto& out = frame.nodes[n];
    out.position = poses.x[n];
    out.displacement = poses.x[n] - model_.nodes[n].position;
    out.q = rotations::to_q0123(rotations::euler_from_rotation(poses.r[n]));
  }
  frame.elements.resize(model_.elements.size());
  parallel::for_each(element_count(), parallel::kElementForces, [&](int k) {
    const auto& e = model_.elements[k];
    const elements::BeamSection s = elements::section_state(
        kinematics_, geometry_[k], stiffness_[k], pose(poses, e.node_i), pose(poses, e.node_j));
    frame.elements[k] = {s.gamma, s.kappa, s.force, s.moment};
  });
  frame.reactions = reactions(poses, r_full);
  frame.joints = joints_.results(poses, {}, time, false, poses.multipliers);
  return frame;
}

}  // namespace flexdyn::system
