#pragma once
// Joints built in code for tests of the layers below the reader.

#include <optional>
#include <string>

#include "flexdyn/model/model.hpp"
#include "support/model_builders.hpp"

namespace flexdyn::testing {

/// A joint of `type` between nodes a and b (model::kGround for the ground) at `at`; `axis` sets
/// the frame of a revolute, prismatic or cylindrical joint (model::joint_frame_from_axis).
inline model::Joint make_joint(std::string id, model::JointType type, int a, int b,
                               const model::Vec3& at,
                               const model::Vec3& axis = model::Vec3::UnitZ()) {
  model::Joint j;
  j.id = std::move(id);
  j.type = type;
  j.node_a = a;
  j.node_b = b;
  j.at = at;
  if (type == model::JointType::kRevolute || type == model::JointType::kPrismatic ||
      type == model::JointType::kCylindrical)
    j.frame = model::joint_frame_from_axis(axis);
  return j;
}

/// A free beam for dynamics with joints: four elements along x over 1 m, no support, gravity
/// along -y, mass and rotary inertia on every section.
inline model::Model free_dynamic_beam() {
  model::Model m = straight_cantilever(4, 1.0, section_of(1e4, 5e3, 40, 60));
  m.supports.clear();
  m.analysis.type = model::AnalysisType::kDynamic;
  m.gravity = model::Vec3(0, -9.81, 0);
  auto& sec = m.sections[0];
  sec.rhoA = 1.5;
  sec.rhoJ = 0.02;
  sec.rhoI2 = sec.rhoI3 = 0.01;
  return m;
}

inline model::JointSpring joint_spring(double stiffness, double damping = 0.0, double rest = 0.0) {
  model::JointSpring s;
  s.stiffness = stiffness;
  s.damping = damping;
  s.rest = rest;
  return s;
}

}  // namespace flexdyn::testing
