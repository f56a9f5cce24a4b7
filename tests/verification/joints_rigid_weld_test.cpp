// Two nodes welded by a `rigid` joint are one node (exact, grade A), through the program. A
// small flexible cantilever of 4 elements (unequal bending stiffnesses, section axes skewed by
// e2, so that bending, twist and stretch couple) under gravity and a time-varying tip force and
// moment, once as one member and once split at its middle into two members whose end nodes
// `mid` and `mid2` coincide and are welded by a rigid joint.
//
// The lumped masses and rotary inertias of `mid` and `mid2` add up to those of the single middle
// node (each element gives each of its nodes half of its own, MODEL_FORMAT.md), and a rigid
// joint makes the two nodes move as one: the semi-discrete equations of motion of the two
// models are the same, and so are the static equilibria. Checks:
// - dynamics: every node's history (position, velocity, orientation, angular velocity) in
//   nodes.csv is the same in both models to the integration tolerance, and the difference is an
//   integration error: it falls when rtol falls;
// - statics (Newton, saddle point with the multipliers): the same equilibrium to the solver's
//   tolerance;
// - the weld holds to round-off (summary.json constraint_position, constraint_velocity).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "joints_helpers.hpp"

namespace flexdyn::joints_verification {
namespace {

namespace dv = dynamics_verification;

constexpr double kTEnd = 3.0, kEvery = 0.02;

/// The cantilever along x, length 1, clamped at `root`; `welded`: split at x = 0.5 into members
/// `inner` (root-mid) and `outer` (mid2-tip) with the weld `weld`, else the member `beam`.
/// `analysis` is the analysis line's content; `dynamic`: the tip load varies as sin(4 t).
std::string cantilever_yaml(bool welded, const std::string& analysis, bool dynamic) {
  std::ostringstream y;
  y << "title: cantilever " << (welded ? "welded at its middle" : "in one piece") << "\n"
    << "analysis: {" << analysis << "}\n"
    << "gravity: [0, 0, -1]\n"
    << "sections:\n"
    << "  - {id: s, EA: 100, GA2: 50, GA3: 40, GJ: 1, EI2: 2, EI3: 1, rhoA: 1, rhoJ: 0.02, "
       "rhoI2: 0.01, rhoI3: 0.015}\n"
    << "nodes:\n"
    << "  - {id: root, position: [0, 0, 0]}\n"
    << "  - {id: tip, position: [1, 0, 0]}\n";
  if (welded) {
    y << "  - {id: mid, position: [0.5, 0, 0]}\n"
      << "  - {id: mid2, position: [0.5, 0, 0]}\n"
      << "members:\n"
      << "  - {id: inner, section: s, from: root, to: mid, elements: 2, e2: [0, 0.6, 0.8]}\n"
      << "  - {id: outer, section: s, from: mid2, to: tip, elements: 2, e2: [0, 0.6, 0.8]}\n"
      << "joints:\n"
      << "  - {id: weld, type: rigid, nodes: [mid, mid2]}\n";
  } else {
    y << "members:\n"
      << "  - {id: beam, section: s, from: root, to: tip, elements: 4, e2: [0, 0.6, 0.8]}\n";
  }
  y << "supports:\n  - {node: root, fix: all}\n"
    << "loads:\n"
    << "  - {node: tip, force: [0, 0.4, 0.2], moment: [0.1, 0, 0.05]"
    << (dynamic ? ", scale: \"sin(4*t)\"}\n" : "}\n") << "output: {every: " << num(kEvery)
    << ", elements: none, vtk: false}\n";
  return y.str();
}

/// The node of the one-piece model and the node(s) of the welded one at the same place.
struct NodePair {
  const char* whole;
  const char* welded;
};
constexpr NodePair kPairs[] = {{"beam/1", "inner/1"},
                               {"beam/2", "mid"},
                               {"beam/2", "mid2"},
                               {"beam/3", "outer/1"},
                               {"tip", "tip"}};

/// Largest differences between the two models' histories: positions (over the tip's largest
/// displacement), velocities (over the largest tip speed), orientations (rad), angular
/// velocities (over the largest at the tip; none at rest, in statics).
struct Difference {
  double position = 0.0, velocity = 0.0, rotation = 0.0, omega = 0.0;
  double largest() const { return std::max({position, velocity, rotation, omega}); }
};

Difference history_difference(const Table& whole, const Table& welded) {
  double u_max = 0.0, v_max = 0.0, w_max = 0.0;
  for (std::size_t r = 0; r < whole.rows.size(); ++r) {
    if (whole.ids[r] != "tip") continue;
    const auto& row = whole.rows[r];
    const auto at = [&](const char* c) { return row[whole.column(c)]; };
    u_max = std::max(u_max, Vec3(at("ux"), at("uy"), at("uz")).norm());
    v_max = std::max(v_max, Vec3(at("vx"), at("vy"), at("vz")).norm());
    w_max = std::max(w_max, Vec3(at("wx"), at("wy"), at("wz")).norm());
  }
  Difference d;
  const auto largest = [&](const char* a, const char* b, const char* c, const NodePair& p) {
    double out = 0.0;
    for (const char* column : {a, b, c})
      out = std::max(
          out, largest_difference(whole.values(column, p.whole), welded.values(column, p.welded)));
    return out;
  };
  for (const NodePair& p : kPairs) {
    d.position = std::max(d.position, largest("x", "y", "z", p) / u_max);
    if (v_max > 0.0) d.velocity = std::max(d.velocity, largest("vx", "vy", "vz", p) / v_max);
    if (w_max > 0.0) d.omega = std::max(d.omega, largest("wx", "wy", "wz", p) / w_max);
    std::vector<std::vector<double>> q(8);
    const char* names[] = {"q0", "q1", "q2", "q3"};
    for (int c = 0; c < 4; ++c) {
      q[c] = whole.values(names[c], p.whole);
      q[4 + c] = welded.values(names[c], p.welded);
    }
    EXPECT_EQ(q[0].size(), q[4].size());
    for (std::size_t k = 0; k < std::min(q[0].size(), q[4].size()); ++k)
      d.rotation =
          std::max(d.rotation,
                   dv::rotation_distance(dv::rotation_of_q({q[0][k], q[1][k], q[2][k], q[3][k]}),
                                         dv::rotation_of_q({q[4][k], q[5][k], q[6][k], q[7][k]})));
  }
  return d;
}

struct Comparison {
  Difference difference;
  double violation = 0.0, seconds = 0.0;
  std::size_t outputs = 0;
};

Comparison compare_dynamics(double rtol) {
  const std::string analysis = "type: dynamic, t_end: " + num(kTEnd) + ", rtol: " + num(rtol) +
                               ", atol: " + num(1e-2 * rtol);
  const std::string tag = "_" + std::to_string(static_cast<int>(std::lround(-std::log10(rtol))));
  const ProgramRun whole =
      run_yaml(cantilever_yaml(false, analysis, true), "joints_weld_whole" + tag);
  const ProgramRun welded =
      run_yaml(cantilever_yaml(true, analysis, true), "joints_weld_welded" + tag);
  Comparison c;
  EXPECT_EQ(whole.exit_code, 0) << whole.stderr_text;
  EXPECT_EQ(welded.exit_code, 0) << welded.stderr_text;
  if (whole.exit_code != 0 || welded.exit_code != 0) return c;
  const Table a = read_table(whole.out / "nodes.csv"), b = read_table(welded.out / "nodes.csv");
  c.difference = history_difference(a, b);
  c.violation = largest_violation(welded);
  c.seconds = whole.seconds + welded.seconds;
  c.outputs = a.values("time", "tip").size();
  return c;
}

TEST(JointsRigidWeld, DynamicsOfTwoWeldedNodesIsThatOfOneNode) {
  constexpr double kRtol = 1e-10, kCoarseRtol = 1e-8;
  const Comparison fine = compare_dynamics(kRtol);
  const Comparison coarse = compare_dynamics(kCoarseRtol);
  std::printf(
      "[measured] rigid weld, dynamics, %zu outputs: rtol %g: positions %.1e, velocities %.1e, "
      "rotations %.1e rad, angular velocities %.1e (relative to the tip's largest); rtol %g: "
      "%.1e, %.1e, %.1e, %.1e; weld violation %.1e; %.2f s\n",
      fine.outputs, kRtol, fine.difference.position, fine.difference.velocity,
      fine.difference.rotation, fine.difference.omega, kCoarseRtol, coarse.difference.position,
      coarse.difference.velocity, coarse.difference.rotation, coarse.difference.omega,
      fine.violation, fine.seconds + coarse.seconds);
  EXPECT_EQ(fine.outputs, static_cast<std::size_t>(std::lround(kTEnd / kEvery)) + 1);
  // The same equations integrated along different step sequences: the histories differ by the
  // integration error, a modest multiple of rtol (global error ~ rtol times the growth over 3
  // s, a few periods of the first bending mode); 1000 rtol bounds it with room and still sees a
  // weld that lets the halves slip or a lumped inertia counted twice (differences of order 1).
  EXPECT_LT(fine.difference.largest(), 1e3 * kRtol);
  EXPECT_LT(coarse.difference.largest(), 1e3 * kCoarseRtol);
  // an integration error falls with the tolerance (by about 100 here; 10 allows scatter)
  constexpr double kMinimumDecrease = 10.0;
  EXPECT_LT(fine.difference.largest() * kMinimumDecrease, coarse.difference.largest());
  constexpr double kRoundOff = 1e-12;
  EXPECT_LT(fine.violation, kRoundOff);
}

TEST(JointsRigidWeld, StaticsOfTwoWeldedNodesIsThatOfOneNode) {
  // the tip loads without their time scale, gravity too, raised by the load factor in 4 steps
  // of Newton
  const std::string analysis = "type: static, steps: 4, tolerance: 1.0e-12";
  const ProgramRun whole =
      run_yaml(cantilever_yaml(false, analysis, false), "joints_weld_static_whole");
  const ProgramRun welded =
      run_yaml(cantilever_yaml(true, analysis, false), "joints_weld_static_welded");
  ASSERT_EQ(whole.exit_code, 0) << whole.stderr_text;
  ASSERT_EQ(welded.exit_code, 0) << welded.stderr_text;
  const Table a = read_table(whole.out / "nodes.csv"), b = read_table(welded.out / "nodes.csv");
  const Difference d = history_difference(a, b);
  const auto ux = a.values("ux", "tip"), uy = a.values("uy", "tip"), uz = a.values("uz", "tip");
  const double tip = Vec3(ux.back(), uy.back(), uz.back()).norm();
  std::printf(
      "[measured] rigid weld, statics (%zu load steps): positions %.1e of the tip "
      "displacement, rotations %.1e rad; tip displacement at full load %.4f L\n",
      uz.size() - 1, d.position, d.rotation, tip);
  // the model deflects visibly (a nonlinear equilibrium, not the unloaded state)
  EXPECT_GT(tip, 0.05);
  // Newton to a scaled residual of 1e-12, quadratic convergence: the two equilibria agree to
  // a few orders above round-off
  constexpr double kSolverTolerance = 1e-10;
  EXPECT_LT(d.position, kSolverTolerance);
  EXPECT_LT(d.rotation, kSolverTolerance);
}

}  // namespace
}  // namespace flexdyn::joints_verification
