// Natural frequencies of straight beams (`analysis: {type: modal}`) against Timoshenko beam
// theory: a slender and a stocky clamped-free beam and a free-free beam, each run through the
// program (flexdyn run, modes.csv) on refined meshes.
//
// The reference is Timoshenko's beam with shear and rotary inertia (S. P. Timoshenko, Phil. Mag.
// 41, 1921, 744-746), the model flexdyn's Reissner beam linearizes to:
//   kGA (w'' - psi') + rhoA omega^2 w = 0,   EI psi'' + kGA (w' - psi) + rhoI omega^2 psi = 0,
// solved here exactly: the first-order system y' = A(omega) y in the deflection, the rotation,
// the bending moment and the shear force has the transfer matrix exp(A), and the end conditions
// (clamped w = psi = 0; free M = Q = 0) turn into a 2 x 2 determinant whose roots in omega are
// the frequencies (T. C. Huang, J. Appl. Mech. 28, 1961, 579-584: the same equations and end
// conditions). For
// the clamped-free beam Huang's closed-form frequency equation is evaluated too, and the two
// references are checked against each other. The sections use `rotary_inertia: section`: the
// lumped rotary inertia is the section's rhoI l0 / 2 per node, Timoshenko's rhoI (the default
// lumping adds rhoA l0^3 / 12 per element, which vanishes with the mesh but would be a second
// discretisation error on top of the lumped mass).
//
// Euler-Bernoulli's beta_n L (REFERENCE.md 3; the roots of cos x cosh x = -1 and = 1, as
// tabulated by Blevins, Formulas for natural frequency and mode shape, 1979) are printed beside:
// f = (beta L)^2 sqrt(EI / (rhoA L^4)) / (2 pi).

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "verification/dynamics_helpers.hpp"
#include "verification/verification_helpers.hpp"

