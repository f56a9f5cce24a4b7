#include "flexdyn/model/mesh.hpp"

#include <Eigen/Geometry>  // cross products
#include <cmath>

namespace flexdyn::model {

ArcError check_arc(const Vec3& from, const Vec3& to, const Vec3& center) {
  const Vec3 a = from - center;
  const Vec3 b = to - center;
  const double ra = a.norm();
  const double rb = b.norm();
  if (ra == 0.0 || rb == 0.0) return ArcError::kZeroRadius;
  if (std::abs(ra - rb) > kArcRadiusTolerance * std::max(ra, rb)) return ArcError::kRadiiDiffer;
  if ((a / ra).cross(b / rb).norm() < kArcCollinearTolerance) return ArcError::kCollinear;
  return ArcError::kNone;
}

Vec3 arc_normal(const Vec3& from, const Vec3& to, const Vec3& center) {
  return (from - center).cross(to - center).normalized();
}

std::vector<Vec3> line_points(const Vec3& from, const Vec3& to, int elements) {
  std::vector<Vec3> points;
  points.reserve(static_cast<std::size_t>(elements) + 1);
  for (int k = 0; k <= elements; ++k) {
    const double s = static_cast<double>(k) / elements;
    // (1 - s) from + s to is exact at both ends.
    points.push_back(k == elements ? to : Vec3((1.0 - s) * from + s * to));
  }
  return points;
}

std::vector<Vec3> arc_points(const Vec3& from, const Vec3& to, const Vec3& center, int elements) {
  const Vec3 a = from - center;
  const Vec3 b = to - center;
  const Vec3 n = a.cross(b).normalized();
  const Vec3 u = a.normalized();  // in-plane unit vector towards `from`
  const Vec3 v = n.cross(u);      // in-plane, 90 degrees ahead of u towards `to`
  const double angle = std::atan2(a.cross(b).norm(), a.dot(b));  // in (0, pi)
  const double radius = 0.5 * (a.norm() + b.norm());
  std::vector<Vec3> points;
  points.reserve(static_cast<std::size_t>(elements) + 1);
  points.push_back(from);
  for (int k = 1; k < elements; ++k) {
    const double phi = angle * k / elements;
    points.push_back(center + radius * (std::cos(phi) * u + std::sin(phi) * v));
  }
  points.push_back(to);
  return points;
}

Vec3 default_e2(const Vec3& e1, const std::optional<Vec3>& arc_plane_normal) {
  if (arc_plane_normal) return *arc_plane_normal;
  if (std::abs(e1.z()) > 1.0 - kDefaultE2Switch) return Vec3::UnitY();
  return Vec3::UnitZ();
}

std::optional<Mat3> section_frame(const Vec3& x_i, const Vec3& x_j, const Vec3& e2) {
  const Vec3 axis = x_j - x_i;
  const double length = axis.norm();
  const double e2_length = e2.norm();
  if (length == 0.0 || e2_length == 0.0 || !std::isfinite(length)) return std::nullopt;
  const Vec3 e1 = axis / length;
  const Vec3 hint = e2 / e2_length;
  const Vec3 normal_part = hint - hint.dot(e1) * e1;
  const double normal_length = normal_part.norm();
  if (normal_length < kE2ParallelTolerance) return std::nullopt;
  Mat3 frame;
  frame.col(0) = e1;
  frame.col(1) = normal_part / normal_length;
  frame.col(2) = frame.col(0).cross(frame.col(1));
  return frame;
}

}  // namespace flexdyn::model
