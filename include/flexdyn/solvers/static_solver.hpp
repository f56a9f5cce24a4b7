#pragma once
// Static (quasi-static) analysis: load stepping with Newton (exact tangent, line search) or
// Levenberg-Marquardt (the paper's choice: rotation parameters as unknowns, finite-difference
// Jacobian), automatic cutting of a load step that fails. Solvers report instead of throwing.

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "flexdyn/model/model.hpp"
#include "flexdyn/system/structure.hpp"

namespace flexdyn::solvers {

struct StaticSettings {
  int steps = 1;  // output load factors k / steps
  model::StaticSolver solver = model::StaticSolver::kNewton;
  model::RotationParameters parameters = model::RotationParameters::kRodrigues;
  double tolerance = 1.0e-10;  // on the scaled residual |r| / max(|f_ext|, |reactions|)
  int max_iterations = 100;    // per attempted load increment
  int max_cuts = 12;           // an increment may be halved this many times (factor 1/4096)
  /// When it turns true the solve stops before its next load increment (report.interrupted).
  const std::atomic<bool>* interrupt = nullptr;
};

StaticSettings static_settings(const model::Model& model);

/// One attempted solve at one load factor.
struct IncrementReport {
  double factor = 0.0;
  bool converged = false;
  int iterations = 0;
  std::vector<double> residuals;  // scaled residual before each iteration and at the end
  std::string reason;             // why it failed, empty when converged
  bool at_roundoff = false;       // converged by a correction at round-off, not the tolerance
  bool kinematic_limit = false;   // stopped: a node left the range of the paper's kinematics
};

/// A correction below this, relative to the model's size (translations) or one radian
/// (rotations), changes the state only at round-off: 1e-13 is ~500 eps.
inline constexpr double kRoundoffCorrection = 1.0e-13;

struct StaticReport {
  bool ok = true;
  bool interrupted = false;  // stopped by settings.interrupt (ok is false)
  std::string message;
  int converged_steps = 0;     // output steps reached
  int iterations = 0;          // all iterations, failed attempts included
  int cuts = 0;                // increments halved
  int parameter_switches = 0;  // `switching` with Levenberg-Marquardt: Rodrigues <-> Euler
  std::vector<IncrementReport> increments;
};

/// Called at the unloaded state (factor 0) and at every converged output load factor with the
/// poses and the full residual (reactions at held components).
using StepObserver =
    std::function<void(double factor, const system::Poses& poses, const system::Vector& r_full)>;

/// Solves from `poses` (initial poses on entry, last converged state on return).
StaticReport solve_static(const system::Structure& structure, const StaticSettings& settings,
                          system::Poses& poses, const StepObserver& observer);

/// Newton's method at one load factor from `poses`; exposed for tests of its convergence.
IncrementReport newton_solve(const system::Structure& structure, double factor,
                             const StaticSettings& settings, system::Poses& poses);

/// `switching`: per node, 1 when its rotation unknowns are Euler parameters in the coming
/// increment, 0 for its total Rodrigues vector; empty for the other parameterisations.
using ParameterModes = std::vector<char>;

/// `switching` between increments: a node on its Rodrigues vector turns to Euler parameters
/// once its rotation from the initial orientation exceeds system::kSwitchToEulerAngle, and back
/// below system::kSwitchToRodriguesAngle (modes empty: all start on the Rodrigues vector).
/// Returns the number of nodes that switched.
int update_parameter_modes(const system::Structure& structure, const system::Poses& poses,
                           ParameterModes& modes);

/// Levenberg-Marquardt at one load factor from `poses` (re-based parameters, or with
/// `switching` the charts of `modes`; see .cpp).
IncrementReport levenberg_marquardt_solve(const system::Structure& structure, double factor,
                                          const StaticSettings& settings, system::Poses& poses,
                                          const ParameterModes& modes = {});

/// The unknowns z of one Levenberg-Marquardt increment from `base` (displacements and rotation
/// parameters relative to it, see levenberg_marquardt.cpp): the poses at z, and the exact
/// Jacobian dr/dz of the residual there. Exposed for tests against difference quotients.
system::Vector levenberg_marquardt_initial_unknowns(const system::Structure& structure,
                                                    const system::Poses& base,
                                                    model::RotationParameters parameters,
                                                    const ParameterModes& modes = {});
system::Poses levenberg_marquardt_poses(const system::Structure& structure,
                                        const system::Poses& base,
                                        model::RotationParameters parameters,
                                        const system::Vector& z, const ParameterModes& modes = {});
void levenberg_marquardt_jacobian(const system::Structure& structure, double factor,
                                  const system::Poses& base, model::RotationParameters parameters,
                                  const system::Vector& z, system::SparseMatrix& j,
                                  const ParameterModes& modes = {});

/// True when every component of a correction is below kRoundoffCorrection.
bool correction_at_roundoff(const system::Structure& structure, const system::Poses& poses,
                            const system::Vector& delta);

/// The scaled residual |r_free| / max(|f_ext|, |reactions|) used by both solvers.
double scaled_residual(const system::Structure& structure, const system::Poses& poses,
                       double factor, system::Vector& r_free);

}  // namespace flexdyn::solvers
