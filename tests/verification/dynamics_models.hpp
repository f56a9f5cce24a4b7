#pragma once
// Models and checks shared by several dynamic verification tests (tests/verification/
// dynamics_*_test.cpp), each written once here: the model texts of the order studies and of the
// flexible pendulum, the spinning rod written in turned axes, and the first-peak check of the
// right-angle cantilever against Simo & Vu-Quoc (REFERENCE.md section 6). The tests choose the
// analysis (integrator, tolerances, steps); the texts are otherwise fixed.

#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "dynamics_helpers.hpp"

namespace flexdyn::dynamics_verification {

// ---------------------------------------------------------------------------------------------
// Order studies (dynamics_integrator_order_test.cpp, dynamics_implicit_test.cpp)

/// A soft cantilever of 2 elements (highest frequency ~20 rad/s) vibrating after an initial tip
/// velocity and spin. `analysis` is the text after `type: dynamic, t_end: T, ` (integrator,
/// tolerances, steps); output at t_end only.
inline std::string soft_cantilever_yaml(double t_end, const std::string& analysis) {
  std::ostringstream y;
  y << "title: soft cantilever, order study\n"
    << "analysis: {type: dynamic, t_end: " << num(t_end) << ", " << analysis << "}\n"
    << "sections:\n"
    << "  - {id: s, EA: 10, GA2: 10, GA3: 10, GJ: 1, EI2: 1, EI3: 1, rhoA: 1, rhoJ: 0.02, "
       "rhoI2: 0.01, rhoI3: 0.01}\n"
    << "nodes:\n"
    << "  - {id: root, position: [0, 0, 0]}\n"
    << "  - {id: tip, position: [1, 0, 0], velocity: [0, 0.3, 0.5], "
       "angular_velocity: [0.2, 0, 0]}\n"
    << "members:\n"
    << "  - {id: m, section: s, from: root, to: tip, elements: 2}\n"
    << "supports:\n  - {node: root, fix: all}\n"
    << "output: {every: " << num(t_end) << ", vtk: false}\n";
  return y.str();
}

/// The rigid body of REFERENCE.md 4 near its intermediate axis; Euler parameters (no re-basing
/// restarts in a fixed-step study). `analysis` as for soft_cantilever_yaml.
inline std::string intermediate_axis_body_yaml(double t_end, const std::string& analysis) {
  std::ostringstream y;
  y << "title: torque-free rigid body, order study\n"
    << "analysis: {type: dynamic, t_end: " << num(t_end) << ", " << analysis << "}\n"
    << "rotations: {parameters: euler}\n"
    << "nodes:\n"
    << "  - {id: body, position: [0, 0, 0], mass: 1, inertia: [1, 2, 3], "
       "angular_velocity: [0.1, 1.0, 0.1]}\n"
    << "output: {every: " << num(t_end) << ", vtk: false}\n";
  return y.str();
}

/// Error of the final state of node `n` against a reference run: position, velocity, angular
/// velocity, rotation angle.
inline double final_state_error(const DynamicRun& run, const DynamicRun& ref, int n) {
  const std::size_t k = run.size() - 1, r = ref.size() - 1;
  return (run.position(k, n) - ref.position(r, n)).norm() +
         (run.velocity(k, n) - ref.velocity(r, n)).norm() +
         (run.omega(k, n) - ref.omega(r, n)).norm() +
         rotation_distance(run.rotation(k, n), ref.rotation(r, n));
}

// ---------------------------------------------------------------------------------------------
// The flexible pendulum (dynamics_gravity_energy_test.cpp, dynamics_implicit_test.cpp)

/// A flexible beam pinned at one end (translations fixed, rotations free), four elements and an
/// end mass, released from rest horizontal under gravity; to t = 3, output every 0.01.
/// `gravity` is the YAML text of the gravity vector, `analysis` the text after
/// `type: dynamic, t_end: 3.0, ` (integrator, tolerances).
inline std::string flexible_pendulum_yaml(const std::string& gravity, const std::string& analysis) {
  std::ostringstream y;
  y << "title: flexible pendulum released from rest\n"
    << "analysis: {type: dynamic, t_end: 3.0, " << analysis << "}\n"
    << "gravity: " << gravity << "\n"
    << "sections:\n"
    << "  - {id: s, EA: 1.0e4, GA2: 1.0e4, GA3: 1.0e4, GJ: 10, EI2: 10, EI3: 10, rhoA: 1.0, "
       "rhoJ: 0.02, rhoI2: 0.01, rhoI3: 0.01}\n"
    << "nodes:\n"
    << "  - {id: pin, position: [0, 0, 0]}\n"
    << "  - {id: end, position: [1, 0, 0], mass: 0.2, inertia: [0.001, 0.001, 0.001]}\n"
    << "members:\n"
    << "  - {id: rod, section: s, from: pin, to: end, elements: 4}\n"
    << "supports:\n"
    << "  - {node: pin, fix: translations}\n"
    << "output: {every: 0.01, elements: none, vtk: false}\n";
  return y.str();
}

// ---------------------------------------------------------------------------------------------
// The right-angle cantilever (REFERENCE.md section 6; dynamics_right_angle_test.cpp,
// dynamics_implicit_test.cpp)

struct RightAnglePeak {
  const char* what;
  const char* node;
  double sign;
  double value, time;  // REFERENCE.md section 6
};

inline constexpr RightAnglePeak kRightAnglePeaks[] = {
    {"tip first maximum", "tip", +1, 8.29, 7.7},
    {"tip first minimum", "tip", -1, -9.67, 16.0},
    {"elbow first maximum", "elbow", +1, 5.50, 3.05},
    {"elbow first minimum", "elbow", -1, -3.87, 10.8},
};

// Digitising uncertainty of the published figures (REFERENCE.md section 6).
inline constexpr double kRightAngleAmplitudeTolerance = 0.5;
inline constexpr double kRightAngleTimeTolerance = 1.0;
// Peak search: a peak is the extreme within +-1.5 s (the main peaks are >= 3 s apart) and
// larger than 1 (the pulse's early high-frequency ripple is far smaller).
inline constexpr double kRightAnglePeakWindow = 1.5, kRightAnglePeakThreshold = 1.0;

/// The first maximum and minimum of u_z of the tip and of the elbow of a right-angle cantilever
/// run against the published values, within the digitising uncertainty; prints one line each.
inline void check_right_angle_first_peaks(const DynamicRun& run) {
  for (const RightAnglePeak& p : kRightAnglePeaks) {
    const int n = run.node(p.node);
    std::vector<double> t, uz;
    for (std::size_t k = 0; k < run.size(); ++k) {
      t.push_back(run.time(k));
      uz.push_back(run.frames[k].nodes[n].displacement.z());
    }
    const auto [time, value] =
        first_peak(t, uz, p.sign, kRightAnglePeakWindow, kRightAnglePeakThreshold);
    std::printf("  %-20s %+7.3f at t = %6.3f   (published %+5.2f at %5.2f)\n", p.what, value, time,
                p.value, p.time);
    EXPECT_NEAR(value, p.value, kRightAngleAmplitudeTolerance) << p.what;
    EXPECT_NEAR(time, p.time, kRightAngleTimeTolerance) << p.what;
  }
}

// ---------------------------------------------------------------------------------------------
// The error tests' independence of the axes (dynamics_implicit_test.cpp,
// dynamics_integrator_order_test.cpp)

/// A free steel rod of 6 elements from x = -1 to 1 turned by q, spinning at q (0, 2, 20) rad/s
/// (a rigid rotation, its tip nudged by 0.2 m/s along q z to bend it); the node frames are the
/// global axes, so the node-frame angular velocity is q (0, 2, 20) too.
inline std::string spinning_rod_yaml(const Mat3& q, const std::string& analysis) {
  const Vec3 omega(0.0, 2.0, 20.0);
  const auto vec = [](const Vec3& v) {
    return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]";
  };
  std::ostringstream y;
  y << "title: free rod spinning\n"
    << "analysis: {type: dynamic, t_end: 0.5, " << analysis << "}\n"
    << "sections:\n"
    << "  - {id: rod, material: {E: 2.1e11, nu: 0.3, rho: 7850}, shape: {circle: {radius: "
       "0.01}}}\n"
    << "nodes:\n";
  constexpr int kElements = 6;
  for (int i = 0; i <= kElements; ++i) {
    const Vec3 r(-1.0 + 2.0 * i / kElements, 0.0, 0.0);
    Vec3 v = omega.cross(r);
    if (i == kElements) v.z() += 0.2;
    y << "  - {id: n" << i << ", position: " << vec(q * r) << ", velocity: " << vec(q * v)
      << ", angular_velocity: " << vec(q * omega) << "}\n";
  }
  y << "beams:\n";
  for (int i = 0; i < kElements; ++i)
    y << "  - {id: b" << i << ", nodes: [n" << i << ", n" << i + 1
      << "], section: rod, e2: " << vec(q * Vec3::UnitY()) << "}\n";
  y << "output: {every: 0.01, elements: none, vtk: false}\n";
  return y.str();
}

