#pragma once
// Dynamic analysis: the first-order system of system/dynamics.hpp integrated by SUNDIALS
// ARKODE: the explicit Runge-Kutta-Verner 6(5) pair (ARKODE_VERNER_8_5_6; the paper used the
// same family through IMSL DIVPRK), or for stiff models the L-stable explicit-first-stage
// singly diagonally implicit Runge-Kutta 4(3) method ARKODE_ESDIRK436L2SA_6_3_4, stepped by
// flexdyn itself with Newton on the exact sparse Jacobian (KLU; with or without joints) or, for
// `inertia: paper`, on difference quotients (band, or dense with joints). SUNDIALS is hidden in
// the .cpp; this header is plain.

#include <atomic>
#include <functional>
#include <optional>
#include <string>

#include "flexdyn/model/model.hpp"
#include "flexdyn/system/dynamics.hpp"

namespace flexdyn::solvers {

enum class TimeIntegrator {
  kVerner,  // explicit, 6(5): accurate, stability-limited to steps below 1.3 / omega_max
  kEsdirk,  // implicit, L-stable, 4(3): no stability limit; damps modes with h omega >> 1
};

struct DynamicSettings {
  TimeIntegrator integrator = TimeIntegrator::kVerner;
  bool automatic = false;  // `integrator: auto`: integrator and step still to be chosen
  double t_end = 1.0;
  double rtol = 1.0e-6;
  double atol = 1.0e-9;
  std::optional<double> max_step;
  std::optional<double> fixed_step;          // no error control: every step of this size
  double output_every = 0.01;                // output at k * every and at t_end
  long max_steps = model::kDefaultMaxSteps;  // integrator steps before giving up
  /// When it turns true the run stops before its next step (report.interrupted).
  const std::atomic<bool>* interrupt = nullptr;
};

DynamicSettings dynamic_settings(const model::Model& model);

/// The state order the integrator wants: the model's for the explicit one, bandwidth-reducing
/// for the implicit one (its band Jacobian).
system::StateOrder state_order(const DynamicSettings& settings);

struct DynamicReport {
  bool ok = true;
  bool interrupted = false;  // stopped by settings.interrupt (ok is false)
  std::string message;
  double t_reached = 0.0;
  long steps = 0;
  long rejected_steps = 0;  // error-test failures
  long rhs_evaluations = 0;
  long rebases = 0;             // Rodrigues re-basings near 180 degrees
  long parameter_switches = 0;  // `switching`: Rodrigues <-> Euler parameter switches
  // joints (docs/joints.md): the largest violation of the joint equations removed by the
  // projection after a step (the drift of one step), the largest left in the output states
  // (after their own projection), and the steps whose state was projected
  system::DynamicSystem::ConstraintViolation constraint_drift;
  system::DynamicSystem::ConstraintViolation constraint_violation;
  long projections = 0;
  // implicit integrator only
  long newton_iterations = 0;
  long jacobian_evaluations = 0;
  long split_steps = 0;  // fixed steps done in substeps because Newton failed on the whole step
};

/// Called at every output time with the interpolated state.
using DynamicObserver = std::function<void(double t, const system::Vector& y)>;
/// Called after integrator steps (at most every few hundred milliseconds).
using DynamicProgress = std::function<void(double t, long steps)>;

DynamicReport solve_dynamic(system::DynamicSystem& sys, const DynamicSettings& settings,
                            const DynamicObserver& observer, const DynamicProgress& progress);

}  // namespace flexdyn::solvers
