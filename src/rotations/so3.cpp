// The SO(3) maps are templates in so3.hpp; this unit instantiates them for double so that
// compile errors in the templates surface when the library builds.
#include "flexdyn/rotations/so3.hpp"

namespace flexdyn::rotations {
template Mat3 exp_so3<double>(const Vec3&);
template Vec3 log_so3<double>(const Mat3&);
template LogWithHalfAngle<double> log_so3_with_half_angle<double>(const Mat3&);
template Mat3 right_jacobian<double>(const Vec3&);
template Mat3 left_jacobian<double>(const Vec3&);
template Mat3 right_jacobian_inverse<double>(const Vec3&);
template Mat3 left_jacobian_inverse<double>(const Vec3&);
}  // namespace flexdyn::rotations
