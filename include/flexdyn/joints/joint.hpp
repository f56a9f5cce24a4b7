#pragma once
// One joint between two sides (a node, or the ground): its constraint equations, their exact
// Jacobian, the second-derivative term that the multipliers bring into the static tangent, the
// acceleration-level right side of the dynamics, and the joint coordinate. No model file, no
// solver: system/ assembles joints beside the elements (docs/joints.md).
//
// Variables of a joint: z = (x_a, theta_a, x_b, theta_b), 12 entries: each side's position
// increment (global) and rotation increment in that node's current axes, R <- R exp([theta x]),
// the update of Structure::apply_increment; velocities w = (v_a, omega_a, v_b, omega_b) in the
// same components. The ground is a side with x = 0, R = I, v = omega = 0 (its columns of the
// Jacobian are computed and not used).
//
// Every equation is a scalar product of two vectors V . U (minus the drive g for a prismatic
// drive), each vector of the form alpha_a x_a + R_a c_a + alpha_b x_b + R_b c_b + k with
// constants alpha, c (in node axes) and k (global): the gap between the two joint points, an
// axis attached to one side, or a fixed global direction. A revolute drive turns the attached
// vector of the second side by g(t) about the axis.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "flexdyn/model/model.hpp"

namespace flexdyn::joints {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat12 = Eigen::Matrix<double, 12, 12>;

inline constexpr int kMaxEquations = 6;
/// Per-equation values and Jacobian rows; fixed capacity, no allocation.
using Values = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxEquations, 1>;
using Rows = Eigen::Matrix<double, Eigen::Dynamic, 12, Eigen::RowMajor, kMaxEquations, 12>;

/// Current motion of one side of a joint.
struct Side {
  Vec3 x = Vec3::Zero();      // node position (global)
  Mat3 r = Mat3::Identity();  // node orientation, columns b1 b2 b3
  Vec3 v = Vec3::Zero();      // velocity (global)
  Vec3 w = Vec3::Zero();      // angular velocity (node axes)
};

/// The drive function's value and time derivatives now (statics: the value at the load factor).
struct Drive {
  double g = 0.0, g_dot = 0.0, g_ddot = 0.0;
};

/// The constraint equations phi(z, t) = 0 at one state.
struct Equations {
  Values phi;     // values
  Rows jacobian;  // G = d phi / dz
  Values phi_t;   // partial time derivative: d phi / dt = G w + phi_t
  Values gamma;   // acceleration level: G w' = gamma (velocity-quadratic and time terms)
};

/// The joint coordinate q (revolute, cylindrical: the angle, counted through full turns from a
/// reference; prismatic: the relative displacement along the axis) and its derivatives.
struct Coordinate {
  double q = 0.0;
  double q_dot = 0.0;
  Vec12 gradient = Vec12::Zero();  // dq / dz
  Mat12 second = Mat12::Zero();    // d/d(dz) of dq/dz under the update (rows: dq/dz entry)
};

class Joint {
 public:
  /// `a`, `b`: the model's nodes of the joint (nullptr for the ground), for their initial
  /// positions and orientations.
  Joint(const model::Joint& joint, const model::Node* a, const model::Node* b);

  model::JointType type() const { return type_; }
  int equations() const { return count_; }
  bool has_coordinate() const;
  bool angular_coordinate() const;
  bool driven() const { return driven_; }

  /// phi, G, and with `motion` phi_t and gamma (which need the sides' velocities).
  void evaluate(const Side& a, const Side& b, const Drive& drive, bool motion,
                Equations& out) const;

  /// sum_i lambda_i d/d(dz) (d phi_i / dz) under the update: rows the entry of d phi / dz,
  /// columns the increment; the multipliers' part of the static tangent.
  Mat12 multiplier_tangent(const Side& a, const Side& b, const Drive& drive,
                           const Values& lambda) const;

  /// The joint coordinate; an angle within pi of `reference` (the continuous count of turns).
  /// `second` also fills Coordinate::second.
  Coordinate coordinate(const Side& a, const Side& b, double reference, bool second) const;

  /// The joint point as attached to side a (global).
  Vec3 point_a(const Side& a) const;

 private:
  /// alpha_a x_a + R_a c_a + alpha_b x_b + R_b c_b(g) + k, with c_b(g) = cos g c_b + sin g c_b2
  /// when `turns` (the revolute drive), else c_b.
  struct Term {
    double alpha_a = 0.0, alpha_b = 0.0;
    Vec3 c_a = Vec3::Zero(), c_b = Vec3::Zero(), c_b2 = Vec3::Zero(), k = Vec3::Zero();
    bool turns = false;
  };
  /// V . U - (minus_drive ? g : 0)
  struct Product {
    Term v, u;
    bool minus_drive = false;
  };
  struct TermValue;

  /// The term's value; with `derivative` its TermValue::d, with `motion` its rates.
  static TermValue term_value(const Term& t, const Side& a, const Side& b, const Drive& d,
                              bool motion, bool derivative = true);
  static Eigen::Matrix<double, 1, 12> times_derivative(const Vec3& u, const Term& t,
                                                       const TermValue& v, const Side& a,
                                                       const Side& b);
  static Mat12 product_second(const Term& vt, const TermValue& v, const Term& ut,
                              const TermValue& u, const Side& a, const Side& b);
  void add(const Term& v, const Term& u, bool minus_drive = false);
  Term gap() const;
  Term axis_a(int i) const;
  Term axis_b(int i) const;
  static Term global(int i);

  model::JointType type_;
  bool driven_ = false;
  Vec3 s_a_, s_b_;          // joint point in node axes (ground: global)
  Mat3 frame_a_, frame_b_;  // joint frame e1 e2 e3 in node axes (ground: global)
  Product products_[kMaxEquations];
  int count_ = 0;
};

}  // namespace flexdyn::joints
