// Rotation parameters of the paper: conversions, Euler-parameter algebra, kinematic equations
// (eqs 9-13) and the re-basing of the Rodrigues chart. Formulas and conventions are stated in
// parameters.hpp; the comments here only explain how each is evaluated.
#include "flexdyn/rotations/parameters.hpp"

#include <cmath>

namespace flexdyn::rotations {

template Mat3 rotation_from_rodrigues<double>(const Vec3&);
template Mat3 rotation_from_euler<double>(const EulerParameters&);
template Mat3 rodrigues_rate_matrix<double>(const Vec3&);
template Mat3 rodrigues_rate_matrix_inverse<double>(const Vec3&);
template Vec3 rodrigues_curvature<double>(const Vec3&, const Vec3&);
template Vec3 euler_curvature<double>(const EulerParameters&, const EulerParameters&);

EulerParameters euler_from_rotation(const Mat3& r) {
  // Shepperd: 4 eps4^2 = 1 + tr, 4 eps1^2 = 1 + 2 r00 - tr, ...; the largest is the pivot p,
  // computed from the diagonal; the others are (off-diagonal sum or difference) / (4 p).
  const double tr = r.trace();
  const double d0 = r(0, 0), d1 = r(1, 1), d2 = r(2, 2);
  EulerParameters q;
  if (tr >= d0 && tr >= d1 && tr >= d2) {
    const double s = 2.0 * std::sqrt(1.0 + tr);  // 4 eps4
    q.scalar = 0.25 * s;
    q.vec = Vec3(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1)) / s;
  } else if (d0 >= d1 && d0 >= d2) {
    const double s = 2.0 * std::sqrt(1.0 + d0 - d1 - d2);  // 4 eps1
    q.scalar = (r(2, 1) - r(1, 2)) / s;
    q.vec = Vec3(0.25 * s, (r(0, 1) + r(1, 0)) / s, (r(0, 2) + r(2, 0)) / s);
  } else if (d1 >= d2) {
    const double s = 2.0 * std::sqrt(1.0 + d1 - d0 - d2);  // 4 eps2
    q.scalar = (r(0, 2) - r(2, 0)) / s;
    q.vec = Vec3((r(0, 1) + r(1, 0)) / s, 0.25 * s, (r(1, 2) + r(2, 1)) / s);
  } else {
    const double s = 2.0 * std::sqrt(1.0 + d2 - d0 - d1);  // 4 eps3
    q.scalar = (r(1, 0) - r(0, 1)) / s;
    q.vec = Vec3((r(0, 2) + r(2, 0)) / s, (r(1, 2) + r(2, 1)) / s, 0.25 * s);
  }
  if (q.scalar < 0.0) {
    q.scalar = -q.scalar;
    q.vec = -q.vec;
  }
  return normalized(q);
}

Vec3 rodrigues_from_rotation(const Mat3& r) {
  return rodrigues_from_euler(euler_from_rotation(r));
}

Vec3 rodrigues_from_euler(const EulerParameters& q) {
  return (2.0 / q.scalar) * q.vec;
}

Eigen::Matrix<double, 3, 4> rotation_increment_per_euler_parameters(const EulerParameters& q) {
  const double scale = 2.0 / (q.vec.squaredNorm() + q.scalar * q.scalar);
  Eigen::Matrix<double, 3, 4> d;
  d.leftCols<3>() = scale * (q.scalar * Mat3::Identity() - skew<double>(q.vec));
  d.col(3) = -scale * q.vec;
  return d;
}

EulerParameters euler_from_rodrigues(const Vec3& phi) {
  const double eps4 = 1.0 / std::sqrt(1.0 + 0.25 * phi.squaredNorm());
  return EulerParameters{0.5 * eps4 * phi, eps4};
}

Vec3 rotation_vector_from_rodrigues(const Vec3& phi) {
  // psi = f phi, f = 2 atan(x/2) / x with x = |phi|; series 1 - x^2/12 + x^4/80 (next -x^6/448).
  const double x2 = phi.squaredNorm();
  double f;
  if (x2 < kConversionSmallSquared) {
    f = 1.0 - x2 * (1.0 / 12.0 - x2 / 80.0);
  } else {
    const double x = std::sqrt(x2);
    f = 2.0 * std::atan(0.5 * x) / x;
  }
  return f * phi;
}

Vec3 rodrigues_from_rotation_vector(const Vec3& psi) {
  // phi = f psi, f = 2 tan(theta/2) / theta; series 1 + t/12 + t^2/120 (next 17 t^3/20160),
  // t = theta^2.
  const double t = psi.squaredNorm();
  double f;
  if (t < kConversionSmallSquared) {
    f = 1.0 + t * (1.0 / 12.0 + t / 120.0);
  } else {
    const double theta = std::sqrt(t);
    f = 2.0 * std::tan(0.5 * theta) / theta;
  }
  return f * psi;
}

