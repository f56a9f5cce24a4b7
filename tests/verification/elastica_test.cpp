// The post-buckled cantilever column against Euler's elastica (analytic, grade A; the classical
// solution, e.g. Timoshenko & Gere, Theory of Elastic Stability, section 2.7).
//
// A column of length L along x, clamped at the base, a dead compressive load P at the free end.
// A perfectly axial load leaves the straight state an equilibrium for every P, and Newton stays
// on it past the buckling load: with a lateral perturbation of 1e-4 P the column still returns
// near-straight at P = 1.15 P_cr (tip at y = -6e-4 L, the unstable branch; measured, 20 and 50
// load steps). So the load is inclined by beta = 0.01 rad (a lateral component P sin beta ~
// 1e-2 P), which keeps the column on its stable bent branch, and the comparison is with the
// exact elastica of the inclined load, so the perturbation costs no accuracy:
//
// theta(s) = angle of the tangent from e (force = -P e), theta(0) = beta at the clamp, the tip
// angle alpha, k = sin(alpha / 2), lambda = sqrt(P / EI). EI theta'' = -P sin theta with
// theta'(L) = 0 integrates (sin(theta / 2) = k sin(phi)) to
//   lambda L = K(k) - F(phi0, k),                     sin(phi0) = sin(beta / 2) / k,
//   tip along e:      X = 2 (E(k) - E(phi0, k)) / lambda - L,
//   tip across e:     Y = 2 k cos(phi0) / lambda,
// which for beta = 0 is the axial case: lambda L = K(k), X = 2 E(k) / lambda - L, Y = 2 k / lambda.
// Given alpha, these give P and the tip; alpha is the tip rotation from the load line.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "verification/verification_helpers.hpp"

