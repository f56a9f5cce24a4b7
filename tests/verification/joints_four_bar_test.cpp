// The redundancy rule of the joints on a rigid four-bar linkage (analytic, grade A), through the
// program. Ground pivots O2 = (0, 0, 0) and O4 = (d, 0, 0), crank O2-A of length a driven at
// theta2 = w t, coupler A-B of length b, rocker O4-B of length c, all in the x-y plane with
// hinge axes along z; three rigid bodies (nodes with mass and inertia at the links' middles).
// a = 1, b = 3, c = 2.5, d = 3: a Grashof crank-rocker (shortest + longest = 4 <= 5.5, the
// crank the shortest link, next to the ground), so the crank turns fully.
//
// 1. Four revolute joints: 5 x 4 + 1 (drive) = 21 equations on the 18 motions of the three
//    bodies, and Gruebler's count in 3D, 6 x 3 - 4 x 5 = -2, gives the planar loop's 1 degree of
//    freedom only because 3 equations repeat others (in-plane joints cannot hold the loop out of
//    its plane in three independent ways). docs/joints.md's rule: redundant joint equations
//    are refused (exit 2) with a message that counts them and names the joints involved, not
//    solved with some choice of the undetermined reactions.
// 2. The same loop with the crank-coupler revolute replaced by a spherical joint and the
//    coupler-rocker one by a universal joint (axes: in the plane normal to the coupler, turning
//    with it, and z, turning with the rocker): 6 + 3 + 4 + 5 = 18 independent equations. Its
//    rocker angle theta4 must satisfy the loop closure, Freudenstein's equation (Freudenstein,
//    "Approximate synthesis of four-bar linkages", Trans. ASME 77 (1955) 853-861)
//      K1 cos(theta4) - K2 cos(theta2) + K3 = cos(theta2 - theta4),
//      K1 = d / a, K2 = d / c, K3 = (a^2 - b^2 + c^2 + d^2) / (2 a c),
//    solved here for theta4 on the branch of the initial assembly (B above the x axis).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "joints_helpers.hpp"

