#include "flexdyn/system/joint_set.hpp"

#include "flexdyn/system/structure.hpp"

namespace flexdyn::system {

namespace {

const model::Node* node_or_ground(const model::Model& m, int n) {
  return n == model::kGround ? nullptr : &m.nodes[n];
}

/// Side of node n (the ground: x = 0, R = I, at rest).
joints::Side side_of(int n, const Poses& poses, const NodeRates& rates) {
  joints::Side s;
  if (n == model::kGround) return s;
  s.x = poses.x[n];
  s.r = poses.r[n];
  if (rates.v) s.v = (*rates.v)[n];
  if (rates.w) s.w = (*rates.w)[n];
  return s;
}

/// Adds a 12-vector over the two sides of a joint to a full nodal vector.
void scatter(const joints::Vec12& f, int a, int b, Vector& f_full) {
  if (a != model::kGround) f_full.segment<6>(6 * a) += f.head<6>();
  if (b != model::kGround) f_full.segment<6>(6 * b) += f.tail<6>();
}

}  // namespace

JointSet::JointSet(const model::Model& model) : model_(model) {
  kernels_.reserve(model.joints.size());
  for (const model::Joint& j : model.joints) {
    kernels_.emplace_back(j, node_or_ground(model, j.node_a), node_or_ground(model, j.node_b));
    offset_.push_back(equations_);
    equations_ += kernels_.back().equations();
  }
}

int JointSet::node(int j, int side) const {
  return side == 0 ? model_.joints[j].node_a : model_.joints[j].node_b;
}

void JointSet::sides(int j, const Poses& poses, const NodeRates& rates, joints::Side& a,
                     joints::Side& b) const {
  a = side_of(node(j, 0), poses, rates);
  b = side_of(node(j, 1), poses, rates);
}

joints::Drive JointSet::drive(int j, double arg, bool motion) const {
  joints::Drive d;
  const auto& f = model_.joints[j].drive;
  if (!f) return d;
  d.g = (*f)(arg);
  if (motion) {
    d.g_dot = f->derivative(arg);
    d.g_ddot = f->second_derivative(arg);
  }
  return d;
}

joints::Coordinate JointSet::coordinate(int j, const Poses& poses, const NodeRates& rates,
                                        bool second) const {
  joints::Side a, b;
  sides(j, poses, rates, a, b);
  return kernels_[j].coordinate(a, b, reference(j, poses), second);
}

double JointSet::reference(int j, const Poses& poses) const {
  return static_cast<std::size_t>(j) < poses.joint_reference.size() ? poses.joint_reference[j]
                                                                    : 0.0;
}

joints::Vec12 JointSet::spring_damper_force(int j, const joints::Side& a, const joints::Side& b,
                                            double reference) const {
  const auto& spring = model_.joints[j].spring;
  if (!spring) return joints::Vec12::Zero();
  const joints::Coordinate c = kernels_[j].coordinate(a, b, reference, false);
  return -(spring->stiffness * (c.q - spring->rest) + spring->damping * c.q_dot) * c.gradient;
}

double JointSet::add_spring_forces(const Poses& poses, const NodeRates& rates,
                                   Vector& f_full) const {
  double energy = 0.0;
  for (int j = 0; j < joint_count(); ++j) {
    const auto& spring = model_.joints[j].spring;
    if (!spring) continue;
    const joints::Coordinate c = coordinate(j, poses, rates, false);
    const double stretch = c.q - spring->rest;
    const double force = spring->stiffness * stretch + (rates.v ? spring->damping * c.q_dot : 0.0);
    scatter(force * c.gradient, node(j, 0), node(j, 1), f_full);
    energy += 0.5 * spring->stiffness * stretch * stretch;
  }
  return energy;
}

double JointSet::spring_energy(const Poses& poses) const {
  double energy = 0.0;
  for (int j = 0; j < joint_count(); ++j) {
    const auto& spring = model_.joints[j].spring;
    if (!spring || spring->stiffness == 0.0) continue;
    const double stretch = coordinate(j, poses, {}, false).q - spring->rest;
    energy += 0.5 * spring->stiffness * stretch * stretch;
  }
  return energy;
}

double JointSet::damper_power(const Poses& poses, const NodeRates& rates) const {
  double power = 0.0;
  for (int j = 0; j < joint_count(); ++j) {
    const auto& spring = model_.joints[j].spring;
    if (!spring || spring->damping == 0.0) continue;
    const double q_dot = coordinate(j, poses, rates, false).q_dot;
    power -= spring->damping * q_dot * q_dot;
  }
  return power;
}

void JointSet::add_constraint_forces(const Poses& poses, double arg, const Vector& lambda,
                                     Vector& f_full) const {
  if (lambda.size() != equations_) return;
  joints::Equations eq;
  for (int j = 0; j < joint_count(); ++j) {
    joints::Side a, b;
    sides(j, poses, {}, a, b);
    kernels_[j].evaluate(a, b, drive(j, arg, false), false, eq);
    const joints::Vec12 f =
        eq.jacobian.transpose() * lambda.segment(offset_[j], kernels_[j].equations());
    scatter(f, node(j, 0), node(j, 1), f_full);
  }
}

joints::Mat12 JointSet::static_tangent(int j, const Poses& poses, double factor,
                                       const Vector& lambda) const {
  joints::Mat12 t = joints::Mat12::Zero();
  joints::Side a, b;
  sides(j, poses, {}, a, b);
  if (lambda.size() == equations_) {
    const joints::Values l = lambda.segment(offset_[j], kernels_[j].equations());
    t -= kernels_[j].multiplier_tangent(a, b, drive(j, factor, false), l);
  }
  if (const auto& spring = model_.joints[j].spring; spring && spring->stiffness != 0.0) {
    const joints::Coordinate c = coordinate(j, poses, {}, true);
    t +=
        spring->stiffness * (c.gradient * c.gradient.transpose() + (c.q - spring->rest) * c.second);
  }
  return t;
}

joints::Vec12 JointSet::joint_force(int j, const Poses& poses, const NodeRates& rates, double arg,
                                    bool motion, const Vector& lambda) const {
  joints::Vec12 f = joints::Vec12::Zero();
  joints::Side a, b;
  sides(j, poses, rates, a, b);
  if (lambda.size() == equations_) {
    joints::Equations eq;
    kernels_[j].evaluate(a, b, drive(j, arg, motion), false, eq);
    f += eq.jacobian.transpose() * lambda.segment(offset_[j], kernels_[j].equations());
  }
  // without rates the sides are at rest: q' = 0, no damping
  return f + spring_damper_force(j, a, b, reference(j, poses));
}

std::vector<model::JointResult> JointSet::results(const Poses& poses, const NodeRates& rates,
                                                  double arg, bool motion,
                                                  const Vector& lambda) const {
  std::vector<model::JointResult> out(kernels_.size());
  for (int j = 0; j < joint_count(); ++j) {
    const joints::Vec12 f = joint_force(j, poses, rates, arg, motion, lambda);
    joints::Side a, b;
    sides(j, poses, rates, a, b);
    model::JointResult& r = out[j];
    r.force = f.head<3>();
    // the moment about the node (node axes) taken to the joint point, global
    const Eigen::Vector3d arm = kernels_[j].point_a(a) - a.x;
    r.moment = a.r * f.segment<3>(3) - arm.cross(r.force);
    if (kernels_[j].has_coordinate()) {
      const joints::Coordinate c = coordinate(j, poses, rates, false);
      r.q = c.q;
      r.q_dot = c.q_dot;
    }
  }
  return out;
}

void JointSet::update_references(Poses& poses) const {
  poses.joint_reference.resize(kernels_.size(), 0.0);
  for (int j = 0; j < joint_count(); ++j)
    if (kernels_[j].angular_coordinate())
      poses.joint_reference[j] = coordinate(j, poses, {}, false).q;
}

}  // namespace flexdyn::system
