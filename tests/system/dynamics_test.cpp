#include "flexdyn/system/dynamics.hpp"

#include <gtest/gtest.h>

#include "support/allocation_counter.hpp"
#include "support/model_builders.hpp"

namespace flexdyn::system {
namespace {

model::Model spinning_cantilever() {
  model::Model m = testing::straight_cantilever(6, 2.0, testing::section_of(1e5, 5e4, 50, 80));
  m.sections[0].rhoA = 2.0;
  m.sections[0].rhoJ = 0.1;
  m.sections[0].rhoI2 = m.sections[0].rhoI3 = 0.05;
  m.analysis.type = model::AnalysisType::kDynamic;
  m.loads.push_back(testing::tip_load(6, {0, 3, 1}, {0.5, 0, 0}, model::LoadFrame::kNode));
  m.nodes[3].velocity = {0.1, 0.2, -0.3};
  m.nodes[4].angular_velocity = {1.0, -2.0, 0.5};
  return m;
}

TEST(DynamicSystem, RightHandSideAllocatesNothing) {
  const model::Model m = spinning_cantilever();
  const Structure s(m);
  const DynamicSystem sys(s, model::RotationParameters::kRodrigues,
                          model::InertiaModel::kConserving);
  DynamicWorkspace w = sys.make_workspace();
  Vector y, ydot(sys.state_size());
  sys.initial_state(y);
  sys.rhs(0.0, y.data(), ydot.data(), w);  // warm-up
  const long before = testing::g_new_calls.load();
  for (int k = 0; k < 10; ++k) sys.rhs(0.01 * k, y.data(), ydot.data(), w);
  EXPECT_EQ(testing::g_new_calls.load() - before, 0);
  EXPECT_TRUE(ydot.allFinite());
}

/// A single rigid body: the rotational equations reduce to Euler's equations
/// I omega' = -omega x I omega (paper eqs 39-40 with no load), and eq (13) at phi = 0 gives
/// phi' = omega.
TEST(DynamicSystem, RigidBodyFollowsEulersEquations) {
  model::Model m;
  model::Node n;
  n.id = "body";
  n.mass = 2.0;
  n.inertia = {1.0, 2.0, 3.0};
  n.angular_velocity = {0.3, -0.4, 0.5};
  n.velocity = {1.0, 0.0, 0.0};
  m.nodes.push_back(n);
  m.analysis.type = model::AnalysisType::kDynamic;
  const Structure s(m);
  for (auto kind : {model::RotationParameters::kRodrigues, model::RotationParameters::kEuler}) {
    const DynamicSystem sys(s, kind, model::InertiaModel::kConserving);
    DynamicWorkspace w = sys.make_workspace();
    Vector y, ydot(sys.state_size());
    sys.initial_state(y);
    sys.rhs(0.0, y.data(), ydot.data(), w);
    const Vec3 om = n.angular_velocity, i = n.inertia;
    const Vec3 expected(-(i(2) - i(1)) * om(1) * om(2) / i(0),
                        -(i(0) - i(2)) * om(0) * om(2) / i(1),
                        -(i(1) - i(0)) * om(0) * om(1) / i(2));
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(ydot(6 + c), expected(c), 1e-15);
      // phi' = omega at phi = 0 (eq 13); eps' = omega / 2 at eps = 0, eps4 = 1 (eq 10)
      const double factor = kind == model::RotationParameters::kEuler ? 0.5 : 1.0;
      EXPECT_NEAR(ydot(9 + c), factor * om(c), 1e-15);
      EXPECT_NEAR(ydot(c), n.velocity(c), 0.0);  // eq (75)
      EXPECT_NEAR(ydot(3 + c), 0.0, 0.0);        // no force
    }
    EXPECT_NEAR(ydot(sys.work_index()), 0.0, 0.0);  // no load, no power
  }
}

/// A free node without mass cannot be integrated: the error names it.
TEST(DynamicSystem, FreeNodeWithoutMassIsAnError) {
  model::Model m;
  model::Node n;
  n.id = "ghost";
  m.nodes.push_back(n);
  const Structure s(m);
  try {
    DynamicSystem sys(s, model::RotationParameters::kEuler, model::InertiaModel::kConserving);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'ghost'"), std::string::npos) << e.what();
  }
}

/// Prescribed rotation angle(t) = t^3 about z: omega_b = R^T z 3 t^2, omega_b' = R^T z 6 t, from
/// the central differences of the time function (accurate to ~1e-9).
TEST(DynamicSystem, PrescribedRotationRates) {
  model::Model m = testing::straight_cantilever(2, 1.0, testing::section_of(1, 1, 1, 1));
  m.supports.clear();
  model::Prescribed p;
  p.node = 0;
  p.rotation = model::PrescribedRotation{
      Vec3::UnitZ(), model::TimeFunction("t^3", [](double t) { return t * t * t; })};
  m.prescribed.push_back(p);
  m.sections[0].rhoA = 1.0;
  m.sections[0].rhoJ = 1.0;
  const Structure s(m);
  const DynamicSystem sys(s, model::RotationParameters::kRodrigues,
                          model::InertiaModel::kConserving);
  const double t = 0.7;
  const PrescribedState ps = sys.prescribed_state(0, t);
  EXPECT_NEAR(ps.omega(2), 3 * t * t, 1e-9);
  EXPECT_NEAR(ps.omega_dot(2), 6 * t, 1e-6);
  EXPECT_NEAR(ps.r(0, 0), std::cos(t * t * t), 1e-15);
  EXPECT_NEAR(ps.r(1, 0), std::sin(t * t * t), 1e-15);
}

}  // namespace
}  // namespace flexdyn::system
