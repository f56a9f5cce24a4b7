#pragma once
// Mesh generation of members (straight lines and circular arcs) and the initial section frame
// E0 of an element. Pure geometry: ids and messages are the reader's business.

#include <optional>
#include <vector>

#include "flexdyn/model/model.hpp"

namespace flexdyn::model {

/// An arc is rejected when its end radii differ by more than this, relative to the larger one.
inline constexpr double kArcRadiusTolerance = 1.0e-9;
/// An arc is rejected when |unit(from - center) x unit(to - center)| is below this: the three
/// points are (nearly) collinear and the plane of the arc is undefined.
inline constexpr double kArcCollinearTolerance = 1.0e-9;
/// An e2 whose part normal to the element axis is shorter than this (for a unit e2) is
/// (nearly) parallel to the axis and defines no section frame.
inline constexpr double kE2ParallelTolerance = 1.0e-6;
/// The default e2 is global z, or global y when |E1 . z| > 1 - kDefaultE2Switch.
inline constexpr double kDefaultE2Switch = 1.0e-6;

enum class ArcError { kNone, kZeroRadius, kRadiiDiffer, kCollinear };

/// Whether from, to and center define a circular arc (equal radii, a plane).
ArcError check_arc(const Vec3& from, const Vec3& to, const Vec3& center);

/// Unit normal of the arc plane, unit((from - center) x (to - center)); check_arc must pass.
Vec3 arc_normal(const Vec3& from, const Vec3& to, const Vec3& center);

/// elements + 1 equally spaced points from `from` to `to`; the end points are exact.
std::vector<Vec3> line_points(const Vec3& from, const Vec3& to, int elements);

/// elements + 1 points on the circle about `center` through `from` and `to`, at equal angles,
/// the shorter way (angle below 180 degrees); radius the mean of the two end radii; the end
/// points are exactly `from` and `to`. check_arc must pass.
std::vector<Vec3> arc_points(const Vec3& from, const Vec3& to, const Vec3& center, int elements);

/// The default approximate section axis 2 of an element with unit axis e1: the arc plane normal
/// for an arc member, otherwise global z, or global y when e1 is within kDefaultE2Switch of z.
Vec3 default_e2(const Vec3& e1, const std::optional<Vec3>& arc_plane_normal);

/// The section frame E0 (columns E1 E2 E3) of an element from x_i to x_j: E1 = unit(x_j - x_i),
/// E2 = e2 projected normal to E1 and normalised, E3 = E1 x E2. nullopt when x_i == x_j, e2 is
/// zero, or e2 is within kE2ParallelTolerance of parallel to E1.
std::optional<Mat3> section_frame(const Vec3& x_i, const Vec3& x_j, const Vec3& e2);

}  // namespace flexdyn::model
