// Physical pendulum on a joint (analytic, grade A), through the program and its result files:
// a rigid body (a node with mass m and principal inertia J about its centre of mass) whose
// centre lies at distance d from a pivot, released at rest level with the pivot (theta0 = 90
// degrees from the downward vertical) under gravity g. Two in one model: one on a revolute
// joint to the ground (axis normal to the plane of the swing), one on a spherical joint (the
// swing stays in its plane: gravity has no moment out of it).
//
// The angle obeys I_p theta'' = -m g d sin theta, I_p = J_2 + m d^2 (J_2 about the hinge axis),
// the simple pendulum of length l = I_p / (m d), whose period is
//   T = 4 sqrt(I_p / (m g d)) K(k),  k = sin(theta0 / 2)
// (Landau & Lifshitz, Mechanics, section 11, problem 1), K the complete elliptic integral of
// the first kind, K(k) = pi / (2 AGM(1, sqrt(1 - k^2))) (Abramowitz & Stegun, Handbook of
// Mathematical Functions, 17.6). Checks:
// - the period from the zero crossings of the angular rate (joints.csv qdot of the revolute
//   joint; nodes.csv wy of the spherical pendulum's body) against T;
// - the force of the joint on the body (joints.csv) against Newton's law for the centre of mass,
//   F = m a - m g, with a from the angle alone: theta'' from the equation of motion and theta'^2
//   from the energy, 2 m g d sin(alpha) / I_p (alpha = 90 degrees - theta, the angle turned
//   from the release); no moment at the joint point (a spherical joint transmits none, and a
//   planar swing about a principal axis needs none from the revolute);
// - the joints hold to round-off (summary.json constraint_position, constraint_velocity).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "joints_helpers.hpp"

