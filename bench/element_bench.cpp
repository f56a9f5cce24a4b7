// One Reissner beam element: internal forces (hand-derived gradient for the relative
// kinematics, automatic gradient of the energy for the paper's) and forces with tangent
// (forward-mode automatic differentiation in the 12 increments), for both kinematics.
//
// Two deformed states, neither the reference state (whose zero strains hit trivial branches):
//   coarse: arbitrary section and node frames, finite displacements and relative rotations of
//           tens of degrees (deformed_element of tests/support/beam_states.hpp, as in the
//           element tests): relative rotation 0.42 rad, the closed forms of log (one atan2) and
//           of the coefficients of exp and J^-1 from its half angle.
//   fine:   one element of a 100-element mesh of a 1 m cantilever bent into a quarter circle
//           and twisted: relative rotation 0.016 rad, the small-angle series of log, exp and
//           J^-1 (no transcendental call).
// Issue target: internal_forces of the relative kinematics <= 100 ns (docs/performance.md).
// Instructions per call, which the machine's load does not change: run one benchmark under
// valgrind --tool=callgrind and divide the inclusive count of elements::internal_forces by its
// calls (callgrind_annotate --inclusive=yes --tree=caller).

#include <benchmark/benchmark.h>

#include <numbers>

#include "flexdyn/elements/beam.hpp"
#include "flexdyn/rotations/so3.hpp"
#include "support/beam_states.hpp"

namespace flexdyn::elements {
namespace {

using rotations::exp_so3;
using testing::BeamState;

enum class StateKind { kCoarse, kFine };

void set_frames(BeamState& s, const Mat3& e0, const Mat3& r0_i, const Mat3& r0_j) {
  s.g.frame0 = e0;
  s.g.r0_i = r0_i;
  s.g.r0_j = r0_j;
  s.g.s_i = r0_i.transpose() * e0;
  s.g.s_j = r0_j.transpose() * e0;
}

/// Element 50 of 100 along global x (node frames = E0 = I), on a constant-curvature arc:
/// curvature pi/2 about z (quarter circle over 1 m) and twist 0.3 rad/m, axial strain 1e-3.
BeamState fine_state() {
  BeamState s;
  set_frames(s, Mat3::Identity(), Mat3::Identity(), Mat3::Identity());
  const double l0 = 0.01;
  s.g.l0 = l0;
  s.c.force = Vec3(2.0e8, 8.0e7, 8.0e7);
  s.c.moment = Vec3(1.6e4, 2.0e4, 2.0e4);
  const Vec3 kappa(0.3, 0.0, std::numbers::pi / 2);
  const auto pose_at = [&](double arc) {
    NodePose p;
    p.r = exp_so3<double>(Vec3(kappa * arc));
    // midpoint rule along the arc is enough for a benchmark state: tangent b1 of the frame
    const Vec3 t = exp_so3<double>(Vec3(kappa * arc * 0.5)).col(0);
    p.x = t * arc * 1.001;
    return p;
  };
  s.i = pose_at(50 * l0);
  s.j = pose_at(51 * l0);
  return s;
}

BeamState make_state(StateKind kind) {
  return kind == StateKind::kCoarse ? testing::deformed_element(7) : fine_state();
}

void BM_InternalForces(benchmark::State& state, Kinematics kin, StateKind kind) {
  const BeamState s = make_state(kind);
  Vec12 f;
  for (auto _ : state) {
    internal_forces(kin, s.g, s.c, s.i, s.j, f);
    benchmark::DoNotOptimize(f.data());
    benchmark::ClobberMemory();
  }
}

void BM_InternalForcesAndTangent(benchmark::State& state, Kinematics kin, StateKind kind) {
  const BeamState s = make_state(kind);
  Vec12 f;
  Mat12 k;
  for (auto _ : state) {
    internal_forces_and_tangent(kin, s.g, s.c, s.i, s.j, f, k);
    benchmark::DoNotOptimize(f.data());
    benchmark::DoNotOptimize(k.data());
    benchmark::ClobberMemory();
  }
}

void BM_StrainEnergy(benchmark::State& state, Kinematics kin, StateKind kind) {
  const BeamState s = make_state(kind);
  for (auto _ : state) benchmark::DoNotOptimize(strain_energy(kin, s.g, s.c, s.i, s.j));
}

BENCHMARK_CAPTURE(BM_InternalForces, relative_coarse, Kinematics::kRelative, StateKind::kCoarse);
BENCHMARK_CAPTURE(BM_InternalForces, relative_fine, Kinematics::kRelative, StateKind::kFine);
BENCHMARK_CAPTURE(BM_InternalForces, paper_coarse, Kinematics::kPaper, StateKind::kCoarse);
BENCHMARK_CAPTURE(BM_InternalForces, paper_fine, Kinematics::kPaper, StateKind::kFine);
BENCHMARK_CAPTURE(BM_InternalForcesAndTangent, relative_coarse, Kinematics::kRelative,
                  StateKind::kCoarse);
BENCHMARK_CAPTURE(BM_InternalForcesAndTangent, relative_fine, Kinematics::kRelative,
                  StateKind::kFine);
BENCHMARK_CAPTURE(BM_InternalForcesAndTangent, paper_coarse, Kinematics::kPaper,
                  StateKind::kCoarse);
BENCHMARK_CAPTURE(BM_InternalForcesAndTangent, paper_fine, Kinematics::kPaper, StateKind::kFine);
BENCHMARK_CAPTURE(BM_StrainEnergy, relative_coarse, Kinematics::kRelative, StateKind::kCoarse);
BENCHMARK_CAPTURE(BM_StrainEnergy, paper_coarse, Kinematics::kPaper, StateKind::kCoarse);

}  // namespace
}  // namespace flexdyn::elements
