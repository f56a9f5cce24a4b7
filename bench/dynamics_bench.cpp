// The dynamic right-hand side DynamicSystem::rhs (system/dynamics.hpp) of straight cantilevers
// (tests/support/model_builders.hpp) of 10 to 10000 elements in a moving, deformed state, for
// both rotation parameters (Rodrigues, Euler) and both inertia models (conserving, paper); its
// parts; and the peak memory of a 10000-element dynamic system with its workspace and ARKODE.
//
// The state: the nodes of the 1 m cantilever on the arc of assembly_bench.cpp (arc_poses of
// bench_support.hpp: bent into a quarter circle about z, twisted by 0.3 rad/m, chords stretched
// by 1e-3), so every element is strained; every free node moves (velocity and angular velocity
// vary along the beam); gravity and a follower tip force and moment. Only node 0 (clamped) is at
// rest.
//
// Issue targets (docs/performance.md, "Dynamics"): rhs <= 150 ns per element, flat within 1.5x
// from 10 to 10000 elements, no allocation per call; peak RSS of 10000 elements well under
// 100 MB. Counters: `ns_per_element` is printed in seconds with an SI prefix (95.3n = 95.3 ns);
// `new_per_call` counts global operator new, `malloc_per_call` every malloc/calloc/realloc
// (Eigen's dynamic vectors allocate with malloc, not new), both per rhs call.

#include <benchmark/benchmark.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include "bench_support.hpp"
#include "flexdyn/rotations/parameters.hpp"
#include "flexdyn/solvers/dynamic_solver.hpp"
#include "flexdyn/system/dynamics.hpp"
#include "flexdyn/system/structure.hpp"
#include "support/allocation_counter.hpp"
#include "support/model_builders.hpp"

// ---- allocation counters (the whole program: the counts are taken around timed loops) -------
// operator new: support/allocation_counter.hpp; malloc, calloc and realloc here.

namespace {
std::atomic<long> g_malloc_calls{0};
}  // namespace

// glibc: malloc, calloc and realloc of this program (and of every library it loads, Eigen's
// aligned_malloc included) counted and forwarded to glibc's own implementation, which free()
// (not replaced) matches. Not under the address sanitizer, which replaces malloc itself.
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
#define FLEXDYN_COUNT_MALLOC 1
extern "C" {
void* __libc_malloc(std::size_t n);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t n);
void* malloc(std::size_t n) noexcept {
  g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) noexcept {
  g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
}
#endif