namespace flexdyn::joints_verification {
namespace {

constexpr double kMass = 2.0, kArm = 0.8, kG = 9.81;
const Vec3 kInertia(0.1, 0.3, 0.25);  // about the node axes; the hinge axis is y (J_2)
constexpr double kTheta0 = M_PI / 2;
constexpr double kRtol = 1e-10;
constexpr int kPeriods = 4, kSamplesPerPeriod = 400;

/// Complete elliptic integral of the first kind K(k) by the arithmetic-geometric mean
/// (Abramowitz & Stegun 17.6.1): quadratic convergence, round-off after 6 iterations at k < 1.
double elliptic_k(double k) {
  double a = 1.0, b = std::sqrt(1.0 - k * k);
  for (int i = 0; i < 40 && std::abs(a - b) > 1e-17 * a; ++i) {
    const double mean = 0.5 * (a + b);
    b = std::sqrt(a * b);
    a = mean;
  }
  return M_PI / (2.0 * a);
}

double pivot_inertia() {
  return kInertia.y() + kMass * kArm * kArm;
}

double exact_period() {
  return 4.0 * std::sqrt(pivot_inertia() / (kMass * kG * kArm)) * elliptic_k(std::sin(kTheta0 / 2));
}

/// The two pendulums: body `hinged` on a revolute joint about y at the origin, body `ball` on a
/// spherical joint at (0, 2, 0), each with its centre at +d along x, gravity along -z.
std::string pendulum_yaml() {
  const double t = exact_period();
  std::ostringstream y;
  y << "title: physical pendulums released from 90 degrees\n"
    << "analysis: {type: dynamic, t_end: " << num(kPeriods * t) << ", rtol: " << num(kRtol)
    << ", atol: " << num(1e-2 * kRtol) << "}\n"
    << "gravity: [0, 0, " << num(-kG) << "]\n"
    << "nodes:\n"
    << "  - {id: hinged, position: [" << num(kArm) << ", 0, 0], mass: " << num(kMass)
    << ", inertia: " << vec(kInertia) << "}\n"
    << "  - {id: ball, position: [" << num(kArm) << ", 2, 0], mass: " << num(kMass)
    << ", inertia: " << vec(kInertia) << "}\n"
    << "joints:\n"
    << "  - {id: hinge, type: revolute, nodes: [hinged, ground], at: [0, 0, 0], axis: [0, 1, 0]}\n"
    << "  - {id: socket, type: spherical, nodes: [ball, ground], at: [0, 2, 0]}\n"
    << "output: {every: " << num(t / kSamplesPerPeriod) << ", vtk: false}\n";
  return y.str();
}

/// The run, shared by the tests of this file.
const JointRun& pendulum_run() {
  static const JointRun r = run_and_read(pendulum_yaml(), "joints_pendulum");
  return r;
}

/// Half the period from the crossing times of a rate that is zero at the release (t = 0, left
/// out) and at every turning point: the least-squares slope of the crossings against their
/// index, and the number of crossings.
std::pair<double, std::size_t> half_period(const std::vector<double>& t,
                                           const std::vector<double>& rate) {
  const std::vector<double> crossings = dynamics_verification::zero_crossings(t, rate);
  std::vector<double> index;
  for (std::size_t k = 0; k < crossings.size(); ++k) index.push_back(static_cast<double>(k + 1));
  if (crossings.size() < 2) return {std::nan(""), crossings.size()};
  return {dynamics_verification::slope(index, crossings), crossings.size()};
}

TEST(JointsPendulum, PeriodsMatchTheEllipticIntegral) {
  const JointRun& p = pendulum_run();
  ASSERT_EQ(p.run.exit_code, 0) << p.run.stderr_text;
  const double t_exact = exact_period();
  const auto [half_r, n_r] =
      half_period(p.joints.values("time", "hinge"), p.joints.values("qdot", "hinge"));
  const auto [half_s, n_s] =
      half_period(p.nodes.values("time", "ball"), p.nodes.values("wy", "ball"));
  const double error_r = 2.0 * half_r / t_exact - 1.0, error_s = 2.0 * half_s / t_exact - 1.0;
  const double violation = largest_violation(p.run);
  std::printf(
      "[measured] pendulum, rtol %g: exact period %.12f; revolute %.12f (%.1e relative, %zu "
      "crossings), spherical %.12f (%.1e); constraint violation %.1e; %.2f s\n",
      kRtol, t_exact, 2 * half_r, error_r, n_r, 2 * half_s, error_s, violation, p.run.seconds);
  // every half period after the release: 2 per period, the last one may fall beyond the samples
  EXPECT_GE(n_r, 2u * kPeriods - 1);
  EXPECT_GE(n_s, 2u * kPeriods - 1);
  // The issue asks 1e-6. The period error is the phase error of the integration, which the
  // error-per-step control keeps near rtol per unit time (rtol 1e-10: measured 1e-10 or less),
  // and the cubic through four samples adds ~(2 pi / 400)^4 / 100 = 6e-10 of a period per
  // crossing; 1e-8 holds both a hundredfold and would still see a mis-lumped inertia (J_2 / I_p
  // = 0.19: any error in it moves T by 10 % of the error) or a moment arm off by 1e-8.
  constexpr double kPeriodTolerance = 1e-8;
  EXPECT_LT(std::abs(error_r), kPeriodTolerance);
  EXPECT_LT(std::abs(error_s), kPeriodTolerance);
  // position and velocity projection after every step: round-off of coordinates of size 1
  constexpr double kRoundOff = 1e-12;
  EXPECT_LT(violation, kRoundOff);
}

TEST(JointsPendulum, JointForceIsNewtonsLawForTheCentreOfMass) {
  const JointRun& p = pendulum_run();
  ASSERT_EQ(p.run.exit_code, 0) << p.run.stderr_text;
  const double ip = pivot_inertia(), mgd = kMass * kG * kArm;
  double force_error = 0.0, moment = 0.0;
  std::size_t rows = 0;
  for (const auto& [joint, body] : {std::pair{"hinge", "hinged"}, std::pair{"socket", "ball"}}) {
    const auto fx = p.joints.values("Fx", joint), fy = p.joints.values("Fy", joint),
               fz = p.joints.values("Fz", joint);
    const auto mx = p.joints.values("Mx", joint), my = p.joints.values("My", joint),
               mz = p.joints.values("Mz", joint);
    const auto x = p.nodes.values("x", body), z = p.nodes.values("z", body);
    ASSERT_EQ(fx.size(), x.size());
    for (std::size_t k = 0; k < x.size(); ++k) {
      // alpha: the angle turned from the release, centre at d (cos alpha, ., -sin alpha)
      const double alpha = std::atan2(-z[k], x[k]);
      const double acc = mgd / ip * std::cos(alpha);          // alpha''
      const double rate2 = 2.0 * mgd * std::sin(alpha) / ip;  // alpha'^2 (energy)
      const Vec3 e(std::cos(alpha), 0.0, -std::sin(alpha)), de(-std::sin(alpha), 0.0, -e.x());
      const Vec3 expected = kMass * kArm * (acc * de - rate2 * e) + Vec3(0, 0, kMass * kG);
      force_error = std::max(force_error, (Vec3(fx[k], fy[k], fz[k]) - expected).norm());
      moment = std::max(moment, Vec3(mx[k], my[k], mz[k]).norm());
      ++rows;
    }
  }
  force_error /= kMass * kG;
  moment /= mgd;
  std::printf(
      "[measured] pendulum joint forces over %zu rows: largest error %.1e m g, largest moment "
      "%.1e m g d\n",
      rows, force_error, moment);
  // the state is accurate to about rtol (1e-10) relative, alpha'^2 from the energy to the same
  // (the energy balance holds to the integration error); forces of order m g: 1e-8 m g leaves a
  // hundredfold margin and sees a reaction taken at the wrong point or with the wrong sign
  constexpr double kForceTolerance = 1e-8;
  EXPECT_LT(force_error, kForceTolerance);
  // the moments vanish to round-off of products of forces ~m g and arms ~d
  constexpr double kRoundOff = 1e-12;
  EXPECT_LT(moment, kRoundOff);
}

}  // namespace
}  // namespace flexdyn::joints_verification