/// Largest distance of q^T x_b from x_a over the nodes and output times, relative to the
/// largest displacement of a.
inline double turned_back_difference(const DynamicRun& a, const DynamicRun& b, const Mat3& q) {
  EXPECT_EQ(a.size(), b.size());
  double diff = 0.0, scale = 0.0;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k)
    for (int n = 0; n < static_cast<int>(a.frames[k].nodes.size()); ++n) {
      diff = std::max(diff, (q.transpose() * b.position(k, n) - a.position(k, n)).norm());
      scale = std::max(scale, a.at(k, n).displacement.norm());
    }
  return diff / scale;
}

/// The spinning rod with `analysis` along x and turned 50 degrees about (1, 1, 1), with the
/// distance of the turned run, turned back, from the other (turned_back_difference).
struct TurnedRodRuns {
  Mat3 turn;
  DynamicRun along_x, turned;
  double objectivity = 0.0;
};

inline TurnedRodRuns turned_rod_runs(const std::string& analysis) {
  TurnedRodRuns r;
  r.turn = Eigen::AngleAxisd(50.0 * M_PI / 180.0, Vec3(1, 1, 1).normalized()).matrix();
  r.along_x = integrate_yaml(spinning_rod_yaml(Mat3::Identity(), analysis), "rod_x.yaml");
  r.turned = integrate_yaml(spinning_rod_yaml(r.turn, analysis), "rod_turned.yaml");
  EXPECT_TRUE(r.along_x.report.ok) << r.along_x.report.message;
  EXPECT_TRUE(r.turned.report.ok) << r.turned.report.message;
  if (r.along_x.report.ok && r.turned.report.ok)
    r.objectivity = turned_back_difference(r.along_x, r.turned, r.turn);
  return r;
}

}  // namespace flexdyn::dynamics_verification
