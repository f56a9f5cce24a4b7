// Right-angle cantilever under an out-of-plane pulse (Simo & Vu-Quoc 1988, CMAME 66;
// REFERENCE.md section 6, grade C): models_dynamic/right_angle_cantilever.yaml, data exactly as
// REFERENCE.md, 10 elements per leg. The first maximum and first minimum of the out-of-plane
// displacement u_z of the free tip and of the elbow against the published curves as digitised
// by others, whose uncertainty REFERENCE.md gives as about +-0.5 in amplitude and +-1 s in time:
// those are the tolerances.
//
// Set FLEXDYN_LONG_TESTS=1 to add the run with 20 elements per leg (about 4 times the cost),
// for the convergence note in docs/dynamics.md.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "dynamics_helpers.hpp"

namespace flexdyn::dynamics_verification {
namespace {

struct Peak {
  const char* what;
  const char* node;
  double sign;
  double value, time;  // REFERENCE.md section 6
};

const Peak kPeaks[] = {
    {"tip first maximum", "tip", +1, 8.29, 7.7},
    {"tip first minimum", "tip", -1, -9.67, 16.0},
    {"elbow first maximum", "elbow", +1, 5.50, 3.05},
    {"elbow first minimum", "elbow", -1, -3.87, 10.8},
};

// Digitising uncertainty of the published figures (REFERENCE.md section 6).
constexpr double kAmplitudeTolerance = 0.5;
constexpr double kTimeTolerance = 1.0;
// Peak search: a peak is the extreme within +-1.5 s (the main peaks are >= 3 s apart) and
// larger than 1 (the pulse's early high-frequency ripple is far smaller).
constexpr double kPeakWindow = 1.5, kPeakThreshold = 1.0;

std::string model_text(int elements_per_leg) {
  std::string text = read_text(dynamic_model_path("right_angle_cantilever.yaml"));
  if (elements_per_leg != 10) {
    const std::string from = "elements: 10,",
                      to = "elements: " + std::to_string(elements_per_leg) + ",";
    for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at))
      text.replace(at, from.size(), to);
  }
  return text;
}

void check_peaks(int elements_per_leg) {
  const DynamicRun run =
      integrate_yaml(model_text(elements_per_leg), "right_angle_cantilever.yaml");
  ASSERT_TRUE(run.report.ok) << run.report.message;
  std::printf("[measured] right-angle cantilever, %d elements per leg (%ld steps, %.2f s):\n",
              elements_per_leg, run.report.steps, run.seconds);
  for (const Peak& p : kPeaks) {
    const int n = run.node(p.node);
    std::vector<double> t, uz;
    for (std::size_t k = 0; k < run.size(); ++k) {
      t.push_back(run.time(k));
      uz.push_back(run.frames[k].nodes[n].displacement.z());
    }
    const auto [time, value] = first_peak(t, uz, p.sign, kPeakWindow, kPeakThreshold);
    std::printf("  %-20s %+7.3f at t = %6.3f   (published %+5.2f at %5.2f)\n", p.what, value, time,
                p.value, p.time);
    EXPECT_NEAR(value, p.value, kAmplitudeTolerance) << p.what;
    EXPECT_NEAR(time, p.time, kTimeTolerance) << p.what;
  }
}

TEST(DynamicsRightAngleCantilever, FirstPeaksMatchSimoVuQuoc) {
  check_peaks(10);
}

TEST(DynamicsRightAngleCantilever, FirstPeaksMatchSimoVuQuocFinerMesh) {
  if (std::getenv("FLEXDYN_LONG_TESTS") == nullptr)
    GTEST_SKIP() << "set FLEXDYN_LONG_TESTS=1 for the 20-elements-per-leg run";
  check_peaks(20);
}

}  // namespace
}  // namespace flexdyn::dynamics_verification
