// `rotations: {parameters: switching}` on a flexible structure (the paper's section 6 scheme:
// each node's total Rodrigues vector, switched to Euler parameters near 180 degrees and back):
// a free beam of four elements, spinning about an axis across it with a slow wobble about its
// own axis, through three full turns. Every node passes 180 degrees three times, so the
// parameters of every node switch again and again; the motion must be the one of the re-based
// Rodrigues vectors and of the Euler parameters within the integration error (MODEL_FORMAT.md:
// the same answer within solver tolerance through any number of full turns), and summary.json
// reports the switches.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dynamics_helpers.hpp"

namespace flexdyn::dynamics_verification {
namespace {

constexpr double kLength = 1.0, kSpin = 2.0 * M_PI, kWobble = 0.5;  // rad per time unit
constexpr double kTEnd = 3.0;                                       // three turns
constexpr int kElements = 4;

/// Rigid initial motion about the centre (0.5, 0, 0): omega = (kWobble, 0, kSpin) in the node
/// axes (= global at t = 0), v = omega x (x - centre).
std::string tumbling_beam_yaml(const std::string& parameters, double rtol) {
  const Vec3 omega(kWobble, 0.0, kSpin), centre(0.5 * kLength, 0.0, 0.0);
  std::ostringstream y;
  y << "title: tumbling free beam\n"
    << "analysis: {type: dynamic, t_end: " << num(kTEnd) << ", rtol: " << num(rtol)
    << ", atol: " << num(1e-3 * rtol) << "}\n"
    << "rotations: {parameters: " << parameters << "}\n"
    << "sections:\n  - {id: s, EA: 1.0e4, GA2: 1.0e4, GA3: 1.0e4, GJ: 50, EI2: 50, EI3: 50, "
       "rhoA: 1.0, rhoJ: 0.02, rhoI2: 0.01, rhoI3: 0.01}\n"
    << "nodes:\n";
  for (int k = 0; k <= kElements; ++k) {
    const Vec3 x(kLength * k / kElements, 0.0, 0.0);
    y << "  - {id: n" << k << ", position: " << vec(x)
      << ", velocity: " << vec(omega.cross(x - centre)) << ", angular_velocity: " << vec(omega)
      << "}\n";
  }
  y << "beams:\n";
  for (int k = 0; k < kElements; ++k)
    y << "  - {id: b" << k << ", nodes: [n" << k << ", n" << k + 1 << "], section: s}\n";
  y << "output: {every: 0.01, vtk: false}\n";
  return y.str();
}

/// Largest distance of node positions and rotations between two runs, over all outputs.
std::pair<double, double> difference(const DynamicRun& a, const DynamicRun& b) {
  double dx = 0.0, dr = 0.0;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k)
    for (int n = 0; n <= kElements; ++n) {
      dx = std::max(dx, (a.position(k, n) - b.position(k, n)).norm());
      dr = std::max(dr, rotation_distance(a.rotation(k, n), b.rotation(k, n)));
    }
  return {dx, dr};
}

TEST(DynamicsSwitching, TumblingBeamMatchesRebasedRodriguesAndEuler) {
  constexpr double kRtol = 1e-9;
  const DynamicRun sw = integrate_yaml(tumbling_beam_yaml("switching", kRtol), "sw.yaml");
  const DynamicRun sw10 = integrate_yaml(tumbling_beam_yaml("switching", kRtol / 10), "sw10.yaml");
  const DynamicRun rod = integrate_yaml(tumbling_beam_yaml("rodrigues", kRtol), "rod.yaml");
  const DynamicRun rod10 =
      integrate_yaml(tumbling_beam_yaml("rodrigues", kRtol / 10), "rod10.yaml");
  const DynamicRun eul = integrate_yaml(tumbling_beam_yaml("euler", kRtol), "eul.yaml");
  const DynamicRun eul10 = integrate_yaml(tumbling_beam_yaml("euler", kRtol / 10), "eul10.yaml");
  ASSERT_TRUE(sw.report.ok && sw10.report.ok && rod.report.ok && rod10.report.ok && eul.report.ok &&
              eul10.report.ok)
      << sw.report.message;
  ASSERT_EQ(sw.size(), eul.size());
  const auto [ex_sw, er_sw] = difference(sw, sw10);
  const auto [ex_rod, er_rod] = difference(rod, rod10);
  const auto [ex_eul, er_eul] = difference(eul, eul10);
  const auto [dx_rod, dr_rod] = difference(sw, rod);
  const auto [dx_eul, dr_eul] = difference(sw, eul);
  std::printf(
      "[measured] tumbling beam, rtol %g: %ld switches (%d nodes, 3 turns), %ld steps; vs "
      "rodrigues %.2e L %.2e rad; vs euler %.2e L %.2e rad; error estimates switching %.2e "
      "%.2e, rodrigues %.2e %.2e, euler %.2e %.2e\n",
      kRtol, sw.report.parameter_switches, kElements + 1, sw.report.steps, dx_rod, dr_rod, dx_eul,
      dr_eul, ex_sw, er_sw, ex_rod, er_rod, ex_eul, er_eul);
  // three passes of 180 degrees per node: a switch to Euler parameters before each, one back
  // to the Rodrigues vector after each
  EXPECT_GE(sw.report.parameter_switches, 2 * 3 * (kElements + 1) - (kElements + 1));
  EXPECT_EQ(sw.report.rebases, 0);
  EXPECT_EQ(rod.report.parameter_switches, 0);
  // within twice the sum of the runs' estimated errors (rtol against rtol / 10)
  constexpr double kEstimateSafety = 2.0;
  EXPECT_LT(dx_rod, kEstimateSafety * (ex_sw + ex_rod));
  EXPECT_LT(dr_rod, kEstimateSafety * (er_sw + er_rod));
  EXPECT_LT(dx_eul, kEstimateSafety * (ex_sw + ex_eul));
  EXPECT_LT(dr_eul, kEstimateSafety * (er_sw + er_eul));
  // and the level is the tolerance's: the run is 3 turns long, the state of order 1
  constexpr double kAgreement = 1e-5;
  EXPECT_LT(dx_eul, kAgreement * kLength);
  EXPECT_LT(dr_eul, kAgreement);
}

}  // namespace
}  // namespace flexdyn::dynamics_verification
