// The element and node loops on 1 and 2 threads (system/threads.hpp; docs/performance.md,
// "Threads"): internal forces, the dynamic right-hand side, the static residual and tangent,
// the dynamic tangent and the Jacobian of the moving cantilever of dynamics_bench.cpp (100, 1000
// and 10000 elements, Rodrigues parameters, conserving inertia). Wall time (UseRealTime): the
// CPU time of the calling thread alone would not count the other threads' work. Arguments:
// elements, threads.

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <utility>

#include "bench_support.hpp"
#include "flexdyn/system/dynamics.hpp"
#include "flexdyn/system/structure.hpp"
#include "flexdyn/system/threads.hpp"

namespace flexdyn {
namespace {

using model::InertiaModel;
using model::RotationParameters;
using system::SparseMatrix;
using system::Vector;

/// Model, structure, system, state and workspace of one size, built once and kept.
struct Fixture {
  explicit Fixture(int n)
      : model(
            bench::moving_cantilever(n, RotationParameters::kRodrigues, InertiaModel::kConserving)),
        structure(model),
        sys(structure, RotationParameters::kRodrigues, InertiaModel::kConserving),
        y(bench::moving_state(sys, bench::arc_poses(structure))),
        ydot(sys.state_size()),
        w(sys.make_workspace()) {
    sys.rhs(0.0, y.data(), ydot.data(), w);  // the poses of the state, for the Structure calls
  }
  model::Model model;
  system::Structure structure;
  system::DynamicSystem sys;
  Vector y, ydot;
  system::DynamicWorkspace w;
};

Fixture& fixture(int n) {
  static std::map<int, std::unique_ptr<Fixture>> cache;
  auto& slot = cache[n];
  if (!slot) slot = std::make_unique<Fixture>(n);
  return *slot;
}

/// The fixture of state.range(0) elements, with state.range(1) threads set.
Fixture& prepare(benchmark::State& state) {
  system::set_thread_count(static_cast<int>(state.range(1)));
  state.counters["threads"] = static_cast<double>(system::thread_count());
  return fixture(static_cast<int>(state.range(0)));
}

void BM_Threads_InternalForces(benchmark::State& state) {
  Fixture& fx = prepare(state);
  for (auto _ : state) {
    fx.structure.internal_forces(fx.w.poses, fx.w.f_int, fx.w.assembly);
    benchmark::DoNotOptimize(fx.w.f_int.data());
    benchmark::ClobberMemory();
  }
}

void BM_Threads_Rhs(benchmark::State& state) {
  Fixture& fx = prepare(state);
  for (auto _ : state) {
    fx.sys.rhs(0.0, fx.y.data(), fx.ydot.data(), fx.w);
    benchmark::DoNotOptimize(fx.ydot.data());
    benchmark::ClobberMemory();
  }
}

void BM_Threads_ResidualAndTangent(benchmark::State& state) {
  Fixture& fx = prepare(state);
  Vector r;
  SparseMatrix k;
  double force_scale = 0.0;
  for (auto _ : state) {
    fx.structure.residual_and_tangent(fx.w.poses, 1.0, r, k, force_scale);
    benchmark::DoNotOptimize(k.valuePtr());
    benchmark::ClobberMemory();
  }
}

void BM_Threads_TangentAt(benchmark::State& state) {
  Fixture& fx = prepare(state);
  for (auto _ : state) {
    fx.structure.tangent_at(fx.w.poses, 0.0, fx.w.tangent, fx.w.assembly);
    benchmark::DoNotOptimize(fx.w.tangent.valuePtr());
    benchmark::ClobberMemory();
  }
}

void BM_Threads_Jacobian(benchmark::State& state) {
  Fixture& fx = prepare(state);
  SparseMatrix j;
  for (auto _ : state) {
    fx.sys.jacobian(0.0, fx.y.data(), fx.w, j);
    benchmark::DoNotOptimize(j.valuePtr());
    benchmark::ClobberMemory();
  }
}

const bool registered = [] {
  const std::pair<const char*, void (*)(benchmark::State&)> cases[] = {
      {"BM_Threads_InternalForces", BM_Threads_InternalForces},
      {"BM_Threads_Rhs", BM_Threads_Rhs},
      {"BM_Threads_ResidualAndTangent", BM_Threads_ResidualAndTangent},
      {"BM_Threads_TangentAt", BM_Threads_TangentAt},
      {"BM_Threads_Jacobian", BM_Threads_Jacobian}};
  for (const auto& [name, function] : cases)
    benchmark::RegisterBenchmark(name, function)
        ->ArgsProduct({{100, 1000, 10000}, {1, 2}})
        ->ArgNames({"elements", "threads"})
        ->UseRealTime()
        ->Unit(benchmark::kMicrosecond);
  return true;
}();

}  // namespace
}  // namespace flexdyn