namespace flexdyn {
namespace {

using bench::arc_poses;
using bench::kLength;
using bench::max_rss_mib;
using bench::moving_cantilever;
using bench::moving_state;
using bench::per_element;
using bench::resident_mib;
using model::InertiaModel;
using model::RotationParameters;
using system::DynamicSystem;
using system::DynamicWorkspace;
using system::Mat3;
using system::Poses;
using system::Structure;
using system::Vec3;
using system::Vector;
using testing::g_new_calls;

/// Largest difference of the poses that rhs evaluates from the intended ones.
double pose_mismatch(const Poses& a, const Poses& b) {
  double d = 0.0;
  for (std::size_t k = 0; k < a.x.size(); ++k)
    d = std::max(
        {d, (a.x[k] - b.x[k]).cwiseAbs().maxCoeff(), (a.r[k] - b.r[k]).cwiseAbs().maxCoeff()});
  return d;
}

/// Model, structure, dynamic system, state and workspace, built once per case and kept (the
/// structure and the system keep references, so they live together).
struct Fixture {
  Fixture(int n, RotationParameters p, InertiaModel inertia)
      : model(moving_cantilever(n, p, inertia)),
        structure(model),
        poses(arc_poses(structure)),
        sys(structure, p, inertia),
        y(moving_state(sys, poses)),
        ydot(sys.state_size()),
        w(sys.make_workspace()) {
    sys.rhs(0.0, y.data(), ydot.data(), w);  // warm-up
    mismatch = pose_mismatch(w.poses, poses);
  }
  model::Model model;
  Structure structure;
  Poses poses;
  DynamicSystem sys;
  Vector y, ydot;
  DynamicWorkspace w;
  double mismatch = 0.0;
};

Fixture& fixture(int n, RotationParameters p, InertiaModel inertia) {
  static std::map<std::tuple<int, RotationParameters, InertiaModel>, std::unique_ptr<Fixture>>
      cache;
  auto& slot = cache[{n, p, inertia}];
  if (!slot) slot = std::make_unique<Fixture>(n, p, inertia);
  return *slot;
}

/// Checks the fixture; false (and the benchmark skipped) when its state is not the intended one.
bool check(benchmark::State& state, const Fixture& fx) {
  if (!(fx.mismatch < 1e-12)) {
    state.SkipWithError("the state does not reproduce the intended poses");
    return false;
  }
  if (!fx.ydot.allFinite()) {
    state.SkipWithError("non-finite right-hand side");
    return false;
  }
  return true;
}

void BM_Rhs(benchmark::State& state, RotationParameters p, InertiaModel inertia) {
  const int n = static_cast<int>(state.range(0));
  Fixture& fx = fixture(n, p, inertia);
  if (!check(state, fx)) return;
  for (auto _ : state) {
    fx.sys.rhs(0.0, fx.y.data(), fx.ydot.data(), fx.w);
    benchmark::DoNotOptimize(fx.ydot.data());
    benchmark::ClobberMemory();
  }
  state.counters["ns_per_element"] = per_element(n);
  // allocations of 100 further calls, counted outside the timed loop (whose start and end the
  // benchmark library may allocate in), at times 0 ... 0.099
  constexpr int kCalls = 100;
  const long new_before = g_new_calls.load();
  const long malloc_before = g_malloc_calls.load();
  for (int k = 0; k < kCalls; ++k) fx.sys.rhs(1e-3 * k, fx.y.data(), fx.ydot.data(), fx.w);
  benchmark::DoNotOptimize(fx.ydot.data());
  // both read before a counter is inserted (the insertion allocates)
  const double new_calls = static_cast<double>(g_new_calls.load() - new_before);
  const double malloc_calls = static_cast<double>(g_malloc_calls.load() - malloc_before);
  state.counters["new_per_call"] = new_calls / kCalls;
#ifdef FLEXDYN_COUNT_MALLOC
  state.counters["malloc_per_call"] = malloc_calls / kCalls;
#else
  (void)malloc_calls;
#endif
}

/// The counters themselves: an Eigen vector allocates by malloc (1 malloc, 0 new), a
/// std::vector by operator new (1 new, and the malloc under it).
void BM_AllocationCounterSelfTest(benchmark::State& state) {
  long eigen_new = 0, eigen_malloc = 0, std_new = 0, std_malloc = 0;
  for (auto _ : state) {
    long n0 = g_new_calls.load(), m0 = g_malloc_calls.load();
    {
      Vector v(1000);
      benchmark::DoNotOptimize(v.data());
    }
    eigen_new = g_new_calls.load() - n0;
    eigen_malloc = g_malloc_calls.load() - m0;
    n0 = g_new_calls.load();
    m0 = g_malloc_calls.load();
    {
      std::vector<double> v(1000);
      benchmark::DoNotOptimize(v.data());
    }
    std_new = g_new_calls.load() - n0;
    std_malloc = g_malloc_calls.load() - m0;
  }
  state.counters["eigen_vector_new"] = static_cast<double>(eigen_new);
  state.counters["eigen_vector_malloc"] = static_cast<double>(eigen_malloc);
  state.counters["std_vector_new"] = static_cast<double>(std_new);
  state.counters["std_vector_malloc"] = static_cast<double>(std_malloc);
}

// ---- the parts of rhs, Rodrigues parameters (what the conserving rhs does, in order) ---------

void BM_RhsPart_EvaluateMotion(benchmark::State& state, RotationParameters p) {
  const int n = static_cast<int>(state.range(0));
  Fixture& fx = fixture(n, p, InertiaModel::kConserving);
  if (!check(state, fx)) return;
  for (auto _ : state) {
    fx.sys.evaluate_motion(0.0, fx.y.data(), fx.w);
    benchmark::ClobberMemory();
  }
  state.counters["ns_per_element"] = per_element(n);
}

void BM_RhsPart_InternalForces(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Fixture& fx = fixture(n, RotationParameters::kRodrigues, InertiaModel::kConserving);
  if (!check(state, fx)) return;
  for (auto _ : state) {
    fx.structure.internal_forces(fx.w.poses, fx.w.f_int);
    benchmark::DoNotOptimize(fx.w.f_int.data());
    benchmark::ClobberMemory();
  }
  state.counters["ns_per_element"] = per_element(n);
}

void BM_RhsPart_AppliedLoads(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Fixture& fx = fixture(n, RotationParameters::kRodrigues, InertiaModel::kConserving);
  if (!check(state, fx)) return;
  for (auto _ : state) {
    fx.structure.applied_loads_at(fx.w.poses, 0.0, fx.w.f_ext);
    benchmark::DoNotOptimize(fx.w.f_ext.data());
    benchmark::ClobberMemory();
  }
  state.counters["ns_per_element"] = per_element(n);
}

// ---- memory --------------------------------------------------------------------------------

/// RSS of a forked child (as BM_PeakRss of assembly_bench.cpp): resident at its start, after
/// the model and the Structure, the peak through DynamicSystem + workspace + 10 rhs calls, and
/// the peak through 10 steps of solve_dynamic (ARKODE's vectors of the 8-stage Verner pair).
struct DynamicMemoryReport {
  double start = 0, after_structure = 0, peak_rhs = 0, peak_solver = 0;
  double state_mib = 0;
  bool hwm_reset = false;
};

DynamicMemoryReport measure_in_child(int n, RotationParameters p) {
  return bench::measure_in_child<DynamicMemoryReport>([n, p](DynamicMemoryReport& m) {
    m.start = resident_mib();
    const model::Model model = moving_cantilever(n, p, InertiaModel::kConserving);
    const Structure s(model);
    m.after_structure = resident_mib();
    DynamicSystem sys(s, p, InertiaModel::kConserving);
    DynamicWorkspace w = sys.make_workspace();
    const Vector y = moving_state(sys, arc_poses(s));
    Vector ydot(sys.state_size());
    for (int k = 0; k < 10; ++k) sys.rhs(0.0, y.data(), ydot.data(), w);
    benchmark::DoNotOptimize(ydot.data());
    m.peak_rhs = max_rss_mib();
    m.state_mib = static_cast<double>(sys.state_size()) * sizeof(double) / (1024.0 * 1024.0);
    solvers::DynamicSettings settings;
    settings.t_end = 1.0;
    settings.max_steps = 10;  // stops with "too many steps": only the memory is of interest
    const solvers::DynamicReport r = solvers::solve_dynamic(sys, settings, nullptr, nullptr);
    benchmark::DoNotOptimize(r.steps);
    m.peak_solver = max_rss_mib();
  });
}

void BM_DynamicPeakRss(benchmark::State& state, RotationParameters p) {
  const int n = static_cast<int>(state.range(0));
  DynamicMemoryReport m;
  for (auto _ : state) m = measure_in_child(n, p);
  if (!bench::check_child_report(state, m.peak_rhs != 0.0, m.hwm_reset)) return;
  state.counters["start_MiB"] = m.start;
  state.counters["structure_MiB"] = m.after_structure - m.start;
  state.counters["state_vector_MiB"] = m.state_mib;
  state.counters["maxrss_rhs_MiB"] = m.peak_rhs;
  state.counters["maxrss_solver_MiB"] = m.peak_solver;
}

// ---- registration --------------------------------------------------------------------------

const bool registered = [] {
  const std::pair<const char*, RotationParameters> params[] = {
      {"rodrigues", RotationParameters::kRodrigues}, {"euler", RotationParameters::kEuler}};
  const std::pair<const char*, InertiaModel> inertias[] = {
      {"conserving", InertiaModel::kConserving}, {"paper", InertiaModel::kPaper}};
  for (const auto& [pname, p] : params) {
    const std::string name = std::string("BM_DynamicPeakRss/") + pname;
    benchmark::RegisterBenchmark(name.c_str(), BM_DynamicPeakRss, p)
        ->Arg(10000)
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond);
  }
  for (const auto& [pname, p] : params)
    for (const auto& [iname, inertia] : inertias) {
      const std::string name = std::string("BM_Rhs/") + pname + "_" + iname;
      benchmark::RegisterBenchmark(name.c_str(), BM_Rhs, p, inertia)
          ->RangeMultiplier(10)
          ->Range(10, 10000)
          ->Unit(benchmark::kMicrosecond);
    }
  for (const auto& [pname, p] : params) {
    const std::string name = std::string("BM_RhsPart_EvaluateMotion/") + pname;
    benchmark::RegisterBenchmark(name.c_str(), BM_RhsPart_EvaluateMotion, p)
        ->RangeMultiplier(10)
        ->Range(10, 10000)
        ->Unit(benchmark::kMicrosecond);
  }
  benchmark::RegisterBenchmark("BM_AllocationCounterSelfTest", BM_AllocationCounterSelfTest)
      ->Iterations(1);
  benchmark::RegisterBenchmark("BM_RhsPart_InternalForces", BM_RhsPart_InternalForces)
      ->RangeMultiplier(10)
      ->Range(10, 10000)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_RhsPart_AppliedLoads", BM_RhsPart_AppliedLoads)
      ->RangeMultiplier(10)
      ->Range(10, 10000)
      ->Unit(benchmark::kMicrosecond);
  return true;
}();

}  // namespace
}  // namespace flexdyn
