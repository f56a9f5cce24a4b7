#include "flexdyn/solvers/dynamic_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace flexdyn::solvers {
namespace {

/// A free asymmetric rigid body (Euler's equations, a smooth autonomous system).
model::Model rigid_body() {
  model::Model m;
  model::Node n;
  n.id = "body";
  n.mass = 1.0;
  n.inertia = {1.0, 2.0, 3.0};
  n.angular_velocity = {0.1, 1.0, 0.1};
  m.nodes.push_back(n);
  m.analysis.type = model::AnalysisType::kDynamic;
  return m;
}

system::Vector final_state(const model::Model& m, const DynamicSettings& s) {
  const system::Structure structure(m);
  system::DynamicSystem sys(structure, model::RotationParameters::kEuler,
                            model::InertiaModel::kConserving);
  system::Vector last;
  const DynamicReport r = solve_dynamic(
      sys, s, [&](double, const system::Vector& y) { last = y; }, nullptr);
  EXPECT_TRUE(r.ok) << r.message;
  return last;
}

/// The integrator is the Verner 6(5) pair: with steps held at h (max_step, tolerances too loose
/// to shorten them) the error must fall like h^6. Guards against a stepper that advances the
/// table at lower order (SUNDIALS 6.4.1's ERKStep does, at ~3.3: dynamic_solver.cpp).
TEST(DynamicSolver, VernerPairConvergesAtOrderSix) {
  const model::Model m = rigid_body();
  DynamicSettings ref;
  ref.t_end = 2.0;
  ref.output_every = 2.0;
  ref.rtol = 1e-13;
  ref.atol = 1e-15;
  const system::Vector y_ref = final_state(m, ref);
  std::vector<double> errors;
  for (double h : {0.2, 0.1, 0.05}) {
    DynamicSettings s = ref;
    s.rtol = s.atol = 1e-1;  // the error test never shortens a step of this size
    s.max_step = h;
    const system::Vector y = final_state(m, s);
    errors.push_back((y.segment<3>(6) - y_ref.segment<3>(6)).norm());  // angular velocity
  }
  for (std::size_t k = 0; k + 1 < errors.size(); ++k) {
    const double order = std::log2(errors[k] / errors[k + 1]);
    // order 6 with a margin for the first, shorter steps ARKODE takes while growing to h
    std::printf("[measured] order %.2f\n", order);
    EXPECT_GT(order, 5.3) << "h halving " << k << ": " << errors[k] << " -> " << errors[k + 1];
  }
}

/// max_steps bounds the accepted steps: 10 fixed steps of 0.1 reach t_end = 1 with a limit of
/// 10 (the last allowed step may end the run), and stop at t = 0.9 with a limit of 9.
TEST(DynamicSolver, MaxStepsStopsOnlyARunThatHasNotReachedTEnd) {
  const model::Model m = rigid_body();
  const system::Structure structure(m);
  for (const long limit : {10L, 9L}) {
    system::DynamicSystem sys(structure, model::RotationParameters::kEuler,
                              model::InertiaModel::kConserving);
    DynamicSettings s;
    s.t_end = 1.0;
    s.fixed_step = 0.1;
    s.output_every = 0.1;
    s.max_steps = limit;
    std::vector<double> outputs;
    const DynamicReport r =
        solve_dynamic(sys, s, [&](double t, const system::Vector&) { outputs.push_back(t); }, {});
    EXPECT_EQ(r.steps, limit);
    if (limit == 10) {
      EXPECT_TRUE(r.ok) << r.message;
      EXPECT_EQ(r.t_reached, 1.0);
      EXPECT_EQ(outputs.size(), 11u);  // 0, 0.1, ..., 1
    } else {
      EXPECT_FALSE(r.ok);
      EXPECT_NE(r.message.find("max_steps = 9"), std::string::npos) << r.message;
      EXPECT_NEAR(r.t_reached, 0.9, 1e-12);
      EXPECT_EQ(outputs.size(), 10u);  // 0, 0.1, ..., 0.9: the outputs before the stop
    }
  }
}

}  // namespace
}  // namespace flexdyn::solvers
