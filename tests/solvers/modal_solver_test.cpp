// The linearized equations of the modal analysis: the spin terms' tangent against differences,
// the structure of G and K, the steady spinning state, a free spinning rigid body and the flutter
// of Beck's column under a follower force.

#include "flexdyn/solvers/modal_solver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "support/model_builders.hpp"

namespace flexdyn::solvers {
namespace {

using system::Poses;
using system::SparseMatrix;
using system::Vec3;
using system::Vector;

SpinState spin_about_z(double rate) {
  SpinState s;
  s.axis = Vec3::UnitZ();
  s.center = Vec3::Zero();
  s.rate = rate;
  return s;
}

TEST(ModalSolver, SpinTangentMatchesCentralDifferences) {
  const model::Model m = testing::straight_cantilever(4, 1.0, testing::steel_rod_section());
  const system::Structure s(m);
  const system::DynamicSystem inertia(s, m.rotation_parameters, m.inertia);
  Poses poses = s.initial_poses();
  Vector shift(s.free_dof_count());
  for (int i = 0; i < shift.size(); ++i) shift(i) = 0.02 * std::sin(1.7 * i + 0.3);
  s.apply_increment(poses, shift, 1.0);  // a deformed state off equilibrium
  const SpinState spin = spin_about_z(40.0);
  Vector r, rp, rm;
  SparseMatrix k, scratch;
  double scale = 0.0;
  spin_residual_and_tangent(s, inertia, poses, 0.0, spin, r, k, scale);
  const Eigen::MatrixXd kd(k);
  double worst = 0.0;
  const double h = 1e-6;
  for (int j = 0; j < s.free_dof_count(); ++j) {
    Vector e = Vector::Zero(s.free_dof_count());
    e(j) = 1.0;
    Poses plus = poses, minus = poses;
    s.apply_increment(plus, e, h);
    s.apply_increment(minus, e, -h);
    spin_residual_and_tangent(s, inertia, plus, 0.0, spin, rp, scratch, scale);
    spin_residual_and_tangent(s, inertia, minus, 0.0, spin, rm, scratch, scale);
    const Vector column = (rp - rm) / (2.0 * h);
    worst = std::max(worst, (column - kd.col(j)).norm() / kd.norm());
  }
  EXPECT_LT(worst, 1e-8);
}

TEST(ModalSolver, SteadySpinGivesSkewGyroscopicAndSymmetricStiffness) {
  model::Model m = testing::straight_cantilever(6, 1.0, testing::steel_rod_section());
  const system::Structure s(m);
  const system::DynamicSystem inertia(s, m.rotation_parameters, m.inertia);
  Poses poses = s.initial_poses();
  // spin about an axis tilted from the beam, so that the centrifugal load bends it
  SpinState from = spin_about_z(0.0);
  from.axis = Vec3(0.3, 0.2, 1.0).normalized();
  SpinState to = from;
  to.rate = 60.0;
  StaticSettings settings;
  const IncrementReport rep = solve_steady_spin(s, inertia, 0.0, from, to, settings, poses);
  ASSERT_TRUE(rep.converged) << rep.reason;
  EXPECT_GT((poses.x.back() - m.nodes.back().position).norm(), 1e-4);  // deformed
  const LinearizedSystem sys = linearize(s, inertia, poses, 0.0, to);
  const Eigen::MatrixXd g(sys.g), k(sys.k);
  EXPECT_GT(g.norm(), 0.0);
  EXPECT_LT((g + g.transpose()).norm(), 1e-12 * g.norm());
  EXPECT_LT((k - k.transpose()).norm(), 1e-8 * k.norm());
}

TEST(ModalSolver, SteadySpinStretchesARadialSpringToTheClosedForm) {
  // One element from the axis to a tip mass m at radius L: N = m Omega^2 (L + u) and
  // u = N L / EA give u = m Omega^2 L^2 / (EA - m Omega^2 L).
  model::Section sec = testing::section_of(1.0e4, 1.0e4, 1.0e2, 1.0e2);
  model::Model m = testing::straight_cantilever(1, 2.0, sec);
  m.nodes[1].mass = 3.0;
  m.nodes[1].inertia = Vec3(1.0, 1.0, 1.0);
  const system::Structure s(m);
  const system::DynamicSystem inertia(s, m.rotation_parameters, m.inertia);
  Poses poses = s.initial_poses();
  const double omega = 20.0, mass = 3.0, length = 2.0, ea = 1.0e4;
  StaticSettings settings;
  const IncrementReport rep =
      solve_steady_spin(s, inertia, 0.0, spin_about_z(0.0), spin_about_z(omega), settings, poses);
  ASSERT_TRUE(rep.converged) << rep.reason;
  const double expected =
      mass * omega * omega * length * length / (ea - mass * omega * omega * length);
  EXPECT_NEAR(poses.x[1].x() - length, expected, 1e-10 * expected);
  EXPECT_NEAR(poses.x[1].y(), 0.0, 1e-12);
}

TEST(ModalSolver, FreeRigidBodyInTheSpinningFrame) {
  // A free axisymmetric body (J1 = J2 = 1, J3 = 1.5) turning at Omega about its axis 3, seen in
  // the frame turning with it: translations give s = +-i Omega (x, y) and 0 (z); rotations
  // s = 0 (about axis 3), +-i Omega (the axis fixed in space) and +-i nu with the body-frame
  // nutation rate nu = Omega (J3 - J1) / J1 (Euler's equations linearized). The translations'
  // +-i Omega are double and defective (x = a + v t seen from the turning frame): computed, they
  // split by ~sqrt(eps) Omega, a real part that a conservative problem reports as 0.
  model::Model m;
  model::Node n;
  n.id = "body";
  n.mass = 2.0;
  n.inertia = Vec3(1.0, 1.0, 1.5);
  m.nodes.push_back(n);
  const system::Structure s(m);
  const system::DynamicSystem inertia(s, m.rotation_parameters, m.inertia);
  const double omega = 3.0;
  const LinearizedSystem sys = linearize(s, inertia, s.initial_poses(), 0.0, spin_about_z(omega));
  const EigenReport eig = lowest_modes(sys, 6);
  ASSERT_TRUE(eig.ok) << eig.message;
  EXPECT_FALSE(eig.symmetric);
  ASSERT_EQ(eig.modes.size(), 6u);
  std::vector<double> w;
  int rigid = 0;
  for (const auto& mode : eig.modes) {
    if (mode.rigid) {
      ++rigid;
      continue;
    }
    w.push_back(mode.omega);
    EXPECT_EQ(mode.damping_ratio, 0.0);
  }
  std::sort(w.begin(), w.end());
  const double nu = omega * 0.5;
  ASSERT_EQ(w.size(), 4u);
  EXPECT_EQ(rigid, 2);  // translation along and rotation about the spin axis
  EXPECT_NEAR(w[0], nu, 1e-9 * omega);
  for (int i = 1; i < 4; ++i) EXPECT_NEAR(w[i], omega, 1e-7 * omega);
}

/// Least damping ratio of the clamped-free beam's lowest modes under a follower tip force P
/// (tangential, compressive), about its (straight) static state.
double least_damping_under_follower_force(double p) {
  model::Model m = testing::straight_cantilever(20, 1.0, testing::steel_rod_section());
  m.loads.push_back(
      testing::tip_load(20, Vec3(-p, 0.0, 0.0), Vec3::Zero(), model::LoadFrame::kNode));
  const system::Structure s(m);
  const system::DynamicSystem inertia(s, m.rotation_parameters, m.inertia);
  Poses poses = s.initial_poses();
  StaticSettings settings;
  settings.steps = 1;
  const IncrementReport rep = newton_solve(s, 1.0, settings, poses);
  EXPECT_TRUE(rep.converged) << rep.reason;
  const LinearizedSystem sys = linearize(s, inertia, poses, 1.0, SpinState{});
  const EigenReport eig = lowest_modes(sys, 6);
  EXPECT_TRUE(eig.ok) << eig.message;
  EXPECT_FALSE(eig.symmetric);  // the follower load's stiffness is not symmetric
  double least = 1.0;
  for (const auto& mode : eig.modes) least = std::min(least, mode.damping_ratio);
  return least;
}

TEST(ModalSolver, BecksColumnFluttersAtTheClassicalFollowerLoad) {
  // Beck (1952): a cantilever under a tangential follower force loses stability by flutter
  // (a pair of complex eigenvalues crosses into the right half plane) at P = 20.05 EI / L^2.
  const double ei = testing::steel_rod_section().EI2, p_cr = 20.05 * ei;
  EXPECT_GT(least_damping_under_follower_force(0.9 * p_cr), -1e-8);
  EXPECT_LT(least_damping_under_follower_force(1.1 * p_cr), -1e-3);
  double lo = 0.9 * p_cr, hi = 1.1 * p_cr;
  for (int i = 0; i < 14; ++i) {
    const double mid = 0.5 * (lo + hi);
    (least_damping_under_follower_force(mid) < -1e-6 ? hi : lo) = mid;
  }
  EXPECT_NEAR(0.5 * (lo + hi) / p_cr, 1.0, 5e-3);
}

}  // namespace
}  // namespace flexdyn::solvers
