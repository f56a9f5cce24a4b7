// Rigid slider-crank driven at constant crank speed (analytic, grade A), through the program and
// its result files. Crank of radius r turning about the z axis through the origin, connecting
// rod of length l, slider on the x axis; three rigid bodies (nodes with mass and inertia at the
// crank's middle, the rod's middle and the slider's pin), no gravity. Crank angle theta = w t
// (the drive); the slider position from the triangle crank centre - crank pin - slider pin
// (the exact slider-crank position equation, e.g. Norton, Design of Machinery, the slider-crank
// kinematics of its engine-dynamics chapter)
//   x = r cos(theta) + sqrt(l^2 - r^2 sin^2(theta)).
//
// Joints, chosen so that no equation is redundant in 3D (a planar loop of revolute and
// prismatic joints repeats 3 of its equations: MODEL_FORMAT.md's dofs less the joint equations
// must equal the motions the joints really remove):
//   crank: revolute crank-ground about z with drive w t   5 + 1 equations
//   pin:   spherical rod-crank at the crank pin            3
//   wrist: universal rod-slider, axes y (rod) and z        4
//   guide: prismatic slider-ground along x                 5
// 18 equations for the 18 motions of the three bodies: Gruebler's count in 3D,
// 6 x 3 - (5 + 3 + 4 + 5) = 1 degree of freedom, the crank angle, which the drive takes. The rod
// cannot spin about its own axis (the universal joint's cross blocks it) nor leave the plane
// (both its ends stay in it), so no motion is left and the 18 equations are independent.
//
// Checks:
// - the slider position and velocity (nodes.csv x, vx; joints.csv q of the guide) against the
//   closed form and its derivative, the rod's centre midway between crank pin and slider;
// - the drive: the moment of the crank joint on the crank about z times w is the power that
//   raises the kinetic energy, dK/dt, with K the closed-form kinetic energy of the three bodies
//   along the closed-form motion (differenced in time here); energy.csv: the kinetic energy is
//   K, and the external work (the drive's) is K - K(0);
// - the joints hold to round-off (summary.json).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "joints_helpers.hpp"