namespace flexdyn::joints_verification {
namespace {

constexpr double kA = 1.0, kB = 3.0, kC = 2.5, kD = 3.0, kOmega = 2 * M_PI;  // "2*pi*t"
constexpr double kTEnd = 2.0, kEvery = 0.01, kRtol = 1e-10;

/// Freudenstein's K1, K2, K3.
struct Freudenstein {
  double k1 = kD / kA, k2 = kD / kC, k3 = (kA * kA - kB * kB + kC * kC + kD * kD) / (2 * kA * kC);
};

/// The rocker angle for crank angle theta2 (from +x, about +z), on the branch with B above the
/// x axis at theta2 = 0: P cos(theta4) + Q sin(theta4) = R from Freudenstein's equation, so
/// theta4 = atan2(Q, P) - acos(R / sqrt(P^2 + Q^2)), taken within pi of `near`.
double rocker_angle(double theta2, double near) {
  const Freudenstein k;
  const double p = std::cos(theta2) - k.k1, q = std::sin(theta2),
               r = k.k3 - k.k2 * std::cos(theta2);
  const double theta4 = std::atan2(q, p) - std::acos(r / std::hypot(p, q));
  return near + std::remainder(theta4 - near, 2 * M_PI);
}

/// Freudenstein's equation's residual.
double freudenstein(double theta2, double theta4) {
  const Freudenstein k;
  return k.k1 * std::cos(theta4) - k.k2 * std::cos(theta2) + k.k3 - std::cos(theta2 - theta4);
}

Vec3 crank_pin(double theta2) {
  return kA * Vec3(std::cos(theta2), std::sin(theta2), 0);
}

Vec3 rocker_pin(double theta4) {
  return Vec3(kD, 0, 0) + kC * Vec3(std::cos(theta4), std::sin(theta4), 0);
}

double initial_rocker_angle() {
  return rocker_angle(0.0, M_PI / 2);
}

/// The four-bar at theta2 = 0; `redundant`: its crank-coupler (`pin`) and coupler-rocker
/// (`wrist`) joints revolute, else spherical and universal.
std::string four_bar_yaml(bool redundant) {
  const Vec3 a = crank_pin(0.0), b = rocker_pin(initial_rocker_angle());
  const Vec3 u = (b - a) / kB, normal(-u.y(), u.x(), 0.0);  // coupler direction, in-plane normal
  std::ostringstream y;
  y << "title: rigid four-bar, " << (redundant ? "four revolute joints" : "R-S-U-R") << "\n"
    << "analysis: {type: dynamic, t_end: " << num(kTEnd) << ", rtol: " << num(kRtol)
    << ", atol: " << num(1e-2 * kRtol) << "}\n"
    << "nodes:\n"
    << "  - {id: crank, position: " << vec(0.5 * a) << ", mass: 1, inertia: [0.01, 0.1, 0.1]}\n"
    << "  - {id: coupler, position: " << vec(0.5 * (a + b))
    << ", mass: 2, inertia: [0.5, 0.4, 1.5]}\n"
    << "  - {id: rocker, position: " << vec(0.5 * (Vec3(kD, 0, 0) + b))
    << ", mass: 1.5, inertia: [0.6, 0.1, 0.8]}\n"
    << "joints:\n"
    << "  - {id: crank, type: revolute, nodes: [crank, ground], at: [0, 0, 0], axis: [0, 0, 1], "
       "drive: \"2*pi*t\"}\n";
  if (redundant) {
    y << "  - {id: pin, type: revolute, nodes: [coupler, crank], at: " << vec(a)
      << ", axis: [0, 0, 1]}\n"
      << "  - {id: wrist, type: revolute, nodes: [coupler, rocker], at: " << vec(b)
      << ", axis: [0, 0, 1]}\n";
  } else {
    y << "  - {id: pin, type: spherical, nodes: [coupler, crank], at: " << vec(a) << "}\n"
      << "  - {id: wrist, type: universal, nodes: [coupler, rocker], at: " << vec(b) << ", axes: ["
      << vec(normal) << ", [0, 0, 1]]}\n";
  }
  y << "  - {id: rocker, type: revolute, nodes: [rocker, ground], at: " << vec(Vec3(kD, 0, 0))
    << ", axis: [0, 0, 1]}\n"
    << "output: {every: " << num(kEvery) << ", vtk: false}\n";
  return y.str();
}

TEST(JointsFourBar, AllRevoluteLoopIsRefusedNamingTheJoints) {
  const ProgramRun run = run_yaml(four_bar_yaml(true), "joints_four_bar_revolute");
  std::printf("[measured] four revolute joints: exit %d, %s", run.exit_code,
              run.stderr_text.c_str());
  // bad input, nothing solved (the result files hold their header rows only)
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_TRUE(read_table(run.out / "nodes.csv").rows.empty());
  // the count of the dependent equations (21 - 18), and the joints of the loop by name
  EXPECT_NE(run.stderr_text.find("3 of the joint equations"), std::string::npos);
  EXPECT_NE(run.stderr_text.find("redundant"), std::string::npos);
  for (const char* joint : {"'crank'", "'pin'", "'wrist'", "'rocker'"})
    EXPECT_NE(run.stderr_text.find(joint), std::string::npos) << joint;
}

TEST(JointsFourBar, SphericalAndUniversalLoopFollowsFreudenstein) {
  const JointRun r = run_and_read(four_bar_yaml(false), "joints_four_bar_rsur");
  const ProgramRun& run = r.run;
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const Table &nodes = r.nodes, &joints = r.joints;
  const auto t = joints.values("time", "crank");
  const auto q2 = joints.values("q", "crank"), q4 = joints.values("q", "rocker");
  const auto cx = nodes.values("x", "coupler"), cy = nodes.values("y", "coupler"),
             cz = nodes.values("z", "coupler");
  ASSERT_EQ(q4.size(), t.size());
  ASSERT_EQ(cx.size(), t.size());
  ASSERT_GT(t.size(), 100u);
  const double theta4_0 = initial_rocker_angle();
  double crank_error = 0.0, rocker_error = 0.0, residual = 0.0, coupler_error = 0.0;
  double swing_low = theta4_0, swing_high = theta4_0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double theta2 = kOmega * t[k], theta4 = theta4_0 + q4[k];
    const double expected = rocker_angle(theta2, theta4);
    crank_error = std::max(crank_error, std::abs(q2[k] - theta2));
    rocker_error = std::max(rocker_error, std::abs(theta4 - expected));
    residual = std::max(residual, std::abs(freudenstein(theta2, theta4)));
    const Vec3 middle = 0.5 * (crank_pin(theta2) + rocker_pin(expected));
    coupler_error = std::max(coupler_error, (Vec3(cx[k], cy[k], cz[k]) - middle).norm());
    swing_low = std::min(swing_low, theta4);
    swing_high = std::max(swing_high, theta4);
  }
  const double violation = largest_violation(run);
  std::printf(
      "[measured] four-bar R-S-U-R, %zu outputs, %.0f crank turns: crank angle %.1e rad from w "
      "t, rocker angle %.1e rad from Freudenstein (residual %.1e), coupler centre %.1e a; "
      "rocker swings %.2f..%.2f deg; constraint violation %.1e; %.2f s\n",
      t.size(), kOmega * t.back() / (2 * M_PI), crank_error, rocker_error, residual,
      coupler_error / kA, swing_low * 180 / M_PI, swing_high * 180 / M_PI, violation, run.seconds);
  // the crank turns fully: the drive is followed through the run
  EXPECT_GT(q2.back(), 2 * M_PI * (kTEnd - kEvery));
  // The drive and the joints determine the configuration, and the outputs are projected onto
  // them: the rocker angle and the coupler's centre are the closed form's to round-off (angles
  // of order 1 from atan2 of coordinates of order 3).
  constexpr double kKinematicRoundOff = 1e-12;
  EXPECT_LT(crank_error, kKinematicRoundOff);
  EXPECT_LT(rocker_error, kKinematicRoundOff);
  EXPECT_LT(residual, kKinematicRoundOff);
  EXPECT_LT(coupler_error / kA, kKinematicRoundOff);
  // the rocker really rocks (about 51 degrees for these lengths), it does not merely stand
  EXPECT_GT(swing_high - swing_low, 0.5);
  EXPECT_LT(violation, kKinematicRoundOff);
}

}  // namespace
}  // namespace flexdyn::joints_verification