EulerParameters euler_from_rotation_vector(const Vec3& psi) {
  // eps = f psi, f = sin(theta/2) / theta; series 1/2 - t/48 + t^2/3840 (next -t^3/645120).
  const double t = psi.squaredNorm();
  const double theta = std::sqrt(t);
  double f;
  if (t < kConversionSmallSquared) {
    f = 0.5 - t * (1.0 / 48.0 - t / 3840.0);
  } else {
    f = std::sin(0.5 * theta) / theta;
  }
  return EulerParameters{f * psi, std::cos(0.5 * theta)};
}

Vec3 rotation_vector_from_euler(const EulerParameters& q) {
  // psi = f v with (v, w) = sign(eps4) (eps, eps4), f = 2 atan2(|v|, w) / |v|; for |v| << w the
  // series (2/w)(1 - x^2/3 + x^4/5), x = |v|/w (truncation x^6/7).
  double w = q.scalar;
  Vec3 v = q.vec;
  if (w < 0.0) {
    w = -w;
    v = -v;
  }
  const double s2 = v.squaredNorm();
  double f;
  if (s2 < kConversionSmallSquared * w * w) {
    const double x2 = s2 / (w * w);
    f = (2.0 / w) * (1.0 - x2 * (1.0 / 3.0 - x2 / 5.0));
  } else {
    const double s = std::sqrt(s2);
    f = 2.0 * std::atan2(s, w) / s;
  }
  return f * v;
}

Vec4 to_q0123(const EulerParameters& q) {
  return Vec4(q.scalar, q.vec.x(), q.vec.y(), q.vec.z());
}

EulerParameters from_q0123(const Vec4& q0123) {
  return EulerParameters{Vec3(q0123(1), q0123(2), q0123(3)), q0123(0)};
}

EulerParameters compose(const EulerParameters& q1, const EulerParameters& q2) {
  return EulerParameters{q1.scalar * q2.vec + q2.scalar * q1.vec + q1.vec.cross(q2.vec),
                         q1.scalar * q2.scalar - q1.vec.dot(q2.vec)};
}

EulerParameters conjugate(const EulerParameters& q) {
  return EulerParameters{-q.vec, q.scalar};
}

EulerParameters normalized(const EulerParameters& q) {
  const double n = std::sqrt(q.vec.squaredNorm() + q.scalar * q.scalar);
  return EulerParameters{q.vec / n, q.scalar / n};
}

bool rodrigues_is_safe(const EulerParameters& q, double eps4_min) {
  return std::abs(q.scalar) >= eps4_min;
}

EulerParameters euler_rate(const EulerParameters& q, const Vec3& omega_b) {
  // Paper eqs (10)-(11).
  return EulerParameters{0.5 * (q.scalar * omega_b + q.vec.cross(omega_b)),
                         -0.5 * omega_b.dot(q.vec)};
}

Vec3 omega_from_euler_rate(const EulerParameters& q, const EulerParameters& q_dot) {
  // Paper eq (9), corrected: the middle term is (d eps4/dt) eps, not eps4 eps (see header).
  return 2.0 * (q.scalar * q_dot.vec - q_dot.scalar * q.vec - q.vec.cross(q_dot.vec));
}

Vec3 rodrigues_rate(const Vec3& phi, const Vec3& omega_b) {
  // Paper eq (13).
  return omega_b + 0.5 * phi.cross(omega_b) + 0.25 * phi.dot(omega_b) * phi;
}

Vec3 omega_from_rodrigues_rate(const Vec3& phi, const Vec3& phi_dot) {
  // Paper eq (12).
  return (phi_dot - 0.5 * phi.cross(phi_dot)) / (1.0 + 0.25 * phi.squaredNorm());
}

Mat3 chart_rotation(const RodriguesChart& chart) {
  return chart.base * rotation_from_rodrigues(chart.phi);
}

bool chart_needs_rebase(const RodriguesChart& chart, double eps4_min) {
  // eps4 = 1 / sqrt(1 + |phi|^2 / 4); written so that a non-finite phi also asks for a re-base.
  const double eps4 = 1.0 / std::sqrt(1.0 + 0.25 * chart.phi.squaredNorm());
  return !(eps4 >= eps4_min);
}

void rebase(RodriguesChart& chart) {
  const EulerParameters q =
      normalized(compose(euler_from_rotation(chart.base), euler_from_rodrigues(chart.phi)));
  chart.base = rotation_from_euler(q);
  chart.phi.setZero();
}

bool rebase_if_needed(RodriguesChart& chart, double eps4_min) {
  if (!chart_needs_rebase(chart, eps4_min)) return false;
  rebase(chart);
  return true;
}

}  // namespace flexdyn::rotations
