#include "flexdyn/joints/joint.hpp"

#include <cmath>

#include "flexdyn/rotations/so3.hpp"

namespace flexdyn::joints {

using rotations::skew;

/// A term's value, its derivative D (3 x 12) and, with motion, its rate and the part of its
/// second time derivative that is not D w'.
struct Joint::TermValue {
  Vec3 value;
  Eigen::Matrix<double, 3, 12> d;
  Vec3 c_b;              // c_b(g) in the second side's axes
  Vec3 rate, quadratic;  // dV/dt = D w + partial_t; d2V/dt2 = D w' + quadratic
  Vec3 partial_t;
};

Joint::Joint(const model::Joint& joint, const model::Node* a, const model::Node* b)
    : type_(joint.type), driven_(joint.drive.has_value()) {
  const Mat3 r_a = a ? a->orientation : Mat3::Identity();
  const Mat3 r_b = b ? b->orientation : Mat3::Identity();
  const Vec3 x_a = a ? a->position : Vec3::Zero();
  const Vec3 x_b = b ? b->position : Vec3::Zero();
  s_a_ = r_a.transpose() * (joint.at - x_a);
  s_b_ = r_b.transpose() * (joint.at - x_b);
  frame_a_ = r_a.transpose() * joint.frame;
  frame_b_ = r_b.transpose() * joint.frame;

  using model::JointType;
  const bool gap_all = type_ == JointType::kRigid || type_ == JointType::kSpherical ||
                       type_ == JointType::kUniversal || type_ == JointType::kRevolute;
  if (gap_all)
    for (int i = 0; i < 3; ++i) add(gap(), global(i));  // the two joint points coincide
  switch (type_) {
    case JointType::kRigid:
    case JointType::kPrismatic:  // no relative rotation: e2.e3 = e3.e1 = e1.e2 = 0
      add(axis_a(1), axis_b(2));
      add(axis_a(2), axis_b(0));
      add(axis_a(0), axis_b(1));
      break;
    case JointType::kUniversal:  // the first axis (on a) stays normal to the second (on b)
      add(axis_a(0), axis_b(1));
      break;
    case JointType::kRevolute:
    case JointType::kCylindrical:  // a's axis e3 stays normal to b's e1 and e2
      add(axis_a(2), axis_b(0));
      add(axis_a(2), axis_b(1));
      break;
    case JointType::kSpherical:
      break;
  }
  if (type_ == JointType::kPrismatic || type_ == JointType::kCylindrical) {
    add(gap(), axis_b(0));  // the joint points move apart along b's axis e3 only
    add(gap(), axis_b(1));
  }
  if (driven_ && type_ == JointType::kRevolute) {
    // sin(q - g) = e1_a . (cos g e2_b - sin g e1_b), zero where q = g
    Term turned = axis_b(1);
    turned.c_b2 = -frame_b_.col(0);
    turned.turns = true;
    add(axis_a(0), turned);
  } else if (driven_ && type_ == JointType::kPrismatic) {
    add(gap(), axis_b(2), true);  // d . e3_b - g
  }
}

bool Joint::has_coordinate() const {
  return type_ == model::JointType::kRevolute || type_ == model::JointType::kPrismatic ||
         type_ == model::JointType::kCylindrical;
}

bool Joint::angular_coordinate() const {
  return type_ == model::JointType::kRevolute || type_ == model::JointType::kCylindrical;
}

void Joint::add(const Term& v, const Term& u, bool minus_drive) {
  products_[count_++] = Product{v, u, minus_drive};
}

Joint::Term Joint::gap() const {
  Term t;
  t.alpha_a = 1.0;
  t.c_a = s_a_;
  t.alpha_b = -1.0;
  t.c_b = -s_b_;
  return t;
}

Joint::Term Joint::axis_a(int i) const {
  Term t;
  t.c_a = frame_a_.col(i);
  return t;
}

Joint::Term Joint::axis_b(int i) const {
  Term t;
  t.c_b = frame_b_.col(i);
  return t;
}

Joint::Term Joint::global(int i) {
  Term t;
  t.k = Vec3::Unit(i);
  return t;
}

Joint::TermValue Joint::term_value(const Term& t, const Side& a, const Side& b, const Drive& d,
                                   bool motion, bool derivative) {
  TermValue out;
  const double cg = t.turns ? std::cos(d.g) : 1.0;
  const double sg = t.turns ? std::sin(d.g) : 0.0;
  out.c_b = cg * t.c_b + sg * t.c_b2;
  // a side that the term does not involve (alpha 0, c 0) adds nothing: skipped
  const bool on_a = t.alpha_a != 0.0 || !t.c_a.isZero(0.0);
  const bool on_b = t.alpha_b != 0.0 || !out.c_b.isZero(0.0) || t.turns;
  out.value = t.k;
  if (on_a) out.value += t.alpha_a * a.x + a.r * t.c_a;
  if (on_b) out.value += t.alpha_b * b.x + b.r * out.c_b;
  if (derivative) {
    // d(R c) = R [dtheta x] c = -R [c x] dtheta
    out.d.block<3, 3>(0, 0) = t.alpha_a * Mat3::Identity();
    out.d.block<3, 3>(0, 3) = -a.r * skew(t.c_a);
    out.d.block<3, 3>(0, 6) = t.alpha_b * Mat3::Identity();
    out.d.block<3, 3>(0, 9) = -b.r * skew(out.c_b);
  }
  if (!motion) return out;
  out.rate.setZero();
  out.quadratic.setZero();
  out.partial_t.setZero();
  if (on_a) {
    out.rate += t.alpha_a * a.v + a.r * a.w.cross(t.c_a);
    out.quadratic += a.r * a.w.cross(a.w.cross(t.c_a));
  }
  if (!on_b) return out;
  // c_b(g(t)): c' = g' dc/dg, c'' = g'' dc/dg - g'^2 c
  Vec3 c_dot = Vec3::Zero(), c_ddot = Vec3::Zero();
  if (t.turns) {
    const Vec3 dc = -sg * t.c_b + cg * t.c_b2;
    c_dot = d.g_dot * dc;
    c_ddot = d.g_ddot * dc - d.g_dot * d.g_dot * out.c_b;
  }
  out.partial_t = b.r * c_dot;
  out.rate += t.alpha_b * b.v + b.r * (b.w.cross(out.c_b) + c_dot);
  // d2(R c)/dt2 = R (w' x c + w x (w x c) + 2 w x c' + c'')
  out.quadratic += b.r * (b.w.cross(b.w.cross(out.c_b)) + 2.0 * b.w.cross(c_dot) + c_ddot);
  return out;
}

/// u^T D for the term t of value v (D its derivative, TermValue::d), without forming D:
/// [alpha_a u^T, (c_a x R_a^T u)^T, alpha_b u^T, (c_b x R_b^T u)^T], since
/// -u^T R [c x] = -(R^T u)^T [c x] = (c x R^T u)^T.
Eigen::Matrix<double, 1, 12> Joint::times_derivative(const Vec3& u, const Term& t,
                                                     const TermValue& v, const Side& a,
                                                     const Side& b) {
  Eigen::Matrix<double, 1, 12> row;
  row.segment<3>(0) = t.alpha_a * u.transpose();
  row.segment<3>(3) = t.c_a.cross(a.r.transpose() * u).transpose();
  row.segment<3>(6) = t.alpha_b * u.transpose();
  row.segment<3>(9) = v.c_b.cross(b.r.transpose() * u).transpose();
  return row;
}

void Joint::evaluate(const Side& a, const Side& b, const Drive& drive, bool motion,
                     Equations& out) const {
  out.phi.resize(count_);
  out.jacobian.resize(count_, 12);
  out.phi_t.resize(count_);
  out.gamma.resize(count_);
  for (int i = 0; i < count_; ++i) {
    const Product& p = products_[i];
    const TermValue v = term_value(p.v, a, b, drive, motion, false);
    const TermValue u = term_value(p.u, a, b, drive, motion, false);
    const double g = p.minus_drive ? 1.0 : 0.0;
    out.phi(i) = v.value.dot(u.value) - g * drive.g;
    // d(V.U)/dz = U^T D_V + V^T D_U
    out.jacobian.row(i) =
        times_derivative(u.value, p.v, v, a, b) + times_derivative(v.value, p.u, u, a, b);
    if (!motion) {
      out.phi_t(i) = out.gamma(i) = 0.0;
      continue;
    }
    out.phi_t(i) = v.partial_t.dot(u.value) + v.value.dot(u.partial_t) - g * drive.g_dot;
    // phi'' = V''.U + 2 V'.U' + V.U'' - g'' = G w' - gamma
    out.gamma(i) =
        -(v.quadratic.dot(u.value) + 2.0 * v.rate.dot(u.rate) + v.value.dot(u.quadratic)) +
        g * drive.g_ddot;
  }
}

/// The mixed second derivative of V . U under the update (rows: the entry of d(V.U)/dz,
/// columns: the increment): D_V^T D_U + D_U^T D_V plus, per side s and per vector,
/// [c_s x][(R_s^T W) x] on the rotation block (W the other vector), from
/// R exp([d x]) exp([e x]) c = R (I + [d x] + [e x] + [d x][e x] + ...) c.
Mat12 Joint::product_second(const Term& vt, const TermValue& v, const Term& ut, const TermValue& u,
                            const Side& a, const Side& b) {
  Mat12 h = v.d.transpose() * u.d + u.d.transpose() * v.d;
  const Vec3 u_a = a.r.transpose() * u.value, v_a = a.r.transpose() * v.value;
  const Vec3 u_b = b.r.transpose() * u.value, v_b = b.r.transpose() * v.value;
  h.block<3, 3>(3, 3) += skew(vt.c_a) * skew(u_a) + skew(ut.c_a) * skew(v_a);
  h.block<3, 3>(9, 9) += skew(v.c_b) * skew(u_b) + skew(u.c_b) * skew(v_b);
  return h;
}

Mat12 Joint::multiplier_tangent(const Side& a, const Side& b, const Drive& drive,
                                const Values& lambda) const {
  Mat12 t = Mat12::Zero();
  for (int i = 0; i < count_; ++i) {
    if (lambda(i) == 0.0) continue;
    const Product& p = products_[i];
    const TermValue v = term_value(p.v, a, b, drive, false);
    const TermValue u = term_value(p.u, a, b, drive, false);
    t += lambda(i) * product_second(p.v, v, p.u, u, a, b);
  }
  return t;
}

Coordinate Joint::coordinate(const Side& a, const Side& b, double reference, bool second) const {
  Coordinate c;
  if (!has_coordinate()) return c;
  const Drive none;
  if (!angular_coordinate()) {  // prismatic: q = d . e3_b
    const Term gt = gap(), et = axis_b(2);
    const TermValue d = term_value(gt, a, b, none, true);
    const TermValue e = term_value(et, a, b, none, true);
    c.q = d.value.dot(e.value);
    c.q_dot = d.rate.dot(e.value) + d.value.dot(e.rate);
    c.gradient = (e.value.transpose() * d.d + d.value.transpose() * e.d).transpose();
    if (second) c.second = product_second(gt, d, et, e, a, b);
    return c;
  }
  // revolute, cylindrical: e1_a = cos q e1_b + sin q e2_b, so q = atan2(e1_a.e2_b, e1_a.e1_b)
  const Term at = axis_a(0), b1t = axis_b(0), b2t = axis_b(1);
  const TermValue e1 = term_value(at, a, b, none, true);
  const TermValue f1 = term_value(b1t, a, b, none, true);
  const TermValue f2 = term_value(b2t, a, b, none, true);
  const double s = e1.value.dot(f2.value), co = e1.value.dot(f1.value);
  const double rho = s * s + co * co;
  const double wrapped = std::atan2(s, co);
  c.q = reference + std::remainder(wrapped - reference, 2.0 * 3.14159265358979323846);
  const Vec12 ds = (f2.value.transpose() * e1.d + e1.value.transpose() * f2.d).transpose();
  const Vec12 dc = (f1.value.transpose() * e1.d + e1.value.transpose() * f1.d).transpose();
  const double s_dot = e1.rate.dot(f2.value) + e1.value.dot(f2.rate);
  const double c_dot = e1.rate.dot(f1.value) + e1.value.dot(f1.rate);
  c.q_dot = (co * s_dot - s * c_dot) / rho;
  c.gradient = (co * ds - s * dc) / rho;
  if (second) {
    const Mat12 hs = product_second(at, e1, b2t, f2, a, b);
    const Mat12 hc = product_second(at, e1, b1t, f1, a, b);
    // d(dq) = (dc ds^T - ds dc^T + c Hs - s Hc) / rho - (c ds - s dc)(2 s ds + 2 c dc)^T / rho^2
    c.second = (ds * dc.transpose() - dc * ds.transpose() + co * hs - s * hc) / rho -
               (co * ds - s * dc) * (2.0 * (s * ds + co * dc)).transpose() / (rho * rho);
  }
  return c;
}

Vec3 Joint::point_a(const Side& a) const {
  return a.x + a.r * s_a_;
}

}  // namespace flexdyn::joints
