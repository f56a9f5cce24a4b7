// Global equilibrium of a deformed 3D frame, read back from the result files: the reactions
// (reactions.csv) balance the applied loads, forces and moments about the origin, at every load
// step. Statics of a free body (REFERENCE.md 5 states the dynamic counterpart: the momentum
// balance of a free structure); it holds for any mesh, so it checks the element's internal
// force and moment balance, the load and support bookkeeping, and the result writers together.
// Lever arms are the deformed positions from nodes.csv; follower loads (frame: node) are turned
// to global components with the node's Euler parameters from nodes.csv.

#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "run.hpp"
#include "verification/verification_helpers.hpp"

namespace flexdyn::verification {
namespace {

/// Rotation matrix of Euler parameters q0 (scalar) q1 q2 q3:
/// R = (q0^2 - q.q) I + 2 q q^T + 2 q0 [q x].
Mat3 rotation_of(const Eigen::Vector4d& q) {
  const Vec3 v = q.tail<3>();
  Mat3 skew;
  skew << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return (q(0) * q(0) - v.squaredNorm()) * Mat3::Identity() + 2 * v * v.transpose() +
         2 * q(0) * skew;
}

struct NodeState {
  Vec3 x;
  Mat3 r;
};

struct Imbalance {
  double force = 0, moment = 0;  // relative to the load's force and moment scales
  int steps = 0;
};

/// Runs the model through run_model_file and sums reactions and loads at every load factor.
Imbalance equilibrium(const model::Model& m, const std::string& name) {
  const auto dir = fresh_directory(name);
  app::RunOptions options;
  options.out_dir = dir.string();
  options.quiet = true;
  EXPECT_EQ(app::run_model_file(m, options), app::kExitOk);
  const Csv nodes = read_csv(dir / "nodes.csv");
  const Csv reactions = read_csv(dir / "reactions.csv");
  std::map<double, std::map<std::string, NodeState>> state;
  for (std::size_t i = 0; i < nodes.rows.size(); ++i) {
    const Eigen::Vector4d q(nodes.value(i, "q0"), nodes.value(i, "q1"), nodes.value(i, "q2"),
                            nodes.value(i, "q3"));
    state[nodes.value(i, "time")][nodes.rows[i][nodes.column("node")]] = {
        Vec3(nodes.value(i, "x"), nodes.value(i, "y"), nodes.value(i, "z")), rotation_of(q)};
  }
  std::map<double, std::pair<Vec3, Vec3>> total;  // factor -> (force, moment about origin)
  std::map<double, std::pair<double, double>> scale;
  for (std::size_t i = 0; i < reactions.rows.size(); ++i) {
    const double t = reactions.value(i, "time");
    const Vec3 f(reactions.value(i, "Fx"), reactions.value(i, "Fy"), reactions.value(i, "Fz"));
    const Vec3 mo(reactions.value(i, "Mx"), reactions.value(i, "My"), reactions.value(i, "Mz"));
    const Vec3 x = state.at(t).at(reactions.rows[i][reactions.column("node")]).x;
    if (!total.count(t)) total[t] = {Vec3::Zero(), Vec3::Zero()};  // Eigen does not zero
    total[t].first += f;
    total[t].second += mo + x.cross(f);
  }
  for (auto& [t, sums] : total) {
    double force_scale = 0, moment_scale = 0;
    for (const auto& load : m.loads) {
      const NodeState& s = state.at(t).at(m.nodes[load.node].id);
      const bool follower = load.frame == model::LoadFrame::kNode;
      const Vec3 f = t * (follower ? Vec3(s.r * load.force) : load.force);
      const Vec3 mo = t * (follower ? Vec3(s.r * load.moment) : load.moment);
      sums.first += f;
      sums.second += mo + s.x.cross(f);
      force_scale += f.norm();
      moment_scale += mo.norm() + s.x.norm() * f.norm();
    }
    scale[t] = {force_scale, moment_scale};
  }
  Imbalance worst;
  for (const auto& [t, sums] : total) {
    if (t == 0.0) continue;  // unloaded: no scale to compare with
    worst.force = std::max(worst.force, sums.first.norm() / scale[t].first);
    worst.moment = std::max(worst.moment, sums.second.norm() / scale[t].second);
    ++worst.steps;
  }
  return worst;
}

TEST(Reactions, BalanceTheLoadsOfADeformed3DFrame) {
  // Newton stops at a scaled residual of 1e-10 of max(|f_ext|, |reactions|) on the free
  // components; the imbalance is the sum of those residual components over all 17 nodes (at
  // most sqrt(6 x 17) ~ 10 times the norm) and their lever arms: 1e-9 relative.
  constexpr double kRelativeTolerance = 1e-9;
  io::ReadResult read = io::read_model_file(std::string(FLEXDYN_SOURCE_DIR) +
                                            "/tests/verification/models/frame3d.yaml");
  ASSERT_TRUE(read.model) << (read.errors.empty() ? "" : io::format_diagnostic(read.errors[0]));
  const Imbalance imbalance = equilibrium(*read.model, "reactions_frame3d");
  std::printf("  relative kinematics: force imbalance %.2e, moment imbalance %.2e (%d steps)\n",
              imbalance.force, imbalance.moment, imbalance.steps);
  EXPECT_EQ(imbalance.steps, read.model->analysis.steps);
  EXPECT_LT(imbalance.force, kRelativeTolerance);
  EXPECT_LT(imbalance.moment, kRelativeTolerance);
}

// The paper's interpolated kinematics is not objective: an element's internal forces carry a
// net moment (docs/statics.md), so its reactions balance the forces but not the moments. This
// is recorded, not required: the test asserts only the force balance, and prints the moment.
TEST(Reactions, PaperKinematicsBalancesTheForces) {
  constexpr double kRelativeTolerance = 1e-9;  // as above
  io::ReadResult read = io::read_model_file(std::string(FLEXDYN_SOURCE_DIR) +
                                            "/tests/verification/models/frame3d.yaml");
  ASSERT_TRUE(read.model);
  read.model->kinematics = model::Kinematics::kPaper;
  const Imbalance imbalance = equilibrium(*read.model, "reactions_frame3d_paper");
  std::printf("  paper kinematics: force imbalance %.2e, moment imbalance %.2e\n", imbalance.force,
              imbalance.moment);
  EXPECT_LT(imbalance.force, kRelativeTolerance);
}

}  // namespace
}  // namespace flexdyn::verification
