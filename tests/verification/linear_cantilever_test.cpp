// A cantilever under a small tip load: REFERENCE.md section 3 (grade A). Timoshenko's tip
// deflection P L^3 / (3 EI) + P L / (GA) and tip rotation P L^2 / (2 EI).
//
// The exact discrete answer of the two-node, one-point element (derived here, linear theory):
// the cantilever is statically determinate, so every element carries the exact shear force P
// and, at its Gauss point (the midpoint), the exact moment P (L - x_mid). One-point curvature
// (theta_j - theta_i) / l = M_mid / EI is the midpoint rule for a linear M: the nodal rotations
// are exact, theta(x) = P (L x - x^2 / 2) / EI, and the tip rotation is P L^2 / (2 EI) for any n.
// One-point shear strain (w_j - w_i) / l - (theta_i + theta_j) / 2 = P / GA sums to
// w_tip = P L / GA + (trapezoidal rule of theta over the n elements); the trapezoidal rule of
// the quadratic theta errs by (h^2 / 12) (theta'(L) - theta'(0)) = -h^2 P L / (12 EI), so
//   w_tip(n) = P L^3 / (3 EI) + P L / GA - P L^3 / (12 EI n^2),
// second order, with the exact limit. The relative kinematics linearises to this element.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "verification/verification_helpers.hpp"

namespace flexdyn::verification {
namespace {

constexpr double kLength = 1.0, kEI = 1.0, kGA = 100.0, kEA = 1.0e4;
// Small enough for linear theory: the tip turns by theta = P L^2 / (2 EI) = 5e-6 rad, and the
// geometric (nonlinear) terms change the answer by a relative theta^2 ~ 2.5e-11.
constexpr double kLoad = 1.0e-5;

/// Relative geometric nonlinearity theta^2 ~ 2.5e-11 and round-off of the positions
/// (1e-16 L against a deflection of 3.4e-6 L: 3e-11): 1e-9 leaves a factor 30.
constexpr double kDiscreteTolerance = 1e-9;

double timoshenko_deflection() {
  return kLoad * std::pow(kLength, 3) / (3 * kEI) + kLoad * kLength / kGA;
}
double discrete_deflection(int n) {
  return timoshenko_deflection() - kLoad * std::pow(kLength, 3) / (12 * kEI * n * n);
}
double tip_rotation() {
  return kLoad * kLength * kLength / (2 * kEI);
}

struct TipResult {
  double deflection;
  double rotation;
};

TipResult solve_cantilever(int n) {
  std::ostringstream y;
  y << "analysis: {type: static, steps: 1}\n"
    << "sections:\n  - {id: s, EA: " << num(kEA) << ", GA2: " << num(kGA) << ", GA3: " << num(kGA)
    << ", GJ: 1.0, EI2: " << num(kEI) << ", EI3: " << num(kEI) << "}\n"
    << "nodes:\n  - {id: root, position: [0, 0, 0]}\n"
    << "  - {id: tip, position: [" << num(kLength) << ", 0, 0]}\n"
    << "members:\n  - {id: m, section: s, from: root, to: tip, elements: " << n << "}\n"
    << "supports:\n  - {node: root, fix: all}\n"
    << "loads:\n  - {node: tip, force: [0, " << num(kLoad) << ", 0]}\n"
    << "output: {vtk: false}\n";
  const StaticRun run = solve_yaml(y.str(), "linear_cantilever.yaml");
  const Mat3 r = run.rotation("tip");
  return {run.position("tip").y(), std::atan2(r(1, 0), r(0, 0))};  // rotation about z
}

TEST(LinearCantilever, TipMatchesTheExactDiscreteValueForEveryMesh) {
  for (int n : {1, 2, 8, 16, 32, 64}) {
    const TipResult tip = solve_cantilever(n);
    const double e_w = tip.deflection / discrete_deflection(n) - 1.0;
    const double e_t = tip.rotation / tip_rotation() - 1.0;
    std::printf("  n = %2d: w %.15e (discrete %.15e, rel %.1e), theta rel %.1e\n", n,
                tip.deflection, discrete_deflection(n), e_w, e_t);
    EXPECT_LT(std::abs(e_w), kDiscreteTolerance) << n;
    EXPECT_LT(std::abs(e_t), kDiscreteTolerance) << n;
  }
}

TEST(LinearCantilever, ConvergesAtSecondOrderToTimoshenko) {
  // The discrete error is exactly -P L^3 / (12 EI n^2): the observed order is 2 up to the
  // 1e-11 relative perturbations above, divided by the difference of two meshes (~2e-4 of w):
  // |p - 2| < 1e-4 is far outside round-off yet rules out any other order.
  constexpr double kOrderTolerance = 1e-4;
  // n = 64: the exact discrete error is 1 / (4 n^2 (1 + 3 EI / (GA L^2))) = 5.9e-5 relative.
  constexpr double kFineMeshTolerance = 1e-3;
  const double w8 = solve_cantilever(8).deflection, w16 = solve_cantilever(16).deflection;
  const double w32 = solve_cantilever(32).deflection, w64 = solve_cantilever(64).deflection;
  const double order = std::log2((w16 - w8) / (w32 - w16));
  std::printf("  observed order %.8f; n = 64: %.3e relative to Timoshenko\n", order,
              w64 / timoshenko_deflection() - 1.0);
  EXPECT_NEAR(order, 2.0, kOrderTolerance);
  EXPECT_LT(std::abs(w64 / timoshenko_deflection() - 1.0), kFineMeshTolerance);
  // the deflection converges from below (the one-point element is too stiff in bending)
  EXPECT_LT(w8, w16);
  EXPECT_LT(w32, timoshenko_deflection());
}

}  // namespace
}  // namespace flexdyn::verification
