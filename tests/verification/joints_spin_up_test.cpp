// The spin-up of a beam by a driven revolute joint is the spin-up by a prescribed rotation
// (exact, grade A), through the program. models_dynamic/spin_up.yaml (the Kane, Ryan & Banerjee
// 1987 cantilever, dynamics_spin_up_test.cpp) holds its hub node by `fix: translations` and
// turns it about z by the prescribed angle; here the same model with those two entries replaced
// by one revolute joint between the hub and the ground, axis z, whose drive is the same angle.
// The joint holds the hub's translations and its rotations about x and y (5 equations) and its
// drive the rotation about z, so the hub's motion is the prescribed one in both models and the
// beam's equations are the same. Both run to t = 8.5 (the spin speed then 3.8 rad/s, the first
// bending frequency; the whole 17 s of the file cost 13 s) at rtol 1e-8 (the file's 1e-6
// leaves velocities and reactions 1e-5 apart, from the stiff axial vibration; they fall a
// hundredfold with rtol, as integration errors do). Checks:
// - the tip's history (nodes.csv position and velocity) is the same in both models, to the
//   integration tolerance;
// - the force and moment of the joint on the hub (joints.csv) are the support and drive
//   reactions of the prescribed model (reactions.csv of the hub; both at the hub node, global);
// - the joint coordinate q follows the drive, and the joint holds to round-off (summary.json).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <regex>

#include "joints_helpers.hpp"

