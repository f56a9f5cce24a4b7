// Assembly and one Newton iteration of straight cantilevers (tests/support/model_builders.hpp)
// of 10 to 10000 elements, in a deformed state: the 1 m cantilever bent into a quarter circle
// about z and twisted by 0.3 rad/m, stretched by 1e-3, with a global tip force.
//
// Issue targets (docs/performance.md): assembly time per element flat within 1.5x from 10 to
// 10000 elements; one Newton iteration of 10000 elements below 1 s; peak RSS reported.
// The `ns_per_element` counters are printed in seconds with an SI prefix: 45.3n = 45.3 ns.

#include <benchmark/benchmark.h>

#include <Eigen/SparseLU>
#include <map>
#include <memory>

#include "bench_support.hpp"
#include "flexdyn/system/structure.hpp"
#include "support/model_builders.hpp"

namespace flexdyn {
namespace {

using bench::arc_poses;
using bench::max_rss_mib;
using bench::per_element;
using bench::resident_mib;
using system::Poses;
using system::SparseMatrix;
using system::Structure;
using system::Vec3;
using system::Vector;

model::Model cantilever(int n) {
  model::Model m = testing::straight_cantilever(n, bench::kLength, bench::steel_tube_section());
  m.loads.push_back(testing::tip_load(n, Vec3(0.0, 0.0, -1.0e3), Vec3::Zero()));
  return m;
}

/// A model, its structure and a deformed state, built once per size and kept (the structure
/// keeps a reference to the model, so the three live together).
struct Fixture {
  explicit Fixture(int n) : model(cantilever(n)), structure(model), poses(arc_poses(structure)) {}
  model::Model model;
  Structure structure;
  Poses poses;
};

const Fixture& fixture(int n) {
  static std::map<int, std::unique_ptr<Fixture>> cache;
  auto& slot = cache[n];
  if (!slot) slot = std::make_unique<Fixture>(n);
  return *slot;
}

void BM_Residual(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Fixture& fx = fixture(n);
  Vector r;
  for (auto _ : state) {
    fx.structure.residual(fx.poses, 1.0, r, nullptr);
    benchmark::DoNotOptimize(r.data());
    benchmark::ClobberMemory();
  }
  state.counters["ns_per_element"] = per_element(n);
}

void BM_ResidualAndTangent(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Fixture& fx = fixture(n);
  Vector r;
  SparseMatrix k;
  double force_scale = 0.0;
  for (auto _ : state) {
    fx.structure.residual_and_tangent(fx.poses, 1.0, r, k, force_scale, nullptr);
    benchmark::DoNotOptimize(r.data());
    benchmark::DoNotOptimize(k.valuePtr());
    benchmark::ClobberMemory();
  }
  state.counters["ns_per_element"] = per_element(n);
  state.counters["nonzeros"] = static_cast<double>(k.nonZeros());
}

/// The tangent of the deformed 10000-element state, assembled once for the SparseLU pieces.
struct LinearSystem {
  Vector r;
  SparseMatrix k;
};

const LinearSystem& linear_system(int n) {
  static std::map<int, LinearSystem> cache;
  auto [it, inserted] = cache.try_emplace(n);
  if (inserted) {
    double force_scale = 0.0;
    fixture(n).structure.residual_and_tangent(fixture(n).poses, 1.0, it->second.r, it->second.k,
                                              force_scale, nullptr);
  }
  return it->second;
}

/// As newton_solve does per iteration, the pattern analysed once beforehand: residual and
/// tangent, SparseLU factorize (COLAMD ordering, Eigen's default), solve.
void BM_NewtonIteration(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Fixture& fx = fixture(n);
  Vector r, delta;
  SparseMatrix k;
  double force_scale = 0.0;
  fx.structure.residual_and_tangent(fx.poses, 1.0, r, k, force_scale, nullptr);
  Eigen::SparseLU<SparseMatrix> lu;
  lu.analyzePattern(k);
  for (auto _ : state) {
    fx.structure.residual_and_tangent(fx.poses, 1.0, r, k, force_scale, nullptr);
    lu.factorize(k);
    delta = -lu.solve(r);
    benchmark::DoNotOptimize(delta.data());
  }
  if (lu.info() != Eigen::Success) state.SkipWithError("SparseLU failed");
  state.counters["dofs"] = static_cast<double>(r.size());
}

/// The first iteration of every load increment in newton_solve: a new tangent matrix and a new
/// SparseLU, so analyzePattern and the first allocations of the factors are included.
void BM_NewtonFirstIteration(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Fixture& fx = fixture(n);
  Vector r, delta;
  double force_scale = 0.0;
  for (auto _ : state) {
    SparseMatrix k;
    Eigen::SparseLU<SparseMatrix> lu;
    fx.structure.residual_and_tangent(fx.poses, 1.0, r, k, force_scale, nullptr);
    lu.analyzePattern(k);
    lu.factorize(k);
    delta = -lu.solve(r);
    benchmark::DoNotOptimize(delta.data());
  }
}

/// The static solver's SparseLU (COLAMD ordering) and, for comparison, the AMD and natural
/// orderings: a chain of beams is banded in its natural node order.
template <class Ordering>
void BM_SparseLU_AnalyzePattern(benchmark::State& state) {
  const LinearSystem& ls = linear_system(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    Eigen::SparseLU<SparseMatrix, Ordering> lu;
    lu.analyzePattern(ls.k);
    benchmark::ClobberMemory();
  }
}

template <class Ordering>
void BM_SparseLU_Factorize(benchmark::State& state) {
  const LinearSystem& ls = linear_system(static_cast<int>(state.range(0)));
  Eigen::SparseLU<SparseMatrix, Ordering> lu;
  lu.analyzePattern(ls.k);
  for (auto _ : state) {
    lu.factorize(ls.k);
    benchmark::ClobberMemory();
  }
  if (lu.info() != Eigen::Success) state.SkipWithError("SparseLU failed");
  state.counters["fill_nonzeros"] = static_cast<double>(lu.nnzL() + lu.nnzU());
}

void BM_SparseLU_Solve(benchmark::State& state) {
  const LinearSystem& ls = linear_system(static_cast<int>(state.range(0)));
  Eigen::SparseLU<SparseMatrix> lu;
  lu.compute(ls.k);
  Vector delta;
  for (auto _ : state) {
    delta = lu.solve(ls.r);
    benchmark::DoNotOptimize(delta.data());
  }
}

/// The first trial of the line search that follows every solve: update a copy, residual.
void BM_NewtonTrialUpdate(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Fixture& fx = fixture(n);
  const LinearSystem& ls = linear_system(n);
  Eigen::SparseLU<SparseMatrix> lu;
  lu.compute(ls.k);
  const Vector delta = -lu.solve(ls.r);
  Vector r_trial;
  for (auto _ : state) {
    Poses trial = fx.poses;
    fx.structure.apply_increment(trial, delta, 1.0);
    fx.structure.residual(trial, 1.0, r_trial, nullptr);
    benchmark::DoNotOptimize(r_trial.data());
  }
}

void BM_BuildStructure(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const model::Model m = cantilever(n);
  for (auto _ : state) {
    Structure s(m);
    benchmark::DoNotOptimize(&s);
  }
  state.counters["ns_per_element"] = per_element(n);
}

// ---- memory --------------------------------------------------------------------------------

/// RSS figures of a forked child, so that the peaks of other benchmarks do not count: resident
/// at the start, after building the model, the peak (ru_maxrss) through building the Structure
/// and through one Newton iteration (tangent, analyzePattern, factorize, solve).
struct MemoryReport {
  double start = 0, after_model = 0, peak_structure = 0, peak_newton = 0;
  bool hwm_reset = false;
};

MemoryReport measure_in_child(int n) {
  return bench::measure_in_child<MemoryReport>([n](MemoryReport& m) {
    m.start = resident_mib();
    const model::Model model = cantilever(n);
    m.after_model = resident_mib();
    const Structure s(model);
    m.peak_structure = max_rss_mib();
    const Poses poses = arc_poses(s);
    Vector r;
    SparseMatrix k;
    double force_scale = 0.0;
    s.residual_and_tangent(poses, 1.0, r, k, force_scale, nullptr);
    Eigen::SparseLU<SparseMatrix> lu;
    lu.analyzePattern(k);
    lu.factorize(k);
    const Vector delta = lu.solve(r);
    benchmark::DoNotOptimize(delta.data());
    m.peak_newton = max_rss_mib();
  });
}

/// Registered first, so that it runs in a process that has not yet built the large fixtures.
void BM_PeakRss(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  MemoryReport m;
  for (auto _ : state) m = measure_in_child(n);
  if (!bench::check_child_report(state, m.peak_structure != 0.0, m.hwm_reset)) return;
  state.counters["start_MiB"] = m.start;
  state.counters["model_MiB"] = m.after_model - m.start;
  state.counters["structure_MiB"] = m.peak_structure - m.after_model;  // peak of the build
  state.counters["maxrss_structure_MiB"] = m.peak_structure;
  state.counters["maxrss_newton_MiB"] = m.peak_newton;
}

BENCHMARK(BM_PeakRss)->Arg(10000)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Residual)->RangeMultiplier(10)->Range(10, 10000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ResidualAndTangent)
    ->RangeMultiplier(10)
    ->Range(10, 10000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BuildStructure)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NewtonIteration)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NewtonFirstIteration)->Arg(10000)->Unit(benchmark::kMillisecond);
using Colamd = Eigen::COLAMDOrdering<int>;
using Amd = Eigen::AMDOrdering<int>;
using Natural = Eigen::NaturalOrdering<int>;
BENCHMARK_TEMPLATE(BM_SparseLU_AnalyzePattern, Colamd)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_SparseLU_Factorize, Colamd)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_SparseLU_AnalyzePattern, Amd)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_SparseLU_Factorize, Amd)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_SparseLU_AnalyzePattern, Natural)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_SparseLU_Factorize, Natural)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SparseLU_Solve)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NewtonTrialUpdate)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace flexdyn
