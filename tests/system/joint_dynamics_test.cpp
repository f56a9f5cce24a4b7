// Dynamics with joints at the level of the first-order system: the accelerations of the
// right-hand side satisfy the acceleration-level joint equations, the right-hand side allocates
// nothing, the projection lands on the constraints, and redundant joint equations are refused.

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "flexdyn/system/dynamics.hpp"
#include "support/allocation_count.hpp"  // counted by allocation_counter.hpp in dynamics_test.cpp
#include "support/joint_builders.hpp"
#include "support/model_builders.hpp"

namespace flexdyn::system {
namespace {

using model::JointType;

/// A flexible beam hanging from a spherical joint and carrying a rigid body on a universal
/// joint and a revolute spring hinge in between: several joint types, moving.
model::Model jointed_chain() {
  model::Model m = testing::free_dynamic_beam();
  model::Node body;
  body.id = "body";
  body.position = Vec3(1.2, 0.1, 0);
  body.mass = 0.8;
  body.inertia = Vec3(0.01, 0.02, 0.015);
  body.velocity = Vec3(0, 0.3, 0.2);
  m.nodes.push_back(body);
  m.nodes[2].angular_velocity = Vec3(0.5, -0.2, 1.0);
  m.joints.push_back(
      testing::make_joint("root", JointType::kSpherical, 0, model::kGround, Vec3::Zero()));
  model::Joint hinge =
      testing::make_joint("hinge", JointType::kRevolute, 5, 4, Vec3(1.1, 0, 0), Vec3(0, 1, 1));
  hinge.spring = testing::joint_spring(3.0, 0.2, 0.1);
  m.joints.push_back(hinge);
  model::Joint cross =
      testing::make_joint("cross", JointType::kUniversal, 2, model::kGround, Vec3(0.5, 0, 0));
  m.joints.push_back(cross);
  return m;
}

/// The motion's generalized velocity and acceleration of the nodes of a joint (12 entries).
Eigen::Matrix<double, 12, 1> joint_vector(const JointSet& js, int j, const std::vector<Vec3>& lin,
                                          const std::vector<Vec3>& ang) {
  Eigen::Matrix<double, 12, 1> z = Eigen::Matrix<double, 12, 1>::Zero();
  for (int side = 0; side < 2; ++side) {
    const int n = js.node(j, side);
    if (n == model::kGround) continue;
    z.segment<3>(6 * side) = lin[n];
    z.segment<3>(6 * side + 3) = ang[n];
  }
  return z;
}

/// The jointed chain's first-order system at its initial state.
struct ChainSystem {
  model::Model m = jointed_chain();
  Structure s{m};
  DynamicSystem sys{s, model::RotationParameters::kRodrigues, model::InertiaModel::kConserving};
  DynamicWorkspace w = sys.make_workspace();
  Vector y, ydot = Vector(sys.state_size());
  ChainSystem() { sys.initial_state(y); }
};

TEST(JointDynamics, AccelerationsSatisfyTheAccelerationLevelEquations) {
  ChainSystem c;
  const model::Model& m = c.m;
  const Structure& s = c.s;
  const DynamicSystem& sys = c.sys;
  DynamicWorkspace& w = c.w;
  Vector& y = c.y;
  Vector& ydot = c.ydot;
  sys.project(0.0, y.data(), w);
  sys.rhs(0.0, y.data(), ydot.data(), w);
  std::vector<Vec3> a(m.nodes.size()), omega_dot(m.nodes.size());
  for (std::size_t n = 0; n < m.nodes.size(); ++n) {
    a[n] = ydot.segment<3>(sys.node_offset(static_cast<int>(n)) + 3);
    omega_dot[n] = ydot.segment<3>(sys.node_offset(static_cast<int>(n)) + 6);
  }
  const JointSet& js = s.joints();
  for (int j = 0; j < js.joint_count(); ++j) {
    const joints::Equations& eq = w.joint_equations[j];
    const joints::Values residual = eq.jacobian * joint_vector(js, j, a, omega_dot) - eq.gamma;
    EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-10) << m.joints[j].id;
  }
  // a joint does work only through its spring and damper: the multipliers' power is zero
  double power = 0.0;
  for (std::size_t n = 0; n < m.nodes.size(); ++n)
    power += w.f_con.segment<3>(6 * n).dot(w.velocity[n]) +
             w.f_con.segment<3>(6 * n + 3).dot(w.omega[n]);
  EXPECT_LT(std::abs(power), 1e-12);
}

TEST(JointDynamics, RightHandSideWithJointsAllocatesNothing) {
  ChainSystem c;
  const DynamicSystem& sys = c.sys;
  DynamicWorkspace& w = c.w;
  Vector& y = c.y;
  Vector& ydot = c.ydot;
  sys.rhs(0.0, y.data(), ydot.data(), w);  // warm-up: the multipliers' pattern is analysed
  const long before = testing::g_new_calls.load();
  for (int k = 0; k < 10; ++k) sys.rhs(0.01 * k, y.data(), ydot.data(), w);
  EXPECT_EQ(testing::g_new_calls.load() - before, 0);
  EXPECT_TRUE(ydot.allFinite());
}

TEST(JointDynamics, ProjectionLandsOnTheConstraints) {
  const model::Model m = jointed_chain();
  const Structure s(m);
  for (auto kind : {model::RotationParameters::kRodrigues, model::RotationParameters::kEuler}) {
    const DynamicSystem sys(s, kind, model::InertiaModel::kConserving);
    DynamicWorkspace w = sys.make_workspace();
    Vector y;
    sys.initial_state(y);
    // a state off the constraints: displaced and turned nodes, velocities the joints forbid
    for (int n = 0; n < static_cast<int>(m.nodes.size()); ++n) {
      double* b = y.data() + sys.node_offset(n);
      for (int c = 0; c < 3; ++c) {
        b[c] += 1e-3 * std::sin(3.0 * n + c);
        b[3 + c] += 0.05 * std::cos(2.0 * n + c);
        b[9 + c] += 2e-3 * std::cos(1.0 * n + 2 * c);
      }
    }
    const auto before = sys.constraint_violation(0.0, y.data(), w);
    EXPECT_GT(before.position, 1e-5);
    EXPECT_GT(before.velocity, 1e-3);
    const auto reported = sys.project(0.0, y.data(), w);
    EXPECT_TRUE(reported.projected);
    EXPECT_DOUBLE_EQ(reported.position, before.position);
    const auto after = sys.constraint_violation(0.0, y.data(), w);
    EXPECT_LT(after.position, 1e-14);
    EXPECT_LT(after.velocity, 1e-13);
    EXPECT_FALSE(sys.project(0.0, y.data(), w).projected);  // on them now: nothing to do
  }
}

TEST(JointDynamics, RedundantJointEquationsAreRefusedNamingTheJoints) {
  // a rigid planar parallelogram of three bodies and four revolute joints with parallel axes:
  // 20 equations on 18 unknowns that leave one motion, so three of them are dependent
  model::Model m;
  m.analysis.type = model::AnalysisType::kDynamic;
  const Vec3 where[3] = {Vec3(0, 0.5, 0), Vec3(0.5, 1, 0), Vec3(1, 0.5, 0)};
  for (int k = 0; k < 3; ++k) {
    model::Node n;
    n.id = "link" + std::to_string(k);
    n.position = where[k];
    n.mass = 1.0;
    n.inertia = Vec3(0.1, 0.1, 0.1);
    m.nodes.push_back(n);
  }
  m.joints.push_back(
      testing::make_joint("a", JointType::kRevolute, 0, model::kGround, Vec3::Zero()));
  m.joints.push_back(testing::make_joint("b", JointType::kRevolute, 0, 1, Vec3(0, 1, 0)));
  m.joints.push_back(testing::make_joint("c", JointType::kRevolute, 1, 2, Vec3(1, 1, 0)));
  m.joints.push_back(
      testing::make_joint("d", JointType::kRevolute, 2, model::kGround, Vec3(1, 0, 0)));
  const Structure s(m);
  try {
    const DynamicSystem sys(s, model::RotationParameters::kRodrigues,
                            model::InertiaModel::kConserving);
    FAIL() << "redundant joints accepted";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("3 of the joint equations"), std::string::npos) << message;
    for (const char* id : {"'a'", "'b'", "'c'", "'d'"})
      EXPECT_NE(message.find(id), std::string::npos) << message;
  }
  // the same loop as revolute-spherical-universal-revolute: 17 equations, none dependent, when
  // the universal joint's axes (z on the coupler, the rocker's own direction y on the rocker)
  // leave the coupler no spin about its own axis x
  m.joints[1].type = JointType::kSpherical;
  m.joints[2].type = JointType::kUniversal;
  m.joints[2].frame.col(0) = Vec3(0, 0, 1);
  m.joints[2].frame.col(1) = Vec3(0, 1, 0);
  m.joints[2].frame.col(2) = Vec3(-1, 0, 0);
  const Structure s2(m);
  EXPECT_NO_THROW(
      DynamicSystem(s2, model::RotationParameters::kRodrigues, model::InertiaModel::kConserving));
}

}  // namespace
}  // namespace flexdyn::system
