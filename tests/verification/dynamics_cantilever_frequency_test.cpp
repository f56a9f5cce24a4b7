// First bending frequency of a slender steel cantilever (REFERENCE.md section 3, grade A):
// omega_1 = 1.875104^2 sqrt(EI / (rhoA L^4)) (Euler-Bernoulli). The beam starts straight with a
// small velocity in the shape of the first mode and vibrates freely; the period of the tip
// displacement (zero crossings) gives the frequency on meshes of 4, 8 and 16 elements, whose
// observed order and Richardson limit are checked against the analytic value.
//
// Euler-Bernoulli neglects shear and rotary inertia: the section has rhoI2 = rhoI3 = 0, and the
// beam is slender (L / r = 100). The Reissner beam keeps its shear flexibility, which lowers
// omega_1 by (Rayleigh's quotient with the shear compliance, first order)
//   d omega / omega = -(1/2) EI / (k G A) int(phi'''^2) / int(phi''^2) = -1.68e-4
// for the first mode phi; the mesh converges to that shear-corrected value, omega_T. The lumped
// element rotary inertia rhoA l0^3 / 12 (paper eq 63) remains and vanishes as l0^2.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dynamics_helpers.hpp"

namespace flexdyn::dynamics_verification {
namespace {

// Steel rod, circular section radius r = 0.01, length L = 1 (SI units).
constexpr double kE = 2.1e11, kNu = 0.3, kRho = 7850.0, kRadius = 0.01, kLength = 1.0;
constexpr double kShearFactor = 0.9;
constexpr double kBetaL = 1.875104;  // REFERENCE.md 3: first root of cos x cosh x + 1 = 0

struct Section {
  double ea, ga, gj, ei, rho_a, rho_j;
};

Section steel_rod() {
  const double g = kE / (2.0 * (1.0 + kNu));
  const double a = M_PI * kRadius * kRadius;
  const double i = M_PI * std::pow(kRadius, 4) / 4.0;
  return {kE * a, kShearFactor * g * a, g * 2.0 * i, kE * i, kRho * a, kRho * 2.0 * i};
}

double euler_bernoulli_omega1() {
  const Section s = steel_rod();
  return kBetaL * kBetaL * std::sqrt(s.ei / (s.rho_a * std::pow(kLength, 4)));
}

/// First cantilever mode phi(x) = cosh bx - cos bx - sigma (sinh bx - sin bx), b = beta / L,
/// sigma = (cosh bL + cos bL) / (sinh bL + sin bL); phi(L) = 2. Returns {phi, phi'}.
std::pair<double, double> mode1(double x) {
  const double b = kBetaL / kLength, bl = kBetaL;
  const double sigma = (std::cosh(bl) + std::cos(bl)) / (std::sinh(bl) + std::sin(bl));
  const double bx = b * x;
  return {std::cosh(bx) - std::cos(bx) - sigma * (std::sinh(bx) - std::sin(bx)),
          b * (std::sinh(bx) + std::sin(bx) - sigma * (std::cosh(bx) - std::cos(bx)))};
}

/// First-order shear correction of omega_1 (relative), from Rayleigh's quotient: the shear
/// force V = -EI phi''' adds the compliance int V^2 / (k G A) to int M^2 / EI, so
/// d omega / omega = -(1/2) (EI / kGA) int phi'''^2 / int phi''^2 (midpoint rule, 4000 points).
double shear_correction() {
  const Section s = steel_rod();
  const double b = kBetaL / kLength, bl = kBetaL;
  const double sigma = (std::cosh(bl) + std::cos(bl)) / (std::sinh(bl) + std::sin(bl));
  constexpr int kPoints = 4000;
  double i2 = 0.0, i3 = 0.0;
  for (int k = 0; k < kPoints; ++k) {
    const double bx = b * kLength * (k + 0.5) / kPoints;
    const double d2 =
        b * b * (std::cosh(bx) + std::cos(bx) - sigma * (std::sinh(bx) + std::sin(bx)));
    const double d3 =
        b * b * b * (std::sinh(bx) - std::sin(bx) - sigma * (std::cosh(bx) + std::cos(bx)));
    i2 += d2 * d2;
    i3 += d3 * d3;
  }
  return -0.5 * s.ei / s.ga * i3 / i2;
}

/// Cantilever along x, clamped at x = 0, bending in the x-z plane: node velocities
/// v_z = v0 phi(x), angular velocities w_y = -v0 phi'(x) (a slope dw/dx turns x towards z,
/// a rotation about -y). Tip amplitude v0 phi(L) / omega_1 = 1.1e-4 L: linear response
/// (the nonlinear frequency shift goes with the amplitude squared, ~1e-8).
std::string cantilever_yaml(int elements, double t_end, double every, double rho_i = 0.0,
                            const std::string& lumping = "paper") {
  const Section s = steel_rod();
  constexpr double kV0 = 0.005;
  std::ostringstream y;
  y << "title: steel cantilever, first bending mode, " << elements << " elements\n"
    << "analysis: {type: dynamic, t_end: " << num(t_end) << ", rtol: 1.0e-6, atol: 1.0e-10}\n"
    << "formulation: {rotary_inertia: " << lumping << "}\n"
    << "sections:\n"
    << "  - {id: rod, EA: " << num(s.ea) << ", GA2: " << num(s.ga) << ", GA3: " << num(s.ga)
    << ", GJ: " << num(s.gj) << ", EI2: " << num(s.ei) << ", EI3: " << num(s.ei)
    << ", rhoA: " << num(s.rho_a) << ", rhoJ: " << num(s.rho_j) << ", rhoI2: " << num(rho_i)
    << ", rhoI3: " << num(rho_i) << "}\n"
    << "nodes:\n";
  for (int k = 0; k <= elements; ++k) {
    const double x = kLength * k / elements;
    const auto [phi, dphi] = mode1(x);
    y << "  - {id: n" << k << ", position: " << vec(Vec3(x, 0, 0))
      << ", velocity: " << vec(Vec3(0, 0, kV0 * phi))
      << ", angular_velocity: " << vec(Vec3(0, -kV0 * dphi, 0)) << "}\n";
  }
  y << "beams:\n";
  for (int k = 0; k < elements; ++k)
    y << "  - {id: b" << k << ", nodes: [n" << k << ", n" << k + 1
      << "], section: rod, e2: [0, 1, 0]}\n";
  y << "supports:\n  - {node: n0, fix: all}\n"
    << "output: {every: " << num(every) << ", elements: none, vtk: false}\n";
  return y.str();
}

struct Measured {
  double omega;
  double seconds;
  long steps;
};

/// The frequency from the zero crossings of the tip displacement u_z (it starts at zero with its
/// largest velocity, so t = 0 is the first crossing): the half period from the least-squares
/// slope of the crossing times against their index. One period and a bit (crossings at 0, T/2,
/// T) keeps the run short: the stable explicit step of the 16-element steel beam is ~1e-6 s.
Measured measure_omega1(int elements, double rho_i = 0.0, const std::string& lumping = "paper") {
  const double omega_eb = euler_bernoulli_omega1();
  const double period = 2.0 * M_PI / omega_eb;
  constexpr double kPeriods = 1.15;
  const DynamicRun run =
      integrate_yaml(cantilever_yaml(elements, kPeriods * period, period / 200.0, rho_i, lumping),
                     "cantilever.yaml");
  EXPECT_TRUE(run.report.ok) << run.report.message;
  const int tip = run.node("n" + std::to_string(elements));
  std::vector<double> t, w;
  for (std::size_t k = 0; k < run.size(); ++k) {
    t.push_back(run.time(k));
    w.push_back(run.frames[k].nodes[tip].displacement.z());
  }
  std::vector<double> crossings = zero_crossings(t, w);
  crossings.insert(crossings.begin(), 0.0);
  EXPECT_EQ(crossings.size(), 3u);
  std::vector<double> index;
  for (std::size_t i = 0; i < crossings.size(); ++i) index.push_back(static_cast<double>(i));
  const double half_period = slope(index, crossings);
  return {M_PI / half_period, run.seconds, run.report.steps};
}

TEST(DynamicsCantilever, FirstBendingFrequencyConvergesToEulerBernoulli) {
  const double omega_eb = euler_bernoulli_omega1();
  const double shear = shear_correction();
  const double omega_t = omega_eb * (1.0 + shear);  // the limit of the shear-flexible model
  const Measured m4 = measure_omega1(4);
  const Measured m8 = measure_omega1(8);
  const Measured m16 = measure_omega1(16);
  // observed order from the three meshes (no reference needed): log2 of the ratio of successive
  // differences
  const double order = std::log2((m8.omega - m4.omega) / (m16.omega - m8.omega));
  // Richardson extrapolation with the theoretical order 2 (two-node elements, lumped mass:
  // frequency error O(l0^2)) and with the observed one; their difference measures the higher
  // terms of the error expansion: the uncertainty of the limit
  const auto extrapolate = [&](double p) {
    return m16.omega + (m16.omega - m8.omega) / (std::pow(2.0, p) - 1.0);
  };
  const double limit = extrapolate(2.0);
  const double limit_uncertainty = std::abs(extrapolate(order) - limit);
  const double richardson_error = std::abs(m16.omega - m8.omega) / (std::pow(2.0, order) - 1.0);
  std::printf(
      "[measured] cantilever omega_1: EB %.6f, shear-corrected %.6f (%.2e); vs EB: 4 el "
      "%.6f (%.2e), 8 el %.6f (%.2e), 16 el %.6f (%.2e); observed order %.3f; limit "
      "%.6f (%.2e vs EB, %.2e vs shear-corrected, uncertainty %.1e); steps %ld %ld %ld; "
      "%.2f %.2f %.2f s\n",
      omega_eb, omega_t, shear, m4.omega, m4.omega / omega_eb - 1, m8.omega,
      m8.omega / omega_eb - 1, m16.omega, m16.omega / omega_eb - 1, order, limit,
      limit / omega_eb - 1, limit / omega_t - 1, limit_uncertainty / omega_t, m4.steps, m8.steps,
      m16.steps, m4.seconds, m8.seconds, m16.seconds);
  constexpr double kOrderLow = 1.7, kOrderHigh = 2.3;
  EXPECT_GT(order, kOrderLow);
  EXPECT_LT(order, kOrderHigh);
  // the finest mesh is within its own Richardson error estimate (1.5 x for the higher terms)
  EXPECT_LT(std::abs(m16.omega - omega_t), 1.5 * richardson_error);
  // the extrapolated limit agrees with the shear-corrected Euler-Bernoulli frequency within its
  // uncertainty, and with Euler-Bernoulli itself within that plus the shear correction
  EXPECT_LT(std::abs(limit - omega_t), limit_uncertainty);
  EXPECT_LT(std::abs(limit - omega_eb), limit_uncertainty + std::abs(shear) * omega_eb);
}

/// First-order rotary-inertia correction of omega_1 (relative), Rayleigh's quotient: the
/// section's rotary inertia rhoI adds int rhoI phi'^2 to the kinetic int rhoA phi^2, so
/// d omega / omega = -(1/2) (rhoI / rhoA) int phi'^2 / int phi^2 (midpoint rule, 4000 points).
double rotary_correction(double rho_i) {
  constexpr int kPoints = 4000;
  double i0 = 0.0, i1 = 0.0;
  for (int k = 0; k < kPoints; ++k) {
    const auto [phi, dphi] = mode1(kLength * (k + 0.5) / kPoints);
    i0 += phi * phi;
    i1 += dphi * dphi;
  }
  return -0.5 * rho_i / steel_rod().rho_a * i1 / i0;
}

// The two lumpings of `formulation: rotary_inertia` on the same rod with its physical rotary
// inertia rhoI = rho I: `paper` lumps rhoI l0 / 2 + rhoA l0^3 / 24 at each node (eq 63),
// `section` rhoI l0 / 2 alone. The extra rhoA l0^3 / 12 is a lumping error that vanishes as
// l0^2; both converge at order 2 to the frequency with shear and rotary inertia, and the
// section lumping is the closer on every mesh (measured 40 % smaller errors). Its rotary
// inertia is smaller, so its rotational modes are faster: the explicit run takes 3.6 times the
// steps at 16 elements and 14 times at 4 (docs/dynamics.md, "Inertia models").
TEST(DynamicsCantilever, SectionRotaryInertiaLumpingIsTheMoreAccurate) {
  const Section rod = steel_rod();
  const double rho_i = rod.rho_j / 2.0;  // rho I, I = pi r^4 / 4
  const double omega_eb = euler_bernoulli_omega1();
  const double limit = omega_eb * (1.0 + shear_correction() + rotary_correction(rho_i));
  double errors[2][3];
  const char* names[2] = {"paper", "section"};
  for (int l = 0; l < 2; ++l) {
    const Measured m4 = measure_omega1(4, rho_i, names[l]);
    const Measured m8 = measure_omega1(8, rho_i, names[l]);
    const Measured m16 = measure_omega1(16, rho_i, names[l]);
    errors[l][0] = m4.omega / limit - 1.0;
    errors[l][1] = m8.omega / limit - 1.0;
    errors[l][2] = m16.omega / limit - 1.0;
    const double order = std::log2((m8.omega - m4.omega) / (m16.omega - m8.omega));
    std::printf(
        "[measured] rotary_inertia %s: omega_1 vs the shear and rotary-inertia corrected %.6f: "
        "4 el %.2e, 8 el %.2e, 16 el %.2e; observed order %.3f; steps %ld %ld %ld, %.2f s\n",
        names[l], limit, errors[l][0], errors[l][1], errors[l][2], order, m4.steps, m8.steps,
        m16.steps, m4.seconds + m8.seconds + m16.seconds);
    EXPECT_GT(order, 1.7) << names[l];
    EXPECT_LT(order, 2.3) << names[l];
  }
  for (int k = 0; k < 3; ++k)
    EXPECT_LT(std::abs(errors[1][k]), std::abs(errors[0][k])) << "mesh " << (4 << k);
}

}  // namespace
}  // namespace flexdyn::dynamics_verification
