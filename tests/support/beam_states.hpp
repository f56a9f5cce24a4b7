#pragma once
// One Reissner beam element (elements/beam.hpp) in an arbitrary deformed state, for the element
// tests and the element benchmarks.

#include <cmath>
#include <random>

#include "flexdyn/elements/beam.hpp"
#include "flexdyn/rotations/so3.hpp"

namespace flexdyn::testing {

/// An element's data and the poses of its two nodes.
struct BeamState {
  elements::BeamGeometry g;
  elements::BeamStiffness c;
  elements::NodePose i, j;
};

/// exp of a random axis (uniform in the cube [-1, 1]^3, normalized) times a random angle up to
/// `max_angle` (radians).
inline elements::Mat3 random_rotation(std::mt19937& rng, double max_angle) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const elements::Vec3 axis(u(rng), u(rng), u(rng));
  return rotations::exp_so3<double>(
      elements::Vec3(axis.normalized() * max_angle * std::abs(u(rng))));
}

/// An element of length 2 with an arbitrary section frame and node frames, deformed by
/// finite displacements (up to 0.3) and rotations (up to 0.6 rad, tens of degrees),
/// stiffnesses of different sizes; `seed` draws the frames, displacements and rotations.
inline BeamState deformed_element(unsigned seed) {
  using elements::Mat3;
  using elements::Vec3;
  std::mt19937 rng(seed);
  BeamState f;
  const Mat3 e0 = random_rotation(rng, 3.0);
  const Vec3 x0_i(0.3, -0.2, 0.1);
  const Vec3 x0_j = x0_i + 2.0 * e0.col(0);
  const Mat3 r0_i = random_rotation(rng, 3.0);
  const Mat3 r0_j = random_rotation(rng, 3.0);
  f.g.l0 = 2.0;
  f.g.frame0 = e0;
  f.g.r0_i = r0_i;
  f.g.r0_j = r0_j;
  f.g.s_i = r0_i.transpose() * e0;
  f.g.s_j = r0_j.transpose() * e0;
  f.c.force = Vec3(1.0e3, 4.0e2, 3.0e2);
  f.c.moment = Vec3(50.0, 80.0, 120.0);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  f.i.x = x0_i + Vec3(u(rng), u(rng), u(rng));
  f.j.x = x0_j + Vec3(u(rng), u(rng), u(rng));
  f.i.r = random_rotation(rng, 0.6) * r0_i;
  f.j.r = random_rotation(rng, 0.6) * r0_j;
  return f;
}

}  // namespace flexdyn::testing