namespace flexdyn::verification {
namespace {

namespace dv = dynamics_verification;

// Steel (SI units); the shear factor 0.9 of a solid circle is given in the model.
constexpr double kE = 2.1e11, kNu = 0.3, kRho = 7850.0, kShearFactor = 0.9;

// Euler-Bernoulli roots: cos x cosh x = -1 (clamped-free), cos x cosh x = 1 (free-free).
constexpr double kClampedFreeBetaL[] = {1.875104, 4.694091, 7.854757, 10.995541};
constexpr double kFreeFreeBetaL[] = {4.730041, 7.853205, 10.995608};

/// Timoshenko beam data of a solid steel circle of radius r.
struct Beam {
  double ei, kga, rho_a, rho_i, length;
};

Beam steel_circle(double radius, double length) {
  const double a = M_PI * radius * radius, i = M_PI * std::pow(radius, 4) / 4.0;
  return {kE * i, kShearFactor * kE / (2.0 * (1.0 + kNu)) * a, kRho * a, kRho * i, length};
}

double euler_bernoulli_frequency(const Beam& b, double beta_l) {
  return beta_l * beta_l * std::sqrt(b.ei / (b.rho_a * std::pow(b.length, 4))) / (2.0 * M_PI);
}

/// exp(A) of y' = A y in xi = x / L for the dimensionless state y = (w / L, psi, M L / EI,
/// Q L^2 / EI), bending moment M = EI psi' and shear force Q = kGA (w' - psi):
///   w' = psi + s^2 q,  psi' = m,  m' = -q - b^2 r^2 psi,  q' = -b^2 w,
/// b^2 = rhoA L^4 omega^2 / EI, r^2 = rhoI / (rhoA L^2), s^2 = EI / (kGA L^2). (In the
/// variables (w, w', psi, psi') A holds kGA / EI ~ 1e4 beside 1 and exp loses 1e-7 of omega.)
Eigen::Matrix4d transfer_matrix(const Beam& b, double omega) {
  const double b2 = b.rho_a * std::pow(b.length, 4) * omega * omega / b.ei;
  const double r2 = b.rho_i / (b.rho_a * b.length * b.length);
  const double s2 = b.ei / (b.kga * b.length * b.length);
  Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
  a(0, 1) = 1.0;
  a(0, 3) = s2;
  a(1, 2) = 1.0;
  a(2, 1) = -b2 * r2;
  a(2, 3) = -1.0;
  a(3, 0) = -b2;
  return a.exp();
}

/// Clamped at 0 (w = psi = 0: y0 = (0, 0, M0, Q0)), free at L (M = Q = 0).
double clamped_free_determinant(const Beam& b, double omega) {
  const Eigen::Matrix4d t = transfer_matrix(b, omega);
  return t(2, 2) * t(3, 3) - t(2, 3) * t(3, 2);
}

/// Free at both ends: y0 = (w0, psi0, 0, 0), M = Q = 0 at L.
double free_free_determinant(const Beam& b, double omega) {
  const Eigen::Matrix4d t = transfer_matrix(b, omega);
  return t(2, 0) * t(3, 1) - t(2, 1) * t(3, 0);
}

/// Huang (1961), clamped-free frequency equation, with b^2 = rhoA L^4 omega^2 / EI,
/// r^2 = I / (A L^2), s^2 = EI / (kGA L^2) (valid below b r s = 1, the second spectrum):
///   2 + [b^2 (r^2 - s^2)^2 + 2] cosh(b alpha) cos(b beta)
///     - b (r^2 + s^2) / sqrt(1 - b^2 r^2 s^2) sinh(b alpha) sin(b beta) = 0,
///   (alpha, beta) = sqrt((-+(r^2 + s^2) + sqrt((r^2 - s^2)^2 + 4 / b^2)) / 2).
double huang_clamped_free(const Beam& b, double omega) {
  const double b2 = b.rho_a * std::pow(b.length, 4) * omega * omega / b.ei, bb = std::sqrt(b2);
  const double r2 = b.rho_i / (b.rho_a * b.length * b.length);
  const double s2 = b.ei / (b.kga * b.length * b.length);
  const double root = std::sqrt((r2 - s2) * (r2 - s2) + 4.0 / b2);
  const double alpha = std::sqrt(0.5 * (root - (r2 + s2))),
               beta = std::sqrt(0.5 * (root + r2 + s2));
  return 2.0 + (b2 * (r2 - s2) * (r2 - s2) + 2.0) * std::cosh(bb * alpha) * std::cos(bb * beta) -
         bb * (r2 + s2) / std::sqrt(1.0 - b2 * r2 * s2) * std::sinh(bb * alpha) *
             std::sin(bb * beta);
}

/// The first `count` roots (as frequencies, Hz) of f(omega) above omega_low: sign changes on a
/// grid of `grid` points per Euler-Bernoulli omega_1, each bisected to round-off.
std::vector<double> frequency_roots(const std::function<double(double)>& f, double omega_eb1,
                                    int count, double omega_low) {
  constexpr int kGrid = 400;
  std::vector<double> out;
  const double step = omega_eb1 / kGrid;
  double a = omega_low, fa = f(a);
  for (int k = 1; static_cast<int>(out.size()) < count && k < 1000 * kGrid; ++k) {
    const double b = omega_low + k * step, fb = f(b);
    if ((fa < 0.0) != (fb < 0.0)) {
      double lo = a, hi = b, flo = fa;
      for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
        const double mid = 0.5 * (lo + hi), fm = f(mid);
        if ((fm < 0.0) == (flo < 0.0)) {
          lo = mid;
          flo = fm;
        } else {
          hi = mid;
        }
      }
      out.push_back(0.5 * (lo + hi) / (2.0 * M_PI));
    }
    a = b;
    fa = fb;
  }
  return out;
}

std::vector<double> timoshenko_clamped_free(const Beam& b, int count) {
  const double w1 = 2.0 * M_PI * euler_bernoulli_frequency(b, kClampedFreeBetaL[0]);
  return frequency_roots([&](double w) { return clamped_free_determinant(b, w); }, w1, count,
                         0.01 * w1);
}

/// The free-free determinant vanishes at omega = 0 too (rigid motion): the scan starts at
/// 0.5 omega_1 of the clamped-free beam, below the first free-free root (22.4 / 3.52 times it).
std::vector<double> timoshenko_free_free(const Beam& b, int count) {
  const double w1 = 2.0 * M_PI * euler_bernoulli_frequency(b, kClampedFreeBetaL[0]);
  return frequency_roots([&](double w) { return free_free_determinant(b, w); }, w1, count,
                         0.5 * w1);
}

/// The beam along x from the origin, `elements` elements; supports: "" (free-free), or the
/// root clamped and, with `planar`, every node held to bending in the x-z plane (ux uy rx rz
/// fixed: the axial, torsional and y-bending modes removed, which do not couple with x-z
/// bending about the straight reference).
std::string beam_yaml(double radius, double length, int elements, int modes, bool clamped,
                      bool planar) {
  std::ostringstream y;
  y << "title: steel beam r = " << radius << ", L = " << length << ", " << elements << " elements\n"
    << "analysis: {type: modal, modes: " << modes << "}\n"
    << "formulation: {rotary_inertia: section}\n"
    << "sections:\n  - id: rod\n    material: {E: " << num(kE) << ", nu: " << num(kNu)
    << ", rho: " << num(kRho) << "}\n    shape: {circle: {radius: " << num(radius)
    << "}}\n    shear_factor: " << num(kShearFactor) << "\n"
    << "nodes:\n  - {id: root, position: [0, 0, 0]}\n"
    << "  - {id: tip, position: [" << num(length) << ", 0, 0]}\n"
    << "members:\n  - {id: m, section: rod, from: root, to: tip, elements: " << elements << "}\n";
  if (clamped) y << "supports:\n  - {node: root, fix: all}\n";
  if (planar) {
    for (int k = 1; k < elements; ++k) y << "  - {node: m/" << k << ", fix: [ux, uy, rx, rz]}\n";
    y << "  - {node: tip, fix: [ux, uy, rx, rz]}\n";
  }
  y << "output: {vtk: false}\n";
  return y.str();
}

/// Runs the model text through the program; the frequency column of modes.csv.
std::vector<double> run_frequencies(const std::string& yaml, const std::string& name) {
  const auto model = dv::fresh_directory(name + "_model") / (name + ".yaml");
  write_text(model, yaml);
  const dv::ProgramRun run = dv::run_program(model, name);
  EXPECT_EQ(run.exit_code, 0) << name << ": " << run.stderr_text;
  return dv::read_table(run.out / "modes.csv").values("frequency");
}

/// The slender beam's bending modes come in pairs (y and z, equal stiffness): the mean of each.
std::vector<double> pair_means(const std::vector<double>& f) {
  std::vector<double> out;
  for (std::size_t k = 0; k + 1 < f.size(); k += 2) {
    EXPECT_NEAR(f[k], f[k + 1], 1e-9 * f[k]) << "pair " << k / 2 + 1;
    out.push_back(0.5 * (f[k] + f[k + 1]));
  }
  return out;
}

/// Two references of the same equations (transfer matrix vs Huang's closed form) agree to
/// round-off: measured 3e-12 at most (mode 3 of the slender beam); 1e-10 leaves room for another
/// libm (flexdyn's frequencies are checked to 4e-5 at best).
constexpr double kReferenceAgreement = 1e-10;

TEST(ModalBeamFrequency, TimoshenkoReferencesAgree) {
  for (const Beam& b : {steel_circle(0.01, 1.0), steel_circle(0.1, 1.0)}) {
    const std::vector<double> transfer = timoshenko_clamped_free(b, 4);
    const double w1 = 2.0 * M_PI * euler_bernoulli_frequency(b, kClampedFreeBetaL[0]);
    const std::vector<double> huang =
        frequency_roots([&](double w) { return huang_clamped_free(b, w); }, w1, 4, 0.01 * w1);
    ASSERT_EQ(transfer.size(), 4u);
    ASSERT_EQ(huang.size(), 4u);
    for (int n = 0; n < 4; ++n) {
      std::printf("[measured] reference mode %d: transfer %.15g, Huang %.15g (%.1e)\n", n + 1,
                  transfer[n], huang[n], transfer[n] / huang[n] - 1);
      EXPECT_NEAR(transfer[n], huang[n], kReferenceAgreement * huang[n]);
    }
  }
}

// Slender beam L / r = 100: Timoshenko lowers the Euler-Bernoulli frequencies by 2.3e-4, 1.6e-3,
// 3.7e-3, 6.9e-3 (modes 1-4); the 80-element errors (4e-5 to 3.5e-4) tell the two apart.
constexpr double kSlenderRadius = 0.01, kLength = 1.0;
constexpr int kSlenderMeshes[] = {10, 20, 40, 80};
// Two-node elements with lumped mass: frequency error C (h / wavelength)^2 + O(h^4); the
// observed order from the errors of meshes 40 and 80 against the reference, and from the
// differences of 20/40/80 (no reference needed), within 0.2 of 2 (measured 1.95 to 2.07: the
// h^4 term shows on the highest mode of the coarser meshes).
constexpr double kOrderLow = 1.8, kOrderHigh = 2.2;
// The finest mesh's error against its Richardson estimate |f_4n - f_2n| / (2^2 - 1), with
// Roache's safety factor 1.25 (as bend45_test.cpp): an order in 1.8..2.2 puts the true error
// between 0.84 and 1.21 times the estimate.
constexpr double kRichardsonSafety = 1.25;

/// Meshes n, 2n, 4n (f[mesh][mode]): the observed order from their differences, and the finest
/// mesh within its Richardson error estimate of the reference.
void check_three_meshes(const char* what, int mode, const std::vector<std::vector<double>>& f,
                        double reference, double euler_bernoulli) {
  const double order = std::log2((f[1][mode] - f[0][mode]) / (f[2][mode] - f[1][mode]));
  const double richardson = std::abs(f[2][mode] - f[1][mode]) / 3.0;
  std::printf(
      "[measured] %s mode %d: EB %.6f Hz, Timoshenko %.6f Hz (%.2e); flexdyn: %.6f %.6f %.6f Hz "
      "(finest: %.2e vs Timoshenko, %.2e vs EB); order %.3f\n",
      what, mode + 1, euler_bernoulli, reference, reference / euler_bernoulli - 1, f[0][mode],
      f[1][mode], f[2][mode], f[2][mode] / reference - 1, f[2][mode] / euler_bernoulli - 1, order);
  EXPECT_GT(order, kOrderLow) << what << " mode " << mode + 1;
  EXPECT_LT(order, kOrderHigh) << what << " mode " << mode + 1;
  EXPECT_LT(std::abs(f[2][mode] - reference), kRichardsonSafety * richardson)
      << what << " mode " << mode + 1;
}

TEST(ModalBeamFrequency, SlenderCantileverConvergesAtOrderTwoToTimoshenko) {
  const Beam b = steel_circle(kSlenderRadius, kLength);
  const std::vector<double> reference = timoshenko_clamped_free(b, 4);
  std::vector<std::vector<double>> f;  // f[mesh][mode]
  for (const int n : kSlenderMeshes)
    f.push_back(pair_means(run_frequencies(beam_yaml(kSlenderRadius, kLength, n, 8, true, false),
                                           "slender_cantilever_" + std::to_string(n))));
  for (int mode = 0; mode < 4; ++mode) {
    const double eb = euler_bernoulli_frequency(b, kClampedFreeBetaL[mode]);
    const double ref = reference[mode];
    std::vector<double> error;
    for (std::size_t m = 0; m < f.size(); ++m) error.push_back(f[m][mode] - ref);
    const double order_ref = std::log2(error[2] / error[3]);
    const double order_diff = std::log2((f[2][mode] - f[1][mode]) / (f[3][mode] - f[2][mode]));
    const double richardson = std::abs(f[3][mode] - f[2][mode]) / 3.0;
    std::printf(
        "[measured] slender cantilever mode %d: EB %.6f Hz, Timoshenko %.6f Hz (%.2e); flexdyn "
        "10/20/40/80: %.6f %.6f %.6f %.6f Hz (errors %.2e %.2e %.2e %.2e); order %.3f "
        "(errors 40/80), %.3f (differences 20/40/80)\n",
        mode + 1, eb, ref, ref / eb - 1, f[0][mode], f[1][mode], f[2][mode], f[3][mode],
        error[0] / ref, error[1] / ref, error[2] / ref, error[3] / ref, order_ref, order_diff);
    EXPECT_GT(order_ref, kOrderLow) << "mode " << mode + 1;
    EXPECT_LT(order_ref, kOrderHigh) << "mode " << mode + 1;
    EXPECT_GT(order_diff, kOrderLow) << "mode " << mode + 1;
    EXPECT_LT(order_diff, kOrderHigh) << "mode " << mode + 1;
    EXPECT_LT(std::abs(error[3]), kRichardsonSafety * richardson) << "mode " << mode + 1;
  }
}

// Stocky beam L / d = 5 (r = 0.1, L = 1): shear and rotary inertia lower the Euler-Bernoulli
// frequencies by 2.2 %, 12.7 %, 23.5 %, 33.7 % (modes 1-4); held to x-z bending.
constexpr double kStockyRadius = 0.1;
constexpr int kStockyMeshes[] = {20, 40, 80};

TEST(ModalBeamFrequency, StockyCantileverMatchesTimoshenkoNotEulerBernoulli) {
  const Beam b = steel_circle(kStockyRadius, kLength);
  const std::vector<double> reference = timoshenko_clamped_free(b, 4);
  std::vector<std::vector<double>> f;
  for (const int n : kStockyMeshes)
    f.push_back(run_frequencies(beam_yaml(kStockyRadius, kLength, n, 4, true, true),
                                "stocky_cantilever_" + std::to_string(n)));
  for (int mode = 0; mode < 4; ++mode)
    check_three_meshes("stocky cantilever", mode, f, reference[mode],
                       euler_bernoulli_frequency(b, kClampedFreeBetaL[mode]));
}

// Free-free slender beam without supports: six rigid-body modes, reported with frequency 0
// exactly (MODEL_FORMAT.md), then the bending pairs.
constexpr int kFreeMeshes[] = {20, 40, 80};

TEST(ModalBeamFrequency, FreeFreeBeamHasSixRigidModesThenTimoshenkoBending) {
  const Beam b = steel_circle(kSlenderRadius, kLength);
  const std::vector<double> reference = timoshenko_free_free(b, 3);
  ASSERT_EQ(reference.size(), 3u);
  std::vector<std::vector<double>> f;
  for (const int n : kFreeMeshes) {
    const std::vector<double> all = run_frequencies(
        beam_yaml(kSlenderRadius, kLength, n, 12, false, false), "free_beam_" + std::to_string(n));
    ASSERT_EQ(all.size(), 12u);
    for (int k = 0; k < 6; ++k) EXPECT_EQ(all[k], 0.0) << "rigid mode " << k + 1;
    EXPECT_GT(all[6], 0.0);
    f.push_back(pair_means(std::vector<double>(all.begin() + 6, all.end())));
  }
  for (int mode = 0; mode < 3; ++mode)
    check_three_meshes("free-free beam", mode, f, reference[mode],
                       euler_bernoulli_frequency(b, kFreeFreeBetaL[mode]));
}

// A clamped beam has no rigid-body mode, however small its section's rotary inertia. With
// rhoI = 1e-7 rhoA L^2 (models_modal/light_rotary_inertia_cantilever.yaml) the rigid-body
// threshold kRigidModeFraction x max(K_ii / M_ii) alone is omega^2 = 50: the stiff, light
// rotation dofs (GA l0 / 2 against rhoI l0) set the maximum, and before d87701d the first bending
// pair (omega^2 = 12.4) was reported with frequency 0. Its frequency must be the cantilever's.
TEST(ModalBeamFrequency, LightRotaryInertiaLeavesTheClampedBeamWithoutRigidModes) {
  const auto model = std::filesystem::path(FLEXDYN_SOURCE_DIR) / "tests" / "verification" /
                     "models_modal" / "light_rotary_inertia_cantilever.yaml";
  const dv::ProgramRun run = dv::run_program(model, "light_rotary_inertia");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const std::vector<double> omega = dv::read_table(run.out / "modes.csv").values("omega");
  ASSERT_EQ(omega.size(), 4u);
  // Euler-Bernoulli 1.875104^2 = 3.51602; 40 lumped-mass elements are 1.7e-4 low (the slender
  // cantilever's mesh study), 2e-3 leaves a factor 3
  for (int k = 0; k < 2; ++k) EXPECT_NEAR(omega[k], 3.51602, 2e-3) << "mode " << k + 1;
}

}  // namespace
}  // namespace flexdyn::verification