namespace flexdyn::joints_verification {
namespace {

constexpr double kR = 0.5, kL = 1.5, kOmega = 2 * M_PI;  // the drive "2*pi*t"
constexpr double kCrankMass = 1.0, kRodMass = 2.0, kSliderMass = 3.0;
constexpr double kCrankJz = 0.03, kRodJz = 0.4;  // about z, through each body's centre
constexpr double kTEnd = 2.0, kEvery = 0.01, kRtol = 1e-10;

std::string slider_crank_yaml() {
  std::ostringstream y;
  y << "title: rigid slider-crank driven at constant speed\n"
    << "analysis: {type: dynamic, t_end: " << num(kTEnd) << ", rtol: " << num(kRtol)
    << ", atol: " << num(1e-2 * kRtol) << "}\n"
    << "nodes:\n"
    << "  - {id: crank, position: [" << num(kR / 2) << ", 0, 0], mass: " << num(kCrankMass)
    << ", inertia: [0.005, 0.03, " << num(kCrankJz) << "]}\n"
    << "  - {id: rod, position: [" << num(kR + kL / 2) << ", 0, 0], mass: " << num(kRodMass)
    << ", inertia: [0.01, 0.4, " << num(kRodJz) << "]}\n"
    << "  - {id: slider, position: [" << num(kR + kL) << ", 0, 0], mass: " << num(kSliderMass)
    << ", inertia: [0.1, 0.1, 0.1]}\n"
    << "joints:\n"
    << "  - {id: crank, type: revolute, nodes: [crank, ground], at: [0, 0, 0], axis: [0, 0, 1], "
       "drive: \"2*pi*t\"}\n"
    << "  - {id: pin, type: spherical, nodes: [rod, crank], at: [" << num(kR) << ", 0, 0]}\n"
    << "  - {id: wrist, type: universal, nodes: [rod, slider], at: [" << num(kR + kL)
    << ", 0, 0], axes: [[0, 1, 0], [0, 0, 1]]}\n"
    << "  - {id: guide, type: prismatic, nodes: [slider, ground], axis: [1, 0, 0]}\n"
    << "output: {every: " << num(kEvery) << ", vtk: false}\n";
  return y.str();
}

/// The closed-form motion at time t: slider position and velocity, kinetic energy.
struct Motion {
  double x, v, kinetic;
};

Motion closed_form(double t) {
  const double th = kOmega * t, s = std::sin(th), c = std::cos(th);
  const double root = std::sqrt(kL * kL - kR * kR * s * s);
  Motion m;
  m.x = kR * c + root;
  m.v = -kR * kOmega * s - kR * kR * kOmega * s * c / root;
  // crank pin A, its velocity; rod centre G = (A + B) / 2; rod angle rate from sin(phi) =
  // -r sin(theta) / l
  const double ax_dot = -kR * kOmega * s, ay_dot = kR * kOmega * c;
  const double gx_dot = 0.5 * (ax_dot + m.v), gy_dot = 0.5 * ay_dot;
  const double phi_dot = -kR * kOmega * c / root;
  const double crank = 0.5 * (kCrankJz + kCrankMass * kR * kR / 4) * kOmega * kOmega;
  const double rod =
      0.5 * kRodMass * (gx_dot * gx_dot + gy_dot * gy_dot) + 0.5 * kRodJz * phi_dot * phi_dot;
  m.kinetic = crank + rod + 0.5 * kSliderMass * m.v * m.v;
  return m;
}

TEST(JointsSliderCrank, SliderFollowsTheClosedFormAndTheDriveSuppliesThePower) {
  const JointRun r = run_and_read(slider_crank_yaml(), "joints_slider_crank");
  const ProgramRun& run = r.run;
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const Table &nodes = r.nodes, &joints = r.joints;
  const Table energy = read_table(run.out / "energy.csv");
  const auto t = nodes.values("time", "slider");
  const auto x = nodes.values("x", "slider"), vx = nodes.values("vx", "slider");
  const auto rx = nodes.values("x", "rod"), ry = nodes.values("y", "rod"),
             rz = nodes.values("z", "rod");
  const auto q = joints.values("q", "guide"), mz = joints.values("Mz", "crank");
  const auto kinetic = energy.values("kinetic"), work = energy.values("external_work");
  ASSERT_EQ(q.size(), t.size());
  ASSERT_EQ(kinetic.size(), t.size());
  ASSERT_GT(t.size(), 100u);

  const double k0 = closed_form(0.0).kinetic;
  double position_error = 0.0, velocity_error = 0.0, coordinate_error = 0.0, rod_error = 0.0;
  double power_error = 0.0, power_scale = 0.0, kinetic_error = 0.0, work_error = 0.0;
  double k_max = 0.0;
  constexpr double kDifferenceStep = 1e-5;  // central difference of K: error ~h^2 K''' ~ 1e-10
  for (std::size_t k = 0; k < t.size(); ++k) {
    const Motion m = closed_form(t[k]);
    position_error = std::max(position_error, std::abs(x[k] - m.x));
    // the rod's centre, midway between the crank pin r (cos, sin)(w t) and the slider: turning
    // the crank the wrong way would leave the slider's x unchanged, not this
    const Vec3 pin = kR * Vec3(std::cos(kOmega * t[k]), std::sin(kOmega * t[k]), 0.0);
    rod_error =
        std::max(rod_error, (Vec3(rx[k], ry[k], rz[k]) - 0.5 * (pin + Vec3(m.x, 0, 0))).norm());
    velocity_error = std::max(velocity_error, std::abs(vx[k] - m.v));
    coordinate_error = std::max(coordinate_error, std::abs(q[k] - (m.x - (kR + kL))));
    const double k_dot = (closed_form(t[k] + kDifferenceStep).kinetic -
                          closed_form(t[k] - kDifferenceStep).kinetic) /
                         (2 * kDifferenceStep);
    power_error = std::max(power_error, std::abs(mz[k] * kOmega - k_dot));
    power_scale = std::max(power_scale, std::abs(k_dot));
    kinetic_error = std::max(kinetic_error, std::abs(kinetic[k] - m.kinetic));
    k_max = std::max(k_max, m.kinetic);
    work_error = std::max(work_error, std::abs(work[k] - (m.kinetic - k0)));
  }
  const double violation = largest_violation(run);
  std::printf(
      "[measured] slider-crank, rtol %g, %zu outputs: slider x %.1e r, v %.1e r w, guide q "
      "%.1e r, rod centre %.1e r; drive power %.1e of the largest dK/dt %.3g; kinetic "
      "energy %.1e, drive work %.1e of the largest K %.4g; constraint violation %.1e; %.2f s\n",
      kRtol, t.size(), position_error / kR, velocity_error / (kR * kOmega), coordinate_error / kR,
      rod_error / kR, power_error / power_scale, power_scale, kinetic_error / k_max,
      work_error / k_max, k_max, violation, run.seconds);
  // The joints and the drive determine the configuration and the velocities at every time, and
  // the outputs are projected onto them: the slider's position is that of the closed form to the
  // projection's round-off, not to the integration tolerance.
  constexpr double kKinematicRoundOff = 1e-12;
  EXPECT_LT(position_error / kR, kKinematicRoundOff);
  EXPECT_LT(rod_error / kR, kKinematicRoundOff);
  EXPECT_LT(coordinate_error / kR, kKinematicRoundOff);
  // The velocities follow the drive's rate, a central difference in time with step h = 1e-5
  // max(1, t) (model.cpp), whose round-off eps |g| / h reaches 6e-11 of w at g = 4 pi; so does
  // the kinetic energy (twice that relative)
  constexpr double kDriveRateRoundOff = 1e-10;
  EXPECT_LT(velocity_error / (kR * kOmega), kDriveRateRoundOff);
  EXPECT_LT(kinetic_error / k_max, 2 * kDriveRateRoundOff);
  // The accelerations follow from the acceleration-level equations and the drive's second
  // derivative, a second difference with step 1e-4 max(1, t) (round-off eps |g| / h^2 ~ 3e-7
  // rad/s^2 against w^2 = 39); the reaction moment holds it: 1e-7 of the largest power sees a
  // wrong inertia term or arm.
  constexpr double kPowerTolerance = 1e-7;
  EXPECT_LT(power_error / power_scale, kPowerTolerance);
  // the drive's work, integrated with the state, is the integral of that power: the same
  EXPECT_LT(work_error / k_max, kPowerTolerance);
  constexpr double kRoundOff = 1e-12;
  EXPECT_LT(violation, kRoundOff);
}

}  // namespace
}  // namespace flexdyn::joints_verification
