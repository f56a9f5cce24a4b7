#pragma once
// `integrator: auto` (MODEL_FORMAT.md): the integrator and, for the implicit one, its step,
// chosen from the model (docs/dynamics.md, "integrator: auto"). The same estimate tells a
// verner run that would be long which implicit setting would be faster.

#include <optional>
#include <string>

#include "flexdyn/solvers/dynamic_solver.hpp"
#include "flexdyn/system/dynamics.hpp"
#include "flexdyn/system/structure.hpp"

namespace flexdyn::solvers {

/// Undamped structural modes put eigenvalues +-i omega on the imaginary axis, where the stability
/// polynomial of the Verner 6(5) pair (ARKODE_VERNER_8_5_6) keeps |R(i y)| <= 1 only up to
/// y = 1.307 (evaluated from its Butcher table): steps must stay below 1.3 / omega_max.
inline constexpr double kExplicitStabilityBound = 1.3;

/// Steps of the implicit integrator per period of the lowest flexible mode: the tip history of
/// the stiff steel cantilever is then within ~5e-4 of a converged run (ESDIRK 4(3) at order 4;
/// docs/dynamics.md).
inline constexpr double kImplicitStepsPerPeriod = 70.0;
/// Cost of one implicit step (six stages, Newton on the sparse exact Jacobian) in explicit
/// Verner steps, measured on the 16-element cantilever (300 us against 47 us) and rounded up
/// so that verner, the more accurate, wins a tie.
inline constexpr double kImplicitStepCost = 8.0;

struct IntegratorChoice {
  TimeIntegrator integrator = TimeIntegrator::kVerner;
  std::optional<double> step;     // the implicit integrator's fixed step
  bool step_given = false;        // `step` was given in the model and is kept
  std::string reason;             // one line for the terminal and summary.json
  std::string step_basis;         // what set the implicit step
  double explicit_steps = 0.0;    // t_end over the explicit stable step (0: no elastic element)
  double implicit_steps = 0.0;    // t_end over the implicit step (0: no flexible mode)
  double lowest_frequency = 0.0;  // rad per time unit of the lowest flexible mode, 0 if none
};

/// The estimate for a model: the explicit stable step from the elements' highest frequency
/// (DynamicSystem::highest_frequency_estimate, 1.3 / omega_max), the implicit step from the
/// lowest flexible natural frequency of the model linearized about its initial state (the modal
/// analysis, 2 pi / omega_1 / kImplicitStepsPerPeriod), bounded by a tenth of the shortest time
/// scale of the loads' and prescribed motions' time functions and by max_step. `inertia` is any
/// DynamicSystem of the structure (its lumped inertia is used).
IntegratorChoice estimate_integrators(const system::Structure& s,
                                      const system::DynamicSystem& inertia,
                                      const DynamicSettings& settings);

/// `auto`: the implicit integrator at the estimated step when its cost (kImplicitStepCost per
/// step) is below the explicit run's stability-limited cost, verner otherwise; a given `step`
/// is kept (verner only if it is stable there).
IntegratorChoice choose_integrator(const system::Structure& s, const system::DynamicSystem& inertia,
                                   const DynamicSettings& settings);

}  // namespace flexdyn::solvers
