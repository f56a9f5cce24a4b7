// The modal analysis' cost against the model size: the 10 lowest modes of a clamped-free steel
// rod divided into n elements (linearized about the reference), and each of its parts
// (docs/performance.md, docs/modal.md).

#include <benchmark/benchmark.h>

#include <cmath>

#include "flexdyn/solvers/modal_solver.hpp"
#include "support/model_builders.hpp"

namespace flexdyn::bench {
namespace {

/// Circle r = 0.01 m of steel (E 2.1e11, G 8.1e10, rho 7850), 1 m long, with the section's own
/// rotary inertia lumped.
model::Model modal_rod(int n) {
  model::Model m = testing::straight_cantilever(n, 1.0, testing::steel_rod_section());
  m.rotary_inertia = model::RotaryInertia::kSection;
  return m;
}

constexpr int kModes = 10;

void BM_ModalTenModes(benchmark::State& state) {
  const model::Model m = modal_rod(static_cast<int>(state.range(0)));
  const system::Structure s(m);
  const system::DynamicSystem inertia(s, m.rotation_parameters, m.inertia);
  double first = 0.0;
  for (auto _ : state) {
    const solvers::LinearizedSystem sys =
        solvers::linearize(s, inertia, s.initial_poses(), 0.0, solvers::SpinState{});
    const solvers::EigenReport eig = solvers::lowest_modes(sys, kModes);
    if (!eig.ok) state.SkipWithError(eig.message.c_str());
    first = eig.modes.empty() ? 0.0 : eig.modes.front().frequency;
    benchmark::DoNotOptimize(first);
  }
  state.counters["dofs"] = s.free_dof_count();
  state.counters["f1_Hz"] = first;
  state.counters["per_element"] = benchmark::Counter(
      static_cast<double>(state.range(0)),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_ModalLinearize(benchmark::State& state) {
  const model::Model m = modal_rod(static_cast<int>(state.range(0)));
  const system::Structure s(m);
  const system::DynamicSystem inertia(s, m.rotation_parameters, m.inertia);
  for (auto _ : state) {
    const solvers::LinearizedSystem sys =
        solvers::linearize(s, inertia, s.initial_poses(), 0.0, solvers::SpinState{});
    benchmark::DoNotOptimize(sys.k.nonZeros());
  }
}

/// Ten modes of the same rod spinning about a transverse axis through its root (the gyroscopic
/// first-order problem of twice the size).
void BM_ModalTenModesSpinning(benchmark::State& state) {
  const model::Model m = modal_rod(static_cast<int>(state.range(0)));
  const system::Structure s(m);
  const system::DynamicSystem inertia(s, m.rotation_parameters, m.inertia);
  solvers::SpinState spin;
  spin.rate = 100.0;
  system::Poses poses = s.initial_poses();
  const solvers::IncrementReport rep = solvers::solve_steady_spin(
      s, inertia, 0.0, solvers::SpinState{}, spin, solvers::StaticSettings{}, poses);
  if (!rep.converged) state.SkipWithError(rep.reason.c_str());
  for (auto _ : state) {
    const solvers::LinearizedSystem sys = solvers::linearize(s, inertia, poses, 0.0, spin);
    const solvers::EigenReport eig = solvers::lowest_modes(sys, kModes);
    if (!eig.ok) state.SkipWithError(eig.message.c_str());
    benchmark::DoNotOptimize(eig.modes.size());
  }
}

BENCHMARK(BM_ModalTenModes)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ModalLinearize)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ModalTenModesSpinning)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace flexdyn::bench