namespace flexdyn::verification {
namespace {

constexpr double kLength = 1.0, kEI = 1.0;
// EA = GA = 1e6 EI / L^2: the inextensible elastica is approximated to P / EA ~ 5e-6 of L, under
// 1 % of the 32-element discretisation error (6e-4 L).
constexpr double kAxialShear = 1.0e6;
constexpr double kInclination = 0.01;  // beta, rad
constexpr int kSteps = 20;

struct Elastica {
  double load;  // P
  Vec3 tip;     // global: x along the column, y lateral (toward the load's lateral part)
  Vec3 force;   // the applied force, global
};

/// The exact elastica for a tip angle alpha (from the load line) and inclination beta.
Elastica elastica(double alpha, double beta) {
  const double k = std::sin(alpha / 2);
  const double phi0 = std::asin(std::sin(beta / 2) / k);
  const double lambda = (std::comp_ellint_1(k) - std::ellint_1(k, phi0)) / kLength;
  const double along = 2 * (std::comp_ellint_2(k) - std::ellint_2(k, phi0)) / lambda - kLength;
  const double across = 2 * k * std::cos(phi0) / lambda;
  // e = (cos beta, -sin beta): the clamp tangent x is at +beta from e; e_perp = (sin b, cos b)
  const Vec3 e(std::cos(beta), -std::sin(beta), 0), e_perp(std::sin(beta), std::cos(beta), 0);
  const double p = lambda * lambda * kEI;
  return {p, along * e + across * e_perp, -p * e};
}

Vec3 solve_column(const Elastica& exact, int n) {
  std::ostringstream y;
  y << "analysis: {type: static, steps: " << kSteps << "}\n"
    << "sections:\n  - {id: s, EA: " << num(kAxialShear) << ", GA2: " << num(kAxialShear)
    << ", GA3: " << num(kAxialShear) << ", GJ: " << num(kEI) << ", EI2: " << num(kEI)
    << ", EI3: " << num(kEI) << "}\n"
    << "nodes:\n  - {id: base, position: [0, 0, 0]}\n"
    << "  - {id: tip, position: [" << num(kLength) << ", 0, 0]}\n"
    << "members:\n  - {id: m, section: s, from: base, to: tip, elements: " << n << "}\n"
    << "supports:\n  - {node: base, fix: all}\n"
    << "loads:\n  - {node: tip, force: " << vec(exact.force) << "}\n"
    << "output: {vtk: false}\n";
  const StaticRun run = solve_yaml(y.str(), "elastica.yaml");
  return run.position("tip");
}

// The formulas above against the textbook axial case (beta = 0) and the buckling load: at
// alpha -> 0, P -> pi^2 EI / (4 L^2).
TEST(Elastica, AnalyticSolutionReducesToTheAxialCase) {
  constexpr double kTolerance = 1e-14;  // the same elliptic integrals, round-off only
  const double alpha = M_PI / 3, k = std::sin(alpha / 2);
  const Elastica e = elastica(alpha, 0.0);
  const double lambda = std::comp_ellint_1(k) / kLength;
  EXPECT_NEAR(e.load, lambda * lambda * kEI, kTolerance * e.load);
  EXPECT_NEAR(e.tip.x(), 2 * std::comp_ellint_2(k) / lambda - kLength, kTolerance);
  EXPECT_NEAR(e.tip.y(), 2 * k / lambda, kTolerance);
  constexpr double kSmallAngleTolerance = 1e-6;  // P(alpha) = P_cr (1 + alpha^2 / 8 + ...)
  EXPECT_NEAR(elastica(1e-3, 0.0).load / (M_PI * M_PI / 4), 1.0, kSmallAngleTolerance);
}

TEST(Elastica, PostBuckledTipConvergesAtSecondOrderToTheExactElastica) {
  constexpr double kOrderLow = 1.7, kOrderHigh = 2.3;  // one-point element: O(h^2)
  // Roache's safety factor: the Richardson estimate |x32 - x16| / 3 times 1.25 bounds the
  // true 32-element error.
  constexpr double kGciSafetyFactor = 1.25;
  // Richardson extrapolation with order 2 removes the h^2 term; what is left (higher order
  // terms and the model error P / EA) must be small beside it: under 10 % of the 32-element
  // error shows the error really is C h^2.
  constexpr double kRemainderFraction = 0.1;
  for (double alpha_deg : {60.0, 120.0}) {
    const Elastica exact = elastica(alpha_deg * M_PI / 180, kInclination);
    const Vec3 x16 = solve_column(exact, 16), x32 = solve_column(exact, 32),
               x64 = solve_column(exact, 64);
    const double e16 = (x16 - exact.tip).norm(), e32 = (x32 - exact.tip).norm(),
                 e64 = (x64 - exact.tip).norm();
    const double p1 = std::log2(e16 / e32), p2 = std::log2(e32 / e64);
    const Vec3 extrapolated = richardson(x16, x32, 2.0);
    const double remainder = (extrapolated - exact.tip).norm();
    std::printf(
        "  alpha %3.0f deg: P = %.6f EI/L^2, exact tip (%.8f, %.8f); 32 elements "
        "(%.8f, %.8f); errors 16/32/64: %.3e %.3e %.3e L, orders %.3f %.3f; "
        "Richardson 16/32: %.2e L\n",
        alpha_deg, exact.load, exact.tip.x(), exact.tip.y(), x32.x(), x32.y(), e16, e32, e64, p1,
        p2, remainder);
    EXPECT_GE(p1, kOrderLow) << alpha_deg;
    EXPECT_LE(p1, kOrderHigh) << alpha_deg;
    EXPECT_GE(p2, kOrderLow) << alpha_deg;
    EXPECT_LE(p2, kOrderHigh) << alpha_deg;
    EXPECT_LE(e32, kGciSafetyFactor * richardson_error(x16, x32, 2.0)) << alpha_deg;
    EXPECT_LT(remainder, kRemainderFraction * e32) << alpha_deg;
    // on the bent branch: the tip has swung to the side of the lateral load component
    EXPECT_GT(x32.y(), 0.5 * exact.tip.y()) << alpha_deg;
  }
}

}  // namespace
}  // namespace flexdyn::verification
