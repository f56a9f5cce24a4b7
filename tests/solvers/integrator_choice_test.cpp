// `integrator: auto`: the choice between the explicit and the implicit integrator and the implicit
// step, from the stable-step estimate, the lowest natural frequency and the loads' time scales.

#include "flexdyn/solvers/integrator_choice.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/model_builders.hpp"

namespace flexdyn::solvers {
namespace {

/// The 1 m steel rod of radius 0.01 m, clamped, 16 elements: stiff (axial and shear modes far
/// above the bending modes).
model::Model steel_cantilever() {
  model::Model m = testing::straight_cantilever(16, 1.0, testing::steel_rod_section());
  m.analysis.type = model::AnalysisType::kDynamic;
  m.analysis.t_end = 1.0;
  return m;
}

DynamicSettings settings_of(const model::Model& m) {
  DynamicSettings s = dynamic_settings(m);
  s.automatic = true;
  return s;
}

TEST(IntegratorChoice, StiffSteelCantileverGetsTheImplicitStepOfItsLowestMode) {
  const model::Model m = steel_cantilever();
  const system::Structure s(m);
  const system::DynamicSystem inertia(s, m.rotation_parameters, m.inertia);
  const IntegratorChoice c = choose_integrator(s, inertia, settings_of(m));
  EXPECT_EQ(c.integrator, TimeIntegrator::kEsdirk);
  ASSERT_TRUE(c.step.has_value());
  // first bending frequency of the rod: Euler-Bernoulli 1.875104^2 sqrt(EI / (rhoA L^4)) = 90.93
  // rad/s (the 16-element Reissner beam with the paper's rotary inertia lumping is 0.2 % lower)
  EXPECT_NEAR(c.lowest_frequency, 90.93, 0.01 * 90.93);
  EXPECT_NEAR(*c.step, 2.0 * M_PI / c.lowest_frequency / kImplicitStepsPerPeriod, 1e-15);
  EXPECT_GT(c.explicit_steps, kImplicitStepCost * c.implicit_steps);
  EXPECT_NE(c.reason.find("stiff"), std::string::npos) << c.reason;
}

TEST(IntegratorChoice, RigidBodyAloneIsExplicit) {
  model::Model m;
  model::Node n;
  n.id = "body";
  n.mass = 1.0;
  n.inertia = model::Vec3(1.0, 2.0, 3.0);
  m.nodes.push_back(n);
  m.analysis.type = model::AnalysisType::kDynamic;
  m.analysis.t_end = 10.0;
  const system::Structure s(m);
  const system::DynamicSystem inertia(s, m.rotation_parameters, m.inertia);
  const IntegratorChoice c = choose_integrator(s, inertia, settings_of(m));
  EXPECT_EQ(c.integrator, TimeIntegrator::kVerner);
  EXPECT_FALSE(c.step.has_value());
  EXPECT_NE(c.reason.find("no elastic element"), std::string::npos) << c.reason;
}

TEST(IntegratorChoice, SoftBeamIsExplicit) {
  // a soft beam: the element frequencies are within a few hundred times the first mode's, so the
  // explicit stable step costs less than an implicit run
  model::Section s = testing::section_of(100.0, 100.0, 1.0, 1.0);
  s.rhoA = 1.0;
  s.rhoJ = 0.1;
  s.rhoI2 = s.rhoI3 = 0.05;
  model::Model m = testing::straight_cantilever(4, 1.0, s);
  m.analysis.type = model::AnalysisType::kDynamic;
  m.analysis.t_end = 10.0;
  const system::Structure st(m);
  const system::DynamicSystem inertia(st, m.rotation_parameters, m.inertia);
  const IntegratorChoice c = choose_integrator(st, inertia, settings_of(m));
  EXPECT_EQ(c.integrator, TimeIntegrator::kVerner);
  EXPECT_LT(c.explicit_steps, kImplicitStepCost * c.implicit_steps);
  EXPECT_NE(c.reason.find("not stiff"), std::string::npos) << c.reason;
}

TEST(IntegratorChoice, GivenStepIsKeptAndDecidesByStability) {
  const model::Model m = steel_cantilever();
  const system::Structure s(m);
  const system::DynamicSystem inertia(s, m.rotation_parameters, m.inertia);
  DynamicSettings settings = settings_of(m);
  settings.fixed_step = 1e-3;  // far above the stable step ~6e-6
  IntegratorChoice c = choose_integrator(s, inertia, settings);
  EXPECT_EQ(c.integrator, TimeIntegrator::kEsdirk);
  EXPECT_EQ(*c.step, 1e-3);
  settings.fixed_step = 1e-7;  // below it
  c = choose_integrator(s, inertia, settings);
  EXPECT_EQ(c.integrator, TimeIntegrator::kVerner);
  EXPECT_EQ(*c.step, 1e-7);
}

TEST(IntegratorChoice, LoadTimeScaleBoundsTheImplicitStep) {
  model::Model m = steel_cantilever();
  // a tip load oscillating at 1000 rad/s: time scale 2 / 1000 = 0.002 (range 2 over slope 1000)
  model::Load load = testing::tip_load(16, model::Vec3(0, 0, 1), model::Vec3::Zero());
  load.scale = model::TimeFunction("sin(1000*t)", [](double t) { return std::sin(1000.0 * t); });
  m.loads.push_back(load);
  const system::Structure s(m);
  const system::DynamicSystem inertia(s, m.rotation_parameters, m.inertia);
  const IntegratorChoice c = choose_integrator(s, inertia, settings_of(m));
  EXPECT_EQ(c.integrator, TimeIntegrator::kEsdirk);
  // the slope is taken from 2000 samples over t_end, 12.6 per period here: 1 % low
  EXPECT_NEAR(*c.step, 0.002 / 10.0, 0.02 * 2e-4);
  EXPECT_NE(c.step_basis.find("time scale"), std::string::npos) << c.step_basis;
}

}  // namespace
}  // namespace flexdyn::solvers
