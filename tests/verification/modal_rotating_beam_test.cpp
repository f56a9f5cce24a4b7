// A uniform cantilever spinning about an axis through its clamped root, perpendicular to it
// (`analysis: {type: modal, spin: ...}`, models_modal/rotating_cantilever.yaml, run through the
// program): its flapwise frequencies against Wright, Smith, Thresher & Wang (J. Appl. Mech. 49,
// 1982, 197-202), checked here against an independent solution, and its chordwise ones
// against the centrifugal softening of the inextensible beam.
//
// Flapwise bending w (out of the plane of rotation) of the Euler-Bernoulli beam with the
// centrifugal tension T(x) = rhoA Omega^2 (L^2 - x^2) / 2 (hub radius 0):
//   (EI w'')'' - (T w')' = rhoA omega^2 w,  w(0) = w'(0) = 0,  w''(L) = w'''(L) = 0.
// Chordwise bending v (in the plane) adds the centrifugal force rhoA Omega^2 v of the lateral
// offset: the same operator minus rhoA Omega^2, so omega_c^2 = omega_f^2 - Omega^2 when the beam
// is inextensible (its Coriolis coupling with the axial motion vanishes with EA L^2 / EI).
// The model has EA L^2 / EI = 1e7. In units L = EI = rhoA = 1 the spin rate is the
// nondimensional speed lambda and omega the nondimensional frequency of Wright et al.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "verification/dynamics_helpers.hpp"
#include "verification/verification_helpers.hpp"

namespace flexdyn::verification {
namespace {

namespace dv = dynamics_verification;

/// First flapwise omega sqrt(rhoA L^4 / EI) at lambda = 0 .. 12, as commonly quoted from
/// Wright et al. (1982) (zero hub radius, uniform beam).
constexpr double kWright[] = {3.5160, 3.6816, 4.1373,  4.7973,  5.5850,  6.4495, 7.3604,
                              8.2996, 9.2568, 10.2257, 11.2023, 12.1843, 13.1702};

/// Lowest omega of the flapwise problem by Chebyshev collocation (L. N. Trefethen, Spectral
/// methods in MATLAB, 2000, ch. 6 and 14) on N + 1 points of [0, 1]: the four boundary
/// conditions replace the equations at the two points next to each end, whose values they
/// eliminate; the rest is an ordinary eigenvalue problem.
double chebyshev_flapwise(double lambda, int n) {
  Eigen::VectorXd x(n + 1);
  for (int j = 0; j <= n; ++j) x(j) = std::cos(M_PI * j / n);
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n + 1, n + 1);
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      if (i == j) continue;
      const double ci = (i == 0 || i == n ? 2.0 : 1.0) * ((i % 2) ? -1.0 : 1.0);
      const double cj = (j == 0 || j == n ? 2.0 : 1.0) * ((j % 2) ? -1.0 : 1.0);
      d(i, j) = ci / cj / (x(i) - x(j));
    }
  for (int i = 0; i <= n; ++i) d(i, i) = -d.row(i).sum();
  d *= 2.0;  // xi = (x + 1) / 2 in [0, 1]: xi = 1 at j = 0, 0 at j = n
  const Eigen::VectorXd xi = 0.5 * (x.array() + 1.0);
  const Eigen::VectorXd tension = 0.5 * lambda * lambda * (1.0 - xi.array().square());
  const Eigen::MatrixXd d2 = d * d, d3 = d2 * d;
  const Eigen::MatrixXd op = d3 * d - d * tension.asDiagonal() * d;
  Eigen::MatrixXd bc(4, n + 1);
  bc.row(0) = Eigen::RowVectorXd::Unit(n + 1, n);  // w(0) = 0
  bc.row(1) = d.row(n);                            // w'(0) = 0
  bc.row(2) = d2.row(0);                           // w''(1) = 0
  bc.row(3) = d3.row(0);                           // w'''(1) = 0
  const std::vector<int> boundary = {0, 1, n - 1, n};
  std::vector<int> interior;
  for (int j = 2; j <= n - 2; ++j) interior.push_back(j);
  const int m = static_cast<int>(interior.size());
  Eigen::Matrix4d cb;
  Eigen::MatrixXd ci(4, m), ai(m, m), ab(m, 4);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) cb(r, c) = bc(r, boundary[c]);
    for (int c = 0; c < m; ++c) ci(r, c) = bc(r, interior[c]);
  }
  for (int r = 0; r < m; ++r) {
    for (int c = 0; c < m; ++c) ai(r, c) = op(interior[r], interior[c]);
    for (int c = 0; c < 4; ++c) ab(r, c) = op(interior[r], boundary[c]);
  }
  const Eigen::MatrixXd reduced = ai - ab * cb.lu().solve(ci);
  const Eigen::VectorXcd eig = Eigen::EigenSolver<Eigen::MatrixXd>(reduced).eigenvalues();
  double lowest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < eig.size(); ++k)
    if (eig(k).real() > 0.0 && std::abs(eig(k).imag()) < 1e-8 * std::abs(eig(k)))
      lowest = std::min(lowest, eig(k).real());
  return std::sqrt(lowest);
}

