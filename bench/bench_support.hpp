#pragma once
// What the assembly and dynamics benchmarks share: the 1 m cantilever's section and deformed
// state, the per-element counter, and resident memory measured in a forked child.

#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <cstdio>
#include <fstream>
#include <numbers>

#include "flexdyn/rotations/parameters.hpp"
#include "flexdyn/rotations/so3.hpp"
#include "flexdyn/system/dynamics.hpp"
#include "flexdyn/system/structure.hpp"
#include "support/dynamic_states.hpp"
#include "support/model_builders.hpp"

namespace flexdyn::bench {

/// Length of the cantilevers (m).
inline constexpr double kLength = 1.0;

/// EA, GA, GJ, EI of the order of a steel tube of about 50 mm diameter (N, N m^2).
inline model::Section steel_tube_section() {
  return testing::section_of(2.0e8, 8.0e7, 1.6e4, 2.0e4);
}

/// Nodes on the arc x' = b1 of the constant material curvature (0.3, 0, pi/2) per metre, frames
/// R(s) = exp(s kappa); each chord is the midpoint tangent stretched by 1e-3.
inline system::Poses arc_poses(const system::Structure& s) {
  using system::Vec3;
  system::Poses p = s.initial_poses();
  const int n = s.element_count();
  const Vec3 kappa(0.3, 0.0, std::numbers::pi / 2);
  const double h = kLength / n;
  for (int k = 0; k <= n; ++k) p.r[k] = rotations::exp_so3<double>(Vec3(kappa * (k * h)));
  for (int k = 0; k < n; ++k) {
    const Vec3 tangent = rotations::exp_so3<double>(Vec3(kappa * ((k + 0.5) * h))).col(0);
    p.x[k + 1] = p.x[k] + tangent * (h * 1.001);
  }
  return p;
}

/// The section of assembly_bench.cpp (EA, GA, GJ, EI of a steel tube of about 50 mm diameter)
/// with the inertia of a steel tube of that stiffness (kg/m, kg m): rhoA = rho A, rhoJ = rho J,
/// rhoI = rho I with EA / rhoA = E / rho = 2.1e11 / 7850.
inline model::Section dynamic_section() {
  model::Section s = steel_tube_section();
  const double e_over_rho = 2.1e11 / 7850.0;
  s.rhoA = s.EA / e_over_rho;
  s.rhoI2 = s.rhoI3 = s.EI2 / e_over_rho;
  s.rhoJ = s.rhoI2 + s.rhoI3;
  return s;
}

inline model::Model moving_cantilever(int n, model::RotationParameters p,
                                      model::InertiaModel inertia) {
  model::Model m = testing::straight_cantilever(n, kLength, dynamic_section());
  m.analysis.type = model::AnalysisType::kDynamic;
  m.rotation_parameters = p;
  m.inertia = inertia;
  m.gravity = system::Vec3(0.0, 0.0, -9.81);
  m.loads.push_back(testing::tip_load(n, system::Vec3(0.0, 0.0, -1.0e3),
                                      system::Vec3(0.0, 50.0, 0.0), model::LoadFrame::kNode));
  return m;
}

/// The state vector of system/dynamics.hpp for the arc poses, with velocities of a few m/s
/// and angular velocities of a few rad/s varying along the beam (zero at the clamped node).
inline system::Vector moving_state(const system::DynamicSystem& sys, const system::Poses& poses) {
  const model::Model& m = sys.structure().model();
  system::Vector y;
  sys.initial_state(y);
  const int block = sys.node_block();
  for (int k = 1; k < sys.structure().node_count(); ++k) {
    double* b = y.data() + k * block;
    const double s = m.nodes[k].position.x() / kLength;
    const system::Vec3 u = poses.x[k] - m.nodes[k].position;
    const system::Vec3 v(0.5 * s, 2.0 * std::sin(std::numbers::pi * s), -3.0 * s * s);
    const system::Vec3 omega(0.8 * s, -1.5 * std::cos(2.0 * s), 2.5 * s);
    const system::Mat3 c = m.nodes[k].orientation.transpose() * poses.r[k];  // R = R_base C(p)
    for (int i = 0; i < 3; ++i) {
      b[i] = u(i);
      b[3 + i] = v(i);
      b[6 + i] = omega(i);
    }
    testing::write_rotation_parameters(block, c, b);
  }
  return y;
}

/// Time per element of an n-element benchmark (printed in seconds with an SI prefix).
inline benchmark::Counter per_element(int n) {
  return benchmark::Counter(
      n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// ---- memory --------------------------------------------------------------------------------

inline double resident_mib() {
  long pages_total = 0, pages_resident = 0;
  std::ifstream statm("/proc/self/statm");
  statm >> pages_total >> pages_resident;
  return static_cast<double>(pages_resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) /
         (1024.0 * 1024.0);
}

inline double max_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux: KiB
}

/// Resets this process's resident high-water mark (Linux >= 4.0), so that ru_maxrss is its own
/// peak from now on (a forked child inherits its parent's); false if that failed.
inline bool reset_high_water_mark() {
  bool reset = false;
  if (std::FILE* f = std::fopen("/proc/self/clear_refs", "w")) {
    reset = std::fputs("5", f) >= 0;
    reset = (std::fclose(f) == 0) && reset;
  }
  return reset;
}

/// `measure(report)` run in a forked child, so that the peaks of other benchmarks do not count:
/// the child first frees the heap memory of the parent back to the system (its own is fresh)
/// and resets its high-water mark (report.hwm_reset). The child's report, or a
/// value-initialised one if the child failed. Report: trivially copyable, with a bool hwm_reset.
template <class Report, class Measure>
Report measure_in_child(Measure&& measure) {
  int fds[2];
  if (pipe(fds) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    Report m;
#ifdef __GLIBC__
    malloc_trim(0);
#endif
    m.hwm_reset = reset_high_water_mark();
    measure(m);
    const ssize_t written = write(fds[1], &m, sizeof m);
    _exit(written == static_cast<ssize_t>(sizeof m) ? 0 : 1);
  }
  close(fds[1]);
  Report m;
  const ssize_t got = read(fds[0], &m, sizeof m);
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (got != static_cast<ssize_t>(sizeof m) || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return {};
  return m;
}

/// False (and the benchmark skipped) if the measuring child failed; labels a report whose
/// high-water mark was not reset.
inline bool check_child_report(benchmark::State& state, bool measured, bool hwm_reset) {
  if (!measured) {
    state.SkipWithError("the measuring child failed");
    return false;
  }
  if (!hwm_reset) state.SetLabel("high-water mark not reset: peaks may include the parent's");
  return true;
}

}  // namespace flexdyn::bench
