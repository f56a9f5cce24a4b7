// Dynamic runs with joints through solve_dynamic, both integrators: a two-link arm whose
// shoulder follows a drive and whose elbow carries a spring-damper keeps kinetic + strain -
// external work constant (the drive's and the damper's work in the external work, the spring in
// the strain), the drive is followed and the joints hold at round-off.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "flexdyn/solvers/dynamic_solver.hpp"
#include "support/joint_builders.hpp"
#include "support/model_builders.hpp"

namespace flexdyn::solvers {
namespace {

using model::JointType;
using model::Vec3;

/// Two flexible links of 1 m along x, a mass at the hand; the shoulder (node 0) on a revolute
/// joint to the ground driven by 0.8 t^2, the elbow (nodes 4 and 5, coincident) a revolute
/// joint with a spring-damper whose rest angle is not the initial one.
model::Model driven_arm(double axial_stiffness = 1e5) {
  model::Model m;
  m.analysis.type = model::AnalysisType::kDynamic;
  m.gravity = Vec3(0, -9.81, 0);
  model::Section s = testing::section_of(axial_stiffness, 0.4 * axial_stiffness, 50, 80);
  s.rhoA = 1.0;
  s.rhoJ = 0.002;
  s.rhoI2 = s.rhoI3 = 0.001;
  m.sections.push_back(s);
  const double x[10] = {0, 0.25, 0.5, 0.75, 1, 1, 1.25, 1.5, 1.75, 2};
  for (int k = 0; k < 10; ++k) {
    model::Node n;
    n.id = std::to_string(k);
    n.position = Vec3(x[k], 0, 0);
    m.nodes.push_back(n);
  }
  m.nodes[9].mass = 0.5;
  m.nodes[9].inertia = Vec3(0.01, 0.01, 0.01);
  for (int k = 0; k < 9; ++k) {
    if (k == 4) continue;  // the elbow: two nodes, no element between them
    model::Element e;
    e.id = "e" + std::to_string(k);
    e.node_i = k;
    e.node_j = k + 1;
    e.section = 0;
    e.length = 0.25;
    m.elements.push_back(e);
  }
  model::Joint shoulder =
      testing::make_joint("shoulder", JointType::kRevolute, 0, model::kGround, Vec3::Zero());
  shoulder.drive = model::TimeFunction("0.8*t^2", [](double t) { return 0.8 * t * t; });
  model::Joint elbow = testing::make_joint("elbow", JointType::kRevolute, 5, 4, Vec3(1, 0, 0));
  elbow.spring = testing::joint_spring(20.0, 0.5, 0.3);
  m.joints = {shoulder, elbow};
  return m;
}

struct RunFigures {
  double energy_spread = 0.0;  // max - min of kinetic + strain - external work
  double work = 0.0;           // external work at the end
  double drive_error = 0.0;    // |q - 0.8 t^2| of the shoulder
  DynamicReport report;
};

RunFigures run(const model::Model& m, TimeIntegrator integrator, double step = 0.0,
               double rtol = 1e-9) {
  const system::Structure structure(m);
  DynamicSettings settings = dynamic_settings(m);
  settings.t_end = 1.0;
  settings.output_every = 0.05;
  settings.integrator = integrator;
  settings.rtol = rtol;
  settings.atol = 1e-12;
  if (integrator == TimeIntegrator::kEsdirk) settings.fixed_step = step;
  system::DynamicSystem sys(structure, m.rotation_parameters, m.inertia, state_order(settings));
  system::DynamicWorkspace w = sys.make_workspace();
  RunFigures f;
  double lo = 1e300, hi = -1e300;
  f.report = solve_dynamic(
      sys, settings,
      [&](double t, const system::Vector& y) {
        const model::Frame frame = sys.make_frame(t, y.data(), w);
        lo = std::min(lo, frame.energy.total());
        hi = std::max(hi, frame.energy.total());
        f.work = frame.energy.external_work;
        f.drive_error = std::max(f.drive_error, std::abs(frame.joints[0].q - 0.8 * t * t));
      },
      nullptr);
  f.energy_spread = hi - lo;
  return f;
}

void expect_joints_held(const RunFigures& f) {
  ASSERT_TRUE(f.report.ok) << f.report.message;
  EXPECT_GT(f.work, 1.0);  // the drive puts in several joules
  EXPECT_LT(f.drive_error, 1e-12);
  EXPECT_LT(f.report.constraint_violation.position, 1e-13);
  EXPECT_LT(f.report.constraint_violation.velocity, 1e-12);
}

TEST(JointDynamicsSolver, DrivenArmKeepsTheEnergyBalance) {
  const RunFigures f = run(driven_arm(), TimeIntegrator::kVerner);
  expect_joints_held(f);
  // the balance closes to the integration tolerance, far below the work done
  EXPECT_LT(f.energy_spread, 1e-6 * f.work);
}

TEST(JointDynamicsSolver, DrivenArmWithTheImplicitIntegrator) {
  // fixed steps on links soft enough (axial and shear modes below 300 rad/s) that the steps
  // resolve every mode: the balance's defect is then the method's own error of order 4 and falls
  // with the step (on stiffer links the L-stable method damps the unresolved modes' energy
  // instead, which is not a joint's work); a joint's work missing from the external work would
  // not fall
  const model::Model m = driven_arm(1e3);
  const RunFigures coarse = run(m, TimeIntegrator::kEsdirk, 2e-3);
  const RunFigures fine = run(m, TimeIntegrator::kEsdirk, 1e-3);
  expect_joints_held(coarse);
  expect_joints_held(fine);
  EXPECT_LT(fine.energy_spread, coarse.energy_spread / 8.0);  // measured: / 14.6
  EXPECT_LT(fine.energy_spread, 1e-5 * fine.work);
}

TEST(JointDynamicsSolver, AJumpTheProjectionCannotRepairStopsTheRun) {
  // a drive that jumps by 1 rad within a step: only the driven node follows at once, and no
  // projection brings the beam back onto the joint; the run must fail, not go on wrongly
  model::Model m = testing::straight_cantilever(4, 1.0, testing::section_of(1e6, 1e6, 1e3, 1e3));
  m.supports.clear();
  m.analysis.type = model::AnalysisType::kDynamic;
  m.sections[0].rhoA = 1.0;
  m.sections[0].rhoJ = 0.01;
  m.sections[0].rhoI2 = m.sections[0].rhoI3 = 0.01;
  model::Joint hinge =
      testing::make_joint("h", JointType::kRevolute, 0, model::kGround, Vec3::Zero());
  hinge.drive =
      model::TimeFunction("t < 0.1 ? 0 : 1", [](double t) { return t < 0.1 ? 0.0 : 1.0; });
  m.joints.push_back(hinge);
  const system::Structure structure(m);
  DynamicSettings settings = dynamic_settings(m);
  settings.t_end = 0.2;
  settings.output_every = 0.2;
  system::DynamicSystem sys(structure, m.rotation_parameters, m.inertia);
  const DynamicReport r = solve_dynamic(sys, settings, nullptr, nullptr);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("left the joints"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace flexdyn::solvers