// Collocation on 24 and 20 intervals agrees to 1e-9 (spectral convergence; more points add the
// round-off of D^4, ~N^8 eps).
constexpr int kCollocation = 24, kCollocationCheck = 20;
constexpr double kCollocationAgreement = 1e-8;
// The table has four decimals: half a unit of the last, plus the reference's own error.
constexpr double kTableRounding = 5e-5 + 1e-8;

TEST(ModalRotatingBeam, WrightTableAgreesWithAnIndependentSolution) {
  for (int lambda = 0; lambda <= 12; ++lambda) {
    const double w = chebyshev_flapwise(lambda, kCollocation);
    EXPECT_NEAR(w, chebyshev_flapwise(lambda, kCollocationCheck), kCollocationAgreement);
    EXPECT_NEAR(w, kWright[lambda], kTableRounding) << "lambda " << lambda;
  }
  // lambda = 0: Euler-Bernoulli's 1.875104^2 (REFERENCE.md 3)
  EXPECT_NEAR(chebyshev_flapwise(0.0, kCollocation), 1.8751040687119611 * 1.8751040687119611,
              kCollocationAgreement);
}

/// |damping_ratio| of the spinning (gyroscopic, conservative) beam: round-off of the first-order
/// eigenproblem, measured 1.7e-12.
constexpr double kUndamped = 1e-9;

/// The first flapwise and chordwise omega of one spin rate, from the tip of each mode's shape.
struct RateModes {
  double flap = 0.0, chord = 0.0;
};

/// Runs the model with `elements`; per spin rate the lowest mode whose tip moves more along z
/// than along y (flapwise) and the lowest of the others (chordwise).
std::map<double, RateModes> run_rotating(int elements, double* seconds = nullptr) {
  const auto source = std::filesystem::path(FLEXDYN_SOURCE_DIR) / "tests" / "verification" /
                      "models_modal" / "rotating_cantilever.yaml";
  std::string text = read_text(source);
  const auto at = text.find("elements: 40");
  EXPECT_NE(at, std::string::npos);
  text.replace(at, 12, "elements: " + std::to_string(elements));
  const std::string name = "rotating_" + std::to_string(elements);
  const auto model = dv::fresh_directory(name + "_model") / (name + ".yaml");
  write_text(model, text);
  const dv::ProgramRun run = dv::run_program(model, name);
  EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
  if (seconds) *seconds = run.seconds;
  const dv::Table modes = dv::read_table(run.out / "modes.csv");
  const Csv shapes = read_csv(run.out / "mode_shapes.csv");
  // conservative (K symmetric, G skew): undamped modes, damping_ratio 0 (MODEL_FORMAT.md) up to
  // the round-off of the nonsymmetric eigensolver
  for (const double zeta : modes.values("damping_ratio")) EXPECT_LT(std::abs(zeta), kUndamped);
  std::map<std::pair<double, int>, double> omega;  // (rate, mode) -> omega
  for (std::size_t r = 0; r < modes.rows.size(); ++r)
    omega[{modes.rows[r][modes.column("rate")], static_cast<int>(modes.rows[r][1])}] =
        modes.rows[r][modes.column("omega")];
  std::map<double, RateModes> out;
  for (std::size_t r = 0; r < shapes.rows.size(); ++r) {
    if (shapes.rows[r][shapes.column("node")] != "tip") continue;
    const double rate = shapes.value(r, "rate");
    const int mode = static_cast<int>(shapes.value(r, "mode"));
    const double w = omega.at({rate, mode});
    RateModes& m = out[rate];
    const bool flap = std::abs(shapes.value(r, "uz")) > std::abs(shapes.value(r, "uy"));
    double& slot = flap ? m.flap : m.chord;
    if (slot == 0.0 || w < slot) slot = w;
  }
  return out;
}

