// Statics with joints: the saddle-point Newton against the same constraints written as supports,
// closed forms of a hinge with a torsion spring and of a simply supported beam, a rigid joint
// against one node, the tangent with multipliers and springs against differences, and the
// message for a mechanism.

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "flexdyn/solvers/static_solver.hpp"
#include "flexdyn/system/structure.hpp"
#include "support/joint_builders.hpp"
#include "support/model_builders.hpp"

namespace flexdyn::solvers {
namespace {

using model::JointType;
using model::Vec3;

/// A beam along x from the origin, n elements, length 1, no supports.
model::Model free_beam(int n, const model::Section& section) {
  model::Model m = testing::straight_cantilever(n, 1.0, section);
  m.supports.clear();
  return m;
}

/// The beam on a revolute joint to the ground at its left end (axis z) and a joint of type
/// `right` at its right end, a force at mid-span.
model::Model pinned_beam(int n, const model::Section& section, JointType right, const Vec3& load) {
  model::Model m = free_beam(n, section);
  m.joints.push_back(
      testing::make_joint("left", JointType::kRevolute, 0, model::kGround, Vec3::Zero()));
  m.joints.push_back(testing::make_joint("right", right, n, model::kGround, Vec3(1, 0, 0)));
  m.loads.push_back(testing::tip_load(n / 2, load, Vec3::Zero()));
  return m;
}

system::Poses solve(const model::Model& m, int steps, StaticReport* out = nullptr,
                    model::StaticSolver solver = model::StaticSolver::kNewton) {
  const system::Structure s(m);
  StaticSettings settings;
  settings.steps = steps;
  settings.solver = solver;
  system::Poses p = s.initial_poses();
  const StaticReport r = solve_static(s, settings, p, {});
  EXPECT_TRUE(r.ok) << r.message;
  if (out) *out = r;
  return p;
}

TEST(JointStatics, RevoluteJointsToGroundEqualHingeSupports) {
  // pinned-pinned beam under a mid-span load: the same constraints as supports of ux uy uz rx ry
  const model::Model joints = pinned_beam(10, testing::section_of(1e7, 4e6, 2e3, 1e3),
                                          JointType::kRevolute, Vec3(0, -50, 0));
  model::Model supports = joints;
  supports.joints.clear();
  for (int n : {0, 10}) {
    model::Support hinge;
    hinge.node = n;
    hinge.fixed = {true, true, true, true, true, false};
    supports.supports.push_back(hinge);
  }
  const system::Poses a = solve(joints, 3), b = solve(supports, 3);
  for (std::size_t n = 0; n < a.x.size(); ++n) {
    EXPECT_LT((a.x[n] - b.x[n]).norm(), 1e-12) << n;
    EXPECT_LT((a.r[n] - b.r[n]).norm(), 1e-11) << n;
  }
  EXPECT_LT(a.x[5].y(), -1e-3);  // it did bend
}

TEST(JointStatics, SimplySupportedBeamAgainstTheLinearSolution) {
  // Timoshenko beam, central load P: w = P L^3 / (48 EI) + P L / (4 GA) (e.g. Timoshenko & Gere,
  // Mechanics of Materials). Both ends on revolute joints to the ground (pins): the axial force
  // that the pins add grows with w^2, negligible at this small load.
  const double ea = 1e9, ga = 4e8, ei = 1e3, p = 1e-3;
  const int n = 64;
  const model::Model m =
      pinned_beam(n, testing::section_of(ea, ga, 2e3, ei), JointType::kRevolute, Vec3(0, -p, 0));
  const system::Poses x = solve(m, 1);
  const double w = p / (48 * ei) + p / (4 * ga);
  // one-point-integrated linear elements converge at order 2: (1/64)^2 ~ 2.4e-4 relative
  EXPECT_NEAR(-x.x[n / 2].y() / w, 1.0, 5e-4);
}

TEST(JointStatics, HingeWithTorsionSpringAgainstItsClosedForm) {
  // a stiff bar on a hinge with a torsion spring k, dead tip load P normal to the bar at rest:
  // equilibrium k theta = P L cos(theta), solved here by Newton on the scalar equation
  const double k = 2.0, p = 3.0, l = 1.0;
  model::Model m = free_beam(4, testing::section_of(1e12, 1e12, 1e12, 1e12));
  model::Joint hinge =
      testing::make_joint("hinge", JointType::kRevolute, 0, model::kGround, Vec3::Zero());
  hinge.spring = testing::joint_spring(k);
  m.joints.push_back(hinge);
  m.loads.push_back(testing::tip_load(4, Vec3(0, p, 0), Vec3::Zero()));
  StaticReport report;
  const system::Poses x = solve(m, 4, &report);
  double theta = 1.0;
  for (int it = 0; it < 50; ++it)
    theta -= (k * theta - p * l * std::cos(theta)) / (k + p * l * std::sin(theta));
  EXPECT_NEAR(std::atan2(x.x[4].y(), x.x[4].x()), theta, 1e-9);
  const system::Structure s(m);
  const model::JointResult r = s.joints().results(x, {}, 1.0, false, x.multipliers)[0];
  EXPECT_NEAR(r.q, theta, 1e-9);
  // the hinge's reaction on the bar balances the load; the spring's moment k theta about z
  EXPECT_NEAR(r.force.y(), -p, 1e-8);
  EXPECT_NEAR(r.moment.z(), -k * theta, 1e-8);
}

TEST(JointStatics, RigidJointWeldsTwoNodesLikeOne) {
  const model::Section sec = testing::section_of(1e7, 4e6, 2e3, 1e3);
  const model::Model one = [&] {
    model::Model m = testing::straight_cantilever(4, 1.0, sec);
    m.loads.push_back(testing::tip_load(4, Vec3(0, 20, -15), Vec3(3, 0, 0)));
    return m;
  }();
  // the same beam with node 2 split into two nodes at the same place, welded by a rigid joint
  model::Model two = one;
  model::Node copy = two.nodes[2];
  copy.id = "2b";
  two.nodes.push_back(copy);
  const int split = static_cast<int>(two.nodes.size()) - 1;
  two.elements[2].node_i = split;
  two.joints.push_back(testing::make_joint("weld", JointType::kRigid, 2, split, copy.position));
  const system::Poses a = solve(one, 5), b = solve(two, 5);
  for (std::size_t n = 0; n < a.x.size(); ++n) EXPECT_LT((a.x[n] - b.x[n]).norm(), 1e-11) << n;
  EXPECT_LT((b.x[split] - b.x[2]).norm(), 1e-14);
  EXPECT_GT(a.x[4].norm(), 0.1);
}

TEST(JointStatics, TangentWithMultipliersAndSpringsMatchesDifferences) {
  for (int variant = 0; variant < 4; ++variant) {
    model::Model m = free_beam(3, testing::section_of(1e3, 5e2, 30, 20));
    model::Joint hinge = testing::make_joint("hinge", JointType::kRevolute, 0, model::kGround,
                                             Vec3(0, 0.1, 0), Vec3(0.2, 0.3, 1));
    hinge.spring = testing::joint_spring(5.0, 0.0, 0.2);
    m.joints.push_back(hinge);
    m.joints.push_back(
        testing::make_joint("slide", JointType::kPrismatic, 3, 1, Vec3(1, 0, 0), Vec3(1, 1, 0)));
    m.joints.push_back(
        testing::make_joint("ball", JointType::kUniversal, 2, model::kGround, Vec3(0.6, 0, 0)));
    m.joints.back().frame = model::Mat3::Identity();
    m.loads.push_back(testing::tip_load(3, Vec3(0, 2, 1), Vec3::Zero()));
    if (variant == 1) {
      m.joints.resize(1);
      m.joints[0].spring.reset();
    }
    if (variant == 2) {
      m.joints.erase(m.joints.begin());
      m.joints.pop_back();
    }
    if (variant == 3) {
      m.joints.erase(m.joints.begin(), m.joints.begin() + 2);
    }
    const system::Structure s(m);
    system::Poses p = s.initial_poses();
    system::Vector dz(s.free_dof_count());
    for (int i = 0; i < dz.size(); ++i) dz(i) = 0.03 * std::sin(1.7 * i + 0.3);
    s.apply_increment(p, dz, 1.0);
    for (int i = 0; i < p.multipliers.size(); ++i) p.multipliers(i) = 1.5 * std::cos(0.9 * i);
    system::Vector r, rp, rm;
    system::SparseMatrix k, unused;
    double scale = 0;
    s.residual_and_tangent(p, 1.0, r, k, scale);
    const Eigen::MatrixXd kd(k);
    const double h = 1e-6;
    for (int c = 0; c < s.free_dof_count(); ++c) {
      system::Poses plus = p, minus = p;
      s.apply_increment(plus, system::Vector::Unit(s.free_dof_count(), c), h);
      s.apply_increment(minus, system::Vector::Unit(s.free_dof_count(), c), -h);
      s.residual_and_tangent(plus, 1.0, rp, unused, scale);
      s.residual_and_tangent(minus, 1.0, rm, unused, scale);
      EXPECT_LT(((rp - rm) / (2 * h) - kd.col(c)).cwiseAbs().maxCoeff(),
                2e-5 * kd.cwiseAbs().maxCoeff())
          << c;
    }
    // and the constraint Jacobian G
    system::Vector phi, phi_p, phi_m;
    system::SparseMatrix g, gu;
    s.constraints(p, 1.0, phi, g);
    const Eigen::MatrixXd gd(g);
    for (int c = 0; c < s.free_dof_count(); ++c) {
      system::Poses plus = p, minus = p;
      s.apply_increment(plus, system::Vector::Unit(s.free_dof_count(), c), h);
      s.apply_increment(minus, system::Vector::Unit(s.free_dof_count(), c), -h);
      s.constraints(plus, 1.0, phi_p, gu);
      s.constraints(minus, 1.0, phi_m, gu);
      EXPECT_LT(((phi_p - phi_m) / (2 * h) - gd.col(c)).cwiseAbs().maxCoeff(), 1e-8) << c;
    }
  }
}

TEST(JointStatics, NewtonConvergesQuadratically) {
  model::Model m = free_beam(8, testing::section_of(1e5, 4e4, 2e2, 1e2));
  model::Joint hinge =
      testing::make_joint("hinge", JointType::kRevolute, 0, model::kGround, Vec3::Zero());
  hinge.spring = testing::joint_spring(50.0);
  m.joints.push_back(hinge);
  m.joints.push_back(
      testing::make_joint("ball", JointType::kSpherical, 8, model::kGround, Vec3(1, 0, 0)));
  m.loads.push_back(testing::tip_load(4, Vec3(0, 30, 10), Vec3(0, 0, 2)));
  StaticReport report;
  solve(m, 1, &report);
  const auto& res = report.increments.back().residuals;
  ASSERT_GE(res.size(), 4u);
  // the last full iterations: the residual at least squares (within a factor) once below 1e-3
  bool quadratic = false;
  for (std::size_t i = 1; i + 1 < res.size(); ++i)
    if (res[i] < 1e-3 && res[i + 1] < 1e2 * res[i] * res[i]) quadratic = true;
  EXPECT_TRUE(quadratic);
}

TEST(JointStatics, LevenbergMarquardtSolvesTheSameModels) {
  // the paper's solver with the multipliers as unknowns beside the rotation parameters: the
  // same equilibria as Newton's on a spring hinge with a large rotation, a pinned beam and a
  // driven hinge
  const model::Section stiff = testing::section_of(1e7, 4e6, 2e3, 1e3);
  model::Model spring = free_beam(4, testing::section_of(1e5, 4e4, 2e2, 1e2));
  model::Joint hinge =
      testing::make_joint("hinge", JointType::kRevolute, 0, model::kGround, Vec3::Zero());
  hinge.spring = testing::joint_spring(2.0);
  spring.joints.push_back(hinge);
  spring.loads.push_back(testing::tip_load(4, Vec3(0, 3, 0), Vec3::Zero()));
  const model::Model pinned = pinned_beam(8, stiff, JointType::kSpherical, Vec3(0, -40, 10));
  // the sphere leaves the spin about the beam's axis to the beam's torsion: held by the pin
  model::Model driven = free_beam(2, testing::section_of(1e6, 1e6, 1e6, 1e6));
  model::Joint motor =
      testing::make_joint("motor", JointType::kRevolute, 0, model::kGround, Vec3::Zero());
  motor.drive = model::TimeFunction("2*t", [](double t) { return 2.0 * t; });
  driven.joints.push_back(motor);
  driven.loads.push_back(testing::tip_load(2, Vec3(0, -1, 0), Vec3::Zero()));
  for (const model::Model* m : {&std::as_const(spring), &pinned, &std::as_const(driven)}) {
    const system::Poses newton = solve(*m, 4);
    StaticReport report;
    const system::Poses lm = solve(*m, 4, &report, model::StaticSolver::kLevenbergMarquardt);
    for (std::size_t n = 0; n < newton.x.size(); ++n) {
      EXPECT_LT((lm.x[n] - newton.x[n]).norm(), 1e-9) << n;
      EXPECT_LT((lm.r[n] - newton.r[n]).norm(), 1e-9) << n;
    }
    EXPECT_LT((lm.multipliers - newton.multipliers).norm(), 1e-6 * newton.multipliers.norm());
  }
}

TEST(JointStatics, MechanismIsNamedNotASingularMatrix) {
  model::Model m = free_beam(4, testing::section_of(1e5, 4e4, 2e2, 1e2));
  m.joints.push_back(
      testing::make_joint("hinge", JointType::kRevolute, 0, model::kGround, Vec3::Zero()));
  m.loads.push_back(testing::tip_load(4, Vec3(0, 1, 0), Vec3::Zero()));
  const system::Structure s(m);
  system::Poses p = s.initial_poses();
  const StaticReport r = solve_static(s, StaticSettings{}, p, {});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("mechanism"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("'hinge' (revolute)"), std::string::npos) << r.message;
}

TEST(JointStatics, DriveFollowsTheLoadFactor) {
  // a bar on a driven hinge: q = drive(factor) at every load step, the moment balances a load
  model::Model m = free_beam(2, testing::section_of(1e6, 1e6, 1e6, 1e6));
  model::Joint hinge =
      testing::make_joint("motor", JointType::kRevolute, 0, model::kGround, Vec3::Zero());
  hinge.drive = model::TimeFunction("2*t", [](double t) { return 2.0 * t; });
  m.joints.push_back(hinge);
  m.loads.push_back(testing::tip_load(2, Vec3(0, -1, 0), Vec3::Zero()));
  const system::Poses x = solve(m, 4);
  // node 0's axis b1 (along the bar at rest) points at the drive's angle
  EXPECT_NEAR(std::atan2(x.r[0](1, 0), x.r[0](0, 0)), 2.0, 1e-12);
  const system::Structure s(m);
  const model::JointResult r = s.joints().results(x, {}, 1.0, false, x.multipliers)[0];
  EXPECT_NEAR(r.q, 2.0, 1e-12);
  // the hinge holds the load's moment about the pivot, (x, y, 0) x (0, -1, 0) at the bent tip
  EXPECT_NEAR(r.moment.z(), x.x[2].x(), 1e-12);
  EXPECT_NEAR(r.force.y(), 1.0, 1e-12);
}

}  // namespace
}  // namespace flexdyn::solvers
