// The joint kernel against finite differences and closed forms: every type's equations vanish
// where the joint was assembled, the Jacobian and the multipliers' tangent are the derivatives
// of the equations under Structure::apply_increment's update, phi_t and gamma are the first and
// second time derivatives along a motion, and the joint coordinate counts turns.

#include "flexdyn/joints/joint.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <utility>
#include <vector>

#include "flexdyn/rotations/so3.hpp"

namespace flexdyn::joints {
namespace {

using model::JointType;

constexpr double kPi = 3.14159265358979323846;

Mat3 rotation(const Vec3& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

struct Fixture {
  model::Node a, b;
  model::Joint joint;
};

/// Two nodes with general initial poses and a joint at a third point, axes not along any
/// global or node axis.
Fixture make(JointType type, bool drive) {
  Fixture f;
  f.a.position = Vec3(0.3, -0.2, 0.5);
  f.a.orientation = rotation(Vec3(1, 2, -1), 0.7);
  f.b.position = Vec3(1.0, 0.4, -0.1);
  f.b.orientation = rotation(Vec3(-0.5, 1, 2), -1.1);
  f.joint.type = type;
  f.joint.at = Vec3(0.6, 0.1, 0.2);
  if (type == JointType::kUniversal) {
    const Vec3 e1 = Vec3(1, 1, 0).normalized();
    const Vec3 e2 = Vec3(-1, 1, 2).normalized();
    f.joint.frame.col(0) = e1;
    f.joint.frame.col(1) = e2;
    f.joint.frame.col(2) = e1.cross(e2);
  } else if (type != JointType::kRigid && type != JointType::kSpherical) {
    f.joint.frame = model::joint_frame_from_axis(Vec3(0.3, 0.5, 0.8));
  }
  if (drive) f.joint.drive = model::TimeFunction::constant(0.0);
  return f;
}

Joint kernel(const Fixture& f, bool ground_b) {
  return Joint(f.joint, &f.a, ground_b ? nullptr : &f.b);
}

Side initial(const model::Node& n) {
  Side s;
  s.x = n.position;
  s.r = n.orientation;
  return s;
}

/// z <- z + dz: positions added, R <- R exp([dtheta x]) (Structure::apply_increment).
void apply(Side& a, Side& b, const Vec12& dz) {
  a.x += dz.segment<3>(0);
  a.r = a.r * rotations::exp_so3(Vec3(dz.segment<3>(3)));
  b.x += dz.segment<3>(6);
  b.r = b.r * rotations::exp_so3(Vec3(dz.segment<3>(9)));
}

/// A state away from the constraints: every equation and derivative term is exercised.
void perturb(Side& a, Side& b) {
  Vec12 dz;
  dz << 0.05, -0.03, 0.02, 0.3, -0.2, 0.25, -0.04, 0.06, 0.01, -0.15, 0.35, 0.1;
  apply(a, b, dz);
  a.v = Vec3(0.4, -0.7, 0.2);
  a.w = Vec3(1.3, -0.4, 0.9);
  b.v = Vec3(-0.3, 0.5, 0.6);
  b.w = Vec3(-0.6, 1.1, 0.3);
}

/// The equations at z + dz and at z - dz (under the update), for central differences.
std::pair<Equations, Equations> evaluate_beside(const Joint& j, const Side& a, const Side& b,
                                                const Drive& d, const Vec12& dz) {
  Side ap = a, bp = b, am = a, bm = b;
  apply(ap, bp, dz);
  apply(am, bm, -dz);
  std::pair<Equations, Equations> out;
  j.evaluate(ap, bp, d, false, out.first);
  j.evaluate(am, bm, d, false, out.second);
  return out;
}

struct Case {
  JointType type;
  bool drive;
  bool ground_b;
  int equations;
};

const std::vector<Case>& cases() {
  static const std::vector<Case> c = {
      {JointType::kRigid, false, false, 6},     {JointType::kSpherical, false, false, 3},
      {JointType::kUniversal, false, false, 4}, {JointType::kRevolute, false, false, 5},
      {JointType::kRevolute, true, false, 6},   {JointType::kRevolute, true, true, 6},
      {JointType::kPrismatic, false, false, 5}, {JointType::kPrismatic, true, false, 6},
      {JointType::kPrismatic, true, true, 6},   {JointType::kCylindrical, false, false, 4},
      {JointType::kSpherical, false, true, 3},
  };
  return c;
}

std::string name(const Case& c) {
  return std::string(model::joint_type_name(c.type)) + (c.drive ? " driven" : "") +
         (c.ground_b ? " to ground" : "");
}

Side side_b(const Fixture& f, bool ground_b) {
  return ground_b ? Side{} : initial(f.b);
}

TEST(Joint, EquationsVanishWhereTheJointWasAssembled) {
  for (const Case& c : cases()) {
    const Fixture f = make(c.type, c.drive);
    const Joint j = kernel(f, c.ground_b);
    EXPECT_EQ(j.equations(), c.equations) << name(c);
    EXPECT_EQ(j.equations(), model::constraint_count(f.joint)) << name(c);
    Equations eq;
    j.evaluate(initial(f.a), side_b(f, c.ground_b), Drive{}, false, eq);
    EXPECT_LT(eq.phi.cwiseAbs().maxCoeff(), 1e-15) << name(c);
  }
}

TEST(Joint, JacobianIsTheDerivativeUnderTheUpdate) {
  const double h = 1e-6;
  for (const Case& c : cases()) {
    const Fixture f = make(c.type, c.drive);
    const Joint j = kernel(f, c.ground_b);
    Side a = initial(f.a), b = side_b(f, c.ground_b);
    perturb(a, b);
    const Drive d{0.4, 0.0, 0.0};
    Equations eq;
    j.evaluate(a, b, d, false, eq);
    for (int k = 0; k < 12; ++k) {
      if (c.ground_b && k >= 6) continue;
      const auto [ep, em] = evaluate_beside(j, a, b, d, h * Vec12::Unit(k));
      const Values fd = (ep.phi - em.phi) / (2 * h);
      EXPECT_LT((fd - eq.jacobian.col(k)).cwiseAbs().maxCoeff(), 1e-8) << name(c) << " z" << k;
    }
  }
}

TEST(Joint, MultiplierTangentIsTheDerivativeOfTheConstraintForces) {
  // d/d(dz) of G(z + dz)^T lambda, G evaluated at the updated state
  const double h = 1e-6;
  for (const Case& c : cases()) {
    const Fixture f = make(c.type, c.drive);
    const Joint j = kernel(f, c.ground_b);
    Side a = initial(f.a), b = side_b(f, c.ground_b);
    perturb(a, b);
    const Drive d{-0.3, 0.0, 0.0};
    Values lambda(j.equations());
    for (int i = 0; i < j.equations(); ++i) lambda(i) = 0.7 - 0.45 * i;
    const Mat12 t = j.multiplier_tangent(a, b, d, lambda);
    for (int k = 0; k < 12; ++k) {
      if (c.ground_b && k >= 6) continue;
      const auto [ep, em] = evaluate_beside(j, a, b, d, h * Vec12::Unit(k));
      const Vec12 fd =
          (ep.jacobian.transpose() * lambda - em.jacobian.transpose() * lambda) / (2 * h);
      const int rows = c.ground_b ? 6 : 12;
      EXPECT_LT((fd - t.col(k)).head(rows).cwiseAbs().maxCoeff(), 1e-7) << name(c) << " z" << k;
    }
  }
}

/// Sides moving with constant angular velocity (node axes) and constant acceleration, and a
/// drive g(t) = 0.2 + 0.5 t + 0.3 t^2: phi along the motion, for time derivatives.
struct Motion {
  Side a0, b0;
  Vec3 acc_a = Vec3(0.2, -0.1, 0.3), acc_b = Vec3(-0.4, 0.2, 0.1);
  Side at(double t) const {
    Side a = a0;
    a.x = a0.x + a0.v * t + 0.5 * acc_a * t * t;
    a.v = a0.v + acc_a * t;
    a.r = a0.r * rotations::exp_so3(Vec3(a0.w * t));
    return a;
  }
  Side bt(double t, bool ground_b) const {
    if (ground_b) return Side{};
    Side b = b0;
    b.x = b0.x + b0.v * t + 0.5 * acc_b * t * t;
    b.v = b0.v + acc_b * t;
    b.r = b0.r * rotations::exp_so3(Vec3(b0.w * t));
    return b;
  }
  static Drive drive(double t) { return {0.2 + 0.5 * t + 0.3 * t * t, 0.5 + 0.6 * t, 0.6}; }
};

TEST(Joint, RatesAndAccelerationTermsAreTheTimeDerivatives) {
  const double h = 1e-4;
  for (const Case& c : cases()) {
    const Fixture f = make(c.type, c.drive);
    const Joint j = kernel(f, c.ground_b);
    Motion m;
    m.a0 = initial(f.a);
    m.b0 = side_b(f, c.ground_b);
    perturb(m.a0, m.b0);
    if (c.ground_b) m.b0 = Side{};
    const double t0 = 0.3;
    Equations e0, ep, em;
    j.evaluate(m.at(t0), m.bt(t0, c.ground_b), Motion::drive(t0), true, e0);
    j.evaluate(m.at(t0 + h), m.bt(t0 + h, c.ground_b), Motion::drive(t0 + h), false, ep);
    j.evaluate(m.at(t0 - h), m.bt(t0 - h, c.ground_b), Motion::drive(t0 - h), false, em);
    Vec12 w, w_dot;
    const Side a = m.at(t0), b = m.bt(t0, c.ground_b);
    w << a.v, a.w, b.v, b.w;
    const Vec3 acc_b = c.ground_b ? Vec3(Vec3::Zero()) : m.acc_b;
    w_dot << m.acc_a, Vec3::Zero(), acc_b, Vec3::Zero();
    const Values rate = (ep.phi - em.phi) / (2 * h);
    const Values second = (ep.phi - 2 * e0.phi + em.phi) / (h * h);
    const Values rate_kernel = e0.jacobian * w + e0.phi_t;
    const Values second_kernel = e0.jacobian * w_dot - e0.gamma;
    EXPECT_LT((rate - rate_kernel).cwiseAbs().maxCoeff(), 1e-7) << name(c);
    EXPECT_LT((second - second_kernel).cwiseAbs().maxCoeff(), 1e-5) << name(c);
  }
}

TEST(Joint, RevoluteCoordinateIsTheRelativeAngleCountedThroughTurns) {
  for (bool ground_b : {false, true}) {
    const Fixture f = make(JointType::kRevolute, false);
    const Joint j = kernel(f, ground_b);
    const Vec3 axis = f.joint.frame.col(2);
    double reference = 0.0;
    for (int k = 1; k <= 40; ++k) {
      // a turns by q about the joint axis through the joint point: the joint holds exactly
      const double q = 0.25 * k;  // beyond two full turns
      const Mat3 turn = rotation(axis, q);
      Side a = initial(f.a);
      a.r = turn * f.a.orientation;
      a.x = f.joint.at + turn * (f.a.position - f.joint.at);
      const Side b = side_b(f, ground_b);
      Equations eq;
      j.evaluate(a, b, Drive{}, false, eq);
      EXPECT_LT(eq.phi.cwiseAbs().maxCoeff(), 1e-14);
      const Coordinate c = j.coordinate(a, b, reference, false);
      EXPECT_NEAR(c.q, q, 1e-13) << k;
      reference = c.q;
    }
  }
}

TEST(Joint, PrismaticCoordinateIsTheRelativeDisplacementAlongTheAxis) {
  const Fixture f = make(JointType::kPrismatic, false);
  const Joint j = kernel(f, false);
  Side a = initial(f.a);
  a.x += 0.37 * f.joint.frame.col(2);
  Equations eq;
  j.evaluate(a, initial(f.b), Drive{}, false, eq);
  EXPECT_LT(eq.phi.cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NEAR(j.coordinate(a, initial(f.b), 0.0, false).q, 0.37, 1e-15);
}

TEST(Joint, DriveEquationVanishesWhereTheCoordinateEqualsTheDrive) {
  const Fixture f = make(JointType::kRevolute, true);
  const Joint j = kernel(f, false);
  const double q = 2.0;
  const Mat3 turn = rotation(f.joint.frame.col(2), q);
  Side a = initial(f.a);
  a.r = turn * f.a.orientation;
  a.x = f.joint.at + turn * (f.a.position - f.joint.at);
  Equations eq;
  j.evaluate(a, initial(f.b), Drive{q, 0, 0}, false, eq);
  EXPECT_LT(std::abs(eq.phi(5)), 1e-15);
  j.evaluate(a, initial(f.b), Drive{q - 0.1, 0, 0}, false, eq);
  EXPECT_NEAR(eq.phi(5), std::sin(0.1), 1e-14);  // sin(q - g)
}

TEST(Joint, CoordinateDerivativesAgreeWithDifferences) {
  const double h = 1e-6;
  for (JointType type : {JointType::kRevolute, JointType::kPrismatic, JointType::kCylindrical}) {
    const Fixture f = make(type, false);
    const Joint j = kernel(f, false);
    Side a = initial(f.a), b = initial(f.b);
    perturb(a, b);
    const Coordinate c = j.coordinate(a, b, 0.0, true);
    Vec12 w;
    w << a.v, a.w, b.v, b.w;
    EXPECT_NEAR(c.q_dot, c.gradient.dot(w), 1e-13);
    for (int k = 0; k < 12; ++k) {
      Side ap = a, bp = b, am = a, bm = b;
      apply(ap, bp, h * Vec12::Unit(k));
      apply(am, bm, -h * Vec12::Unit(k));
      const Coordinate cp = j.coordinate(ap, bp, c.q, false);
      const Coordinate cm = j.coordinate(am, bm, c.q, false);
      EXPECT_NEAR((cp.q - cm.q) / (2 * h), c.gradient(k), 1e-8) << k;
      const Vec12 fd = (cp.gradient - cm.gradient) / (2 * h);
      EXPECT_LT((fd - c.second.col(k)).cwiseAbs().maxCoeff(), 1e-7)
          << model::joint_type_name(type) << " z" << k;
    }
  }
}

}  // namespace
}  // namespace flexdyn::joints