namespace flexdyn::joints_verification {
namespace {

namespace dv = dynamics_verification;

constexpr double kTEnd = 8.5, kRtol = 1e-8;
const std::string kFileAnalysis = "t_end: 17.0, rtol: 1.0e-6, atol: 1.0e-7";  // spin_up.yaml

/// spin_up.yaml run to kTEnd at kRtol; empty if the file no longer has the shape this expects
/// (a test failure).
std::string prescribed_model(const std::string& file) {
  const auto at = file.find(kFileAnalysis);
  if (at == std::string::npos) {
    ADD_FAILURE() << "spin_up.yaml: its analysis line has changed";
    return "";
  }
  return file.substr(0, at) + "t_end: " + num(kTEnd) + ", rtol: " + num(kRtol) +
         ", atol: " + num(0.1 * kRtol) + file.substr(at + kFileAnalysis.size());
}

/// The prescribed model with its `supports:` and `prescribed:` entries replaced by the revolute
/// joint `drive` (hub to ground about z) whose drive is the prescribed angle; empty if the
/// model no longer has the shape this expects (a test failure).
std::string joint_model(const std::string& prescribed) {
  std::smatch angle;
  if (!std::regex_search(prescribed, angle, std::regex("angle: (\"[^\"]*\")"))) {
    ADD_FAILURE() << "spin_up.yaml: no prescribed angle";
    return "";
  }
  const auto from = prescribed.find("supports:\n"), to = prescribed.find("output:");
  if (from == std::string::npos || to == std::string::npos || to < from ||
      prescribed.find("joints:") != std::string::npos) {
    ADD_FAILURE() << "spin_up.yaml: expected supports: and prescribed: before output:";
    return "";
  }
  return prescribed.substr(0, from) +
         "joints:\n"
         "  - {id: drive, type: revolute, nodes: [hub, ground], axis: [0, 0, 1],\n"
         "     drive: " +
         angle[1].str() + "}\n" + prescribed.substr(to);
}

TEST(JointsSpinUp, DrivenRevoluteJointReproducesThePrescribedRotation) {
  const std::string text =
      prescribed_model(testing::read_text(dv::dynamic_model_path("spin_up.yaml")));
  ASSERT_FALSE(text.empty());
  const std::string joined = joint_model(text);
  ASSERT_FALSE(joined.empty());
  const ProgramRun prescribed = run_yaml(text, "joints_spin_up_prescribed");
  const ProgramRun joint = run_yaml(joined, "joints_spin_up_joint");
  ASSERT_EQ(prescribed.exit_code, 0) << prescribed.stderr_text;
  ASSERT_EQ(joint.exit_code, 0) << joint.stderr_text << "\n" << joined;
  const Table a = read_table(prescribed.out / "nodes.csv"), b = read_table(joint.out / "nodes.csv");
  const Table reactions = read_table(prescribed.out / "reactions.csv");
  const Table joints = read_table(joint.out / "joints.csv");

  double position = 0.0, velocity = 0.0, v_max = 0.0;
  for (const char* c : {"x", "y", "z"})
    position = std::max(position, largest_difference(a.values(c, "tip"), b.values(c, "tip")));
  for (const char* c : {"vx", "vy", "vz"}) {
    velocity = std::max(velocity, largest_difference(a.values(c, "tip"), b.values(c, "tip")));
    for (double v : a.values(c, "tip")) v_max = std::max(v_max, std::abs(v));
  }
  double reaction = 0.0, f_max = 0.0, moment = 0.0, m_max = 0.0;
  for (const char* c : {"Fx", "Fy", "Fz"}) {
    reaction = std::max(reaction, largest_difference(reactions.values(c, "hub"), joints.values(c)));
    for (double f : reactions.values(c, "hub")) f_max = std::max(f_max, std::abs(f));
  }
  for (const char* c : {"Mx", "My", "Mz"}) {
    moment = std::max(moment, largest_difference(reactions.values(c, "hub"), joints.values(c)));
    for (double m : reactions.values(c, "hub")) m_max = std::max(m_max, std::abs(m));
  }
  // the drive's angle, as dynamics_spin_up_test.cpp writes it
  const auto t = joints.values("time"), q = joints.values("q");
  double q_error = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double angle = t[k] < 15
                             ? 6.0 / 15 *
                                   (t[k] * t[k] / 2 + std::pow(15 / (2 * M_PI), 2) *
                                                          (std::cos(2 * M_PI * t[k] / 15) - 1))
                             : 6 * (t[k] - 7.5);
    q_error = std::max(q_error, std::abs(q[k] - angle));
  }
  const double length = 10.0;  // spin_up.yaml
  const double violation = largest_violation(joint);
  std::printf(
      "[measured] spin-up, joint vs prescribed, %zu outputs: tip position %.1e L, velocity %.1e "
      "of its largest %.3g; hub force %.1e of the largest %.3g, moment %.1e of the largest "
      "%.3g; q vs the drive %.1e rad (q reaches %.1f); violation %.1e; %.2f + %.2f s\n",
      t.size(), position / length, velocity / v_max, v_max, reaction / f_max, f_max, moment / m_max,
      m_max, q_error, q.back(), violation, prescribed.seconds, joint.seconds);
  ASSERT_EQ(t.size(), a.values("time", "tip").size());
  // The same equations along different step sequences: the error per step is held to rtol of
  // states of order 1 (positions of order L = 10); 10 rtol bounds the difference of two such
  // solutions with room (measured 1.4e-11 for the positions, 4.7e-9 for the velocities)
  EXPECT_LT(position / length, 10 * kRtol);
  EXPECT_LT(velocity / v_max, 10 * kRtol);
  // the reactions are accelerations times masses, the fast axial vibration of the stiff beam
  // (EA / EI = 2000 per unit length squared) amplifying the state's error by its frequency
  // (measured 1e-7): 100 rtol, and a wrong sign, point or missing inertia term is of order 1
  EXPECT_LT(reaction / f_max, 100 * kRtol);
  EXPECT_LT(moment / m_max, 100 * kRtol);
  // the drive equation holds to round-off after the projection (angles up to 14 rad)
  constexpr double kAngleRoundOff = 1e-11;
  EXPECT_LT(q_error, kAngleRoundOff);
  constexpr double kRoundOff = 1e-12;
  EXPECT_LT(violation, kRoundOff);
}

}  // namespace
}  // namespace flexdyn::joints_verification
