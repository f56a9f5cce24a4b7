#pragma once
// States of a dynamic system (system/dynamics.hpp) written from node poses, for tests and
// benchmarks.

#include "flexdyn/rotations/parameters.hpp"
#include "flexdyn/system/dynamics.hpp"

namespace flexdyn::testing {

/// The rotation-parameter entries b[9...] of a node block of `block` entries (12: Rodrigues
/// vector, 13: Euler parameters) for the rotation c from the node's base orientation.
inline void write_rotation_parameters(int block, const system::Mat3& c, double* b) {
  if (block == 12) {
    const system::Vec3 phi = rotations::rodrigues_from_rotation(c);
    for (int i = 0; i < 3; ++i) b[9 + i] = phi(i);
  } else {
    const rotations::EulerParameters q = rotations::euler_from_rotation(c);
    for (int i = 0; i < 3; ++i) b[9 + i] = q.vec(i);
    b[12] = q.scalar;
  }
}

}  // namespace flexdyn::testing
