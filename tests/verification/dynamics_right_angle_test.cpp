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
#include "dynamics_models.hpp"

namespace flexdyn::dynamics_verification {
namespace {

// The published peaks, their tolerances (the digitising uncertainty) and the peak search:
// kRightAnglePeaks and check_right_angle_first_peaks, dynamics_models.hpp.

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
  check_right_angle_first_peaks(run);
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