// 40/80/160 elements (20 is slower than 160: its eigenproblem is small enough for the dense
// solver, once per rate).
constexpr int kMeshes[] = {40, 80, 160};
constexpr double kOrderLow = 1.8, kOrderHigh = 2.2;
// Richardson's limit (order 2, 80/160 elements) against the reference: the section's rotary
// inertia and shear (neglected by it) lower omega by ~2.5e-5 at lambda = 0 and less at speed,
// the h^4 term left by the extrapolation is < 1e-5.
constexpr double kLimitTolerance = 1e-4;
// omega_c^2 = omega_f^2 - Omega^2 of the same mesh: exact for the discrete inextensible beam
// without rotary inertia (one stiffness for both planes). The axial Coriolis coupling and the
// stretch leave rhoA Omega^2 L^2 / EA ~ 1.4e-5 of omega_f^2; the section's rotary inertia spins
// too (the flapwise rotation about y feels the gyroscopic stiffness Omega^2 (rhoJ - rhoI3)),
// worth (rhoI / rhoA) (Omega / omega_f)^2 int phi'^2 / int phi^2 ~ 1e-5 x 0.83 x 6 = 5e-5 at
// lambda = 12 (measured 5.7e-5, growing with (Omega / omega_f)^2 as it should).
constexpr double kSofteningTolerance = 1e-4;

TEST(ModalRotatingBeam, FlapwiseMatchesWrightAndChordwiseIsCentrifugallySoftened) {
  std::vector<std::map<double, RateModes>> runs;
  std::vector<double> seconds(3);
  for (int k = 0; k < 3; ++k) runs.push_back(run_rotating(kMeshes[k], &seconds[k]));
  for (int lambda = 0; lambda <= 12; ++lambda) {
    const double rate = lambda;
    const double ref = chebyshev_flapwise(lambda, kCollocation);
    const double ref_chord = std::sqrt(ref * ref - rate * rate);
    double f[3], c[3];
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(runs[k].count(rate), 1u) << "no modes at rate " << rate;
      f[k] = runs[k].at(rate).flap;
      c[k] = runs[k].at(rate).chord;
      ASSERT_GT(f[k], 0.0) << "no flapwise mode at rate " << rate;
      ASSERT_GT(c[k], 0.0) << "no chordwise mode at rate " << rate;
    }
    const double order = std::log2((f[1] - f[0]) / (f[2] - f[1]));
    const double limit = f[2] + (f[2] - f[1]) / 3.0;
    const double limit_chord = c[2] + (c[2] - c[1]) / 3.0;
    const double softening = (c[2] * c[2] - (f[2] * f[2] - rate * rate)) / (f[2] * f[2]);
    std::printf(
        "[measured] rotating cantilever lambda %2d: flap ref %.5f (Wright %.4f), flexdyn "
        "40/80/160 %.5f %.5f %.5f, order %.3f, limit %.6f (%.1e); chord ref %.5f, 160: %.5f, "
        "limit %.6f (%.1e); c^2 - (f^2 - W^2) %.1e\n",
        lambda, ref, kWright[lambda], f[0], f[1], f[2], order, limit, limit / ref - 1, ref_chord,
        c[2], limit_chord, limit_chord / ref_chord - 1, softening);
    EXPECT_GT(order, kOrderLow) << "lambda " << lambda;
    EXPECT_LT(order, kOrderHigh) << "lambda " << lambda;
    EXPECT_NEAR(limit / ref, 1.0, kLimitTolerance) << "lambda " << lambda;
    EXPECT_NEAR(limit_chord / ref_chord, 1.0, kLimitTolerance) << "lambda " << lambda;
    EXPECT_LT(std::abs(softening), kSofteningTolerance) << "lambda " << lambda;
  }
  std::printf("[measured] rotating cantilever runs (13 rates): %.2f %.2f %.2f s\n", seconds[0],
              seconds[1], seconds[2]);
}

}  // namespace
}  // namespace flexdyn::verification
