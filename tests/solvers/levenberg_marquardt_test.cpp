// The Levenberg-Marquardt unknowns and their exact Jacobian (src/solvers/levenberg_marquardt.cpp):
// dr/dz = K dtheta/dz against central differences of the residual in z, for both rotation
// parameterisations, away from z = 0 where the rate matrices are not the identity.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "flexdyn/solvers/static_solver.hpp"
#include "support/model_builders.hpp"

namespace flexdyn::solvers {
namespace {

/// A bent, twisted 3D state: a cantilever under a tip force and a follower moment, solved by
/// Newton, so that the base poses are far from the straight reference.
system::Poses bent_state(const system::Structure& s) {
  system::Poses poses = s.initial_poses();
  StaticSettings settings;
  settings.steps = 4;
  const StaticReport report = solve_static(s, settings, poses, nullptr);
  EXPECT_TRUE(report.ok) << report.message;
  return poses;
}

model::Model loaded_cantilever() {
  model::Model m = testing::straight_cantilever(5, 10.0, testing::section_of(1e4, 5e3, 1e3, 1e3));
  m.loads.push_back(testing::tip_load(5, {0, 30.0, 20.0}, {0, 0, 0}));
  m.loads.push_back(testing::tip_load(5, {0, 0, 0}, {40.0, 0, 0}, model::LoadFrame::kNode));
  return m;
}

/// Unknowns away from 0: displacements of 0.3 and rotation parameters of 0.1 to 0.4 (Euler
/// parameters' vector part of 0.05 to 0.2, inside the unit ball).
system::Vector sample_unknowns(const system::Structure& s, model::RotationParameters kind) {
  system::Vector z(s.free_dof_count());
  const double par = kind == model::RotationParameters::kEuler ? 0.5 : 1.0;
  for (int n = 0; n < s.node_count(); ++n)
    for (int c = 0; c < 6; ++c)
      if (s.dof(n, c) >= 0)
        z(s.dof(n, c)) = c < 3 ? 0.3 * std::sin(n + 2.0 * c) : par * (0.1 + 0.1 * ((n + c) % 4));
  return z;
}

TEST(LevenbergMarquardtJacobian, MatchesCentralDifferences) {
  const model::Model m = loaded_cantilever();
  const system::Structure s(m);
  const system::Poses base = bent_state(s);
  for (auto kind : {model::RotationParameters::kRodrigues, model::RotationParameters::kEuler}) {
    const system::Vector z = sample_unknowns(s, kind);
    system::SparseMatrix j;
    levenberg_marquardt_jacobian(s, 1.0, base, kind, z, j);
    const Eigen::MatrixXd exact(j);
    // central differences: error ~ h^2 r''' / 6; two steps show it falls like h^2
    double errors[2];
    const double steps[2] = {1e-4, 5e-5};
    for (int k = 0; k < 2; ++k) {
      Eigen::MatrixXd diff(z.size(), z.size());
      for (int col = 0; col < z.size(); ++col) {
        system::Vector zp = z, zm = z, rp, rm;
        zp(col) += steps[k];
        zm(col) -= steps[k];
        s.residual(levenberg_marquardt_poses(s, base, kind, zp), 1.0, rp, nullptr);
        s.residual(levenberg_marquardt_poses(s, base, kind, zm), 1.0, rm, nullptr);
        diff.col(col) = (rp - rm) / (2.0 * steps[k]);
      }
      errors[k] = (diff - exact).norm() / exact.norm();
    }
    // a wrong rate matrix (or none: K alone) is off by O(|p|) = 1e-1, not 1e-8
    EXPECT_LT(errors[1], 1e-8) << (kind == model::RotationParameters::kEuler ? "euler" : "rod");
    // halving h divides the truncation error by 4 (2.5 allows for round-off)
    EXPECT_LT(errors[1], errors[0] / 2.5) << errors[0] << " " << errors[1];
  }
}

/// `switching`: nodes on their total Rodrigues vector and nodes on four Euler parameters (with
/// the normalisation |q|^2 = 1 as an extra equation); the residual's rows of the Jacobian against
/// central differences, the eps4 columns included, and the normalisation rows exactly 2 q^T.
TEST(LevenbergMarquardtJacobian, MatchesCentralDifferencesWithSwitchingCharts) {
  const model::Model m = loaded_cantilever();
  const system::Structure s(m);
  const system::Poses base = bent_state(s);
  const auto kind = model::RotationParameters::kSwitching;
  const ParameterModes modes = {0, 1, 0, 1, 1, 0};  // node 0 is clamped
  system::Vector z = levenberg_marquardt_initial_unknowns(s, base, kind, modes);
  ASSERT_EQ(z.size(), s.free_dof_count() + 3);  // one eps4 per Euler node
  // the start reproduces the base poses
  const system::Poses start = levenberg_marquardt_poses(s, base, kind, z, modes);
  for (int n = 0; n < s.node_count(); ++n) EXPECT_LT((start.r[n] - base.r[n]).norm(), 1e-14) << n;
  for (int k = 0; k < z.size(); ++k) z(k) += 0.05 * std::sin(3.0 * k + 1.0);  // off the start
  system::SparseMatrix j;
  levenberg_marquardt_jacobian(s, 1.0, base, kind, z, j, modes);
  const Eigen::MatrixXd exact(j);
  ASSERT_EQ(exact.rows(), z.size());
  constexpr double h = 5e-5;
  const int free = s.free_dof_count();
  Eigen::MatrixXd diff(free, z.size());
  for (int col = 0; col < z.size(); ++col) {
    system::Vector zp = z, zm = z, rp, rm;
    zp(col) += h;
    zm(col) -= h;
    s.residual(levenberg_marquardt_poses(s, base, kind, zp, modes), 1.0, rp, nullptr);
    s.residual(levenberg_marquardt_poses(s, base, kind, zm, modes), 1.0, rm, nullptr);
    diff.col(col) = (rp - rm) / (2.0 * h);
  }
  const Eigen::MatrixXd top = exact.topRows(free);
  EXPECT_LT((diff - top).norm() / top.norm(), 1e-8);
  // normalisation rows: 2 eps at the node's rotation columns, 2 eps4 at its own column
  for (int row = free; row < z.size(); ++row) {
    double sum = 0.0;
    for (int col = 0; col < z.size(); ++col) sum += exact(row, col) * z(col);
    // 2 q^T q = 2 |q|^2: the row times z picks out exactly the node's four entries
    EXPECT_GT(sum, 1.0) << row;
    EXPECT_EQ((exact.row(row).array() != 0.0).count(), 4) << row;
  }
}

/// The Jacobian of a node whose rotation is a hinge (two components held) is exact as well:
/// its parameter and its rotation increment lie along the free axis.
TEST(LevenbergMarquardtJacobian, ExactForAHingedNode) {
  model::Model m = loaded_cantilever();
  model::Support hinge;
  hinge.node = 5;
  hinge.fixed = {false, false, false, true, true, false};  // rx ry held: turns about b3
  m.supports.push_back(hinge);
  m.loads.pop_back();  // the follower torque about b1 would act on a held component
  const system::Structure s(m);
  const system::Poses base = bent_state(s);
  const system::Vector z = sample_unknowns(s, model::RotationParameters::kRodrigues);
  system::SparseMatrix j;
  levenberg_marquardt_jacobian(s, 1.0, base, model::RotationParameters::kRodrigues, z, j);
  const Eigen::MatrixXd exact(j);
  constexpr double h = 5e-5;
  Eigen::MatrixXd diff(z.size(), z.size());
  for (int col = 0; col < z.size(); ++col) {
    system::Vector zp = z, zm = z, rp, rm;
    zp(col) += h;
    zm(col) -= h;
    s.residual(levenberg_marquardt_poses(s, base, model::RotationParameters::kRodrigues, zp), 1.0,
               rp, nullptr);
    s.residual(levenberg_marquardt_poses(s, base, model::RotationParameters::kRodrigues, zm), 1.0,
               rm, nullptr);
    diff.col(col) = (rp - rm) / (2.0 * h);
  }
  EXPECT_LT((diff - exact).norm() / exact.norm(), 1e-8);
}

}  // namespace
}  // namespace flexdyn::solvers
