#include "flexdyn/elements/beam.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <random>

#include "flexdyn/rotations/so3.hpp"
#include "support/beam_states.hpp"

namespace flexdyn::elements {
namespace {

using rotations::exp_so3;
using testing::BeamState;
using testing::deformed_element;
using testing::random_rotation;

// Central differences with step h have truncation error ~h^2 f''' and round-off ~eps/h:
// h = 1e-5 balances them near 1e-10 relative; 1e-6 relative leaves a wide margin.
constexpr double kFdStep = 1.0e-5;
constexpr double kFdRelTol = 1.0e-6;

/// The flexdyn update of one of the 12 components: x + h e_k or R exp(h [e_k x]).
NodePose perturbed(const NodePose& p, int local, double h) {
  NodePose out = p;
  if (local < 3) {
    out.x(local) += h;
  } else {
    Vec3 d = Vec3::Zero();
    d(local - 3) = h;
    out.r = p.r * exp_so3<double>(d);
  }
  return out;
}

void perturb(const BeamState& f, int k, double h, NodePose& i, NodePose& j) {
  i = k < 6 ? perturbed(f.i, k, h) : f.i;
  j = k >= 6 ? perturbed(f.j, k - 6, h) : f.j;
}

class BeamKinematics : public ::testing::TestWithParam<Kinematics> {};

TEST_P(BeamKinematics, ReferenceStateIsStrainFree) {
  BeamState f = deformed_element(1);
  f.i.r = f.g.r0_i;
  f.j.r = f.g.r0_j;
  f.i.x = Vec3(0.3, -0.2, 0.1);
  f.j.x = f.i.x + f.g.l0 * f.g.frame0.col(0);
  const BeamSection s = section_state(GetParam(), f.g, f.c, f.i, f.j);
  EXPECT_LT(s.gamma.norm(), 1e-15);
  EXPECT_LT(s.kappa.norm(), 1e-15);
  Vec12 force;
  internal_forces(GetParam(), f.g, f.c, f.i, f.j, force);
  EXPECT_LT(force.norm(), 1e-11);
}

TEST_P(BeamKinematics, ForcesAreTheGradientOfTheEnergy) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const BeamState f = deformed_element(seed);
    Vec12 force;
    internal_forces(GetParam(), f.g, f.c, f.i, f.j, force);
    ASSERT_GT(force.norm(), 1.0);  // a deformed state, not a trivial check
    for (int k = 0; k < 12; ++k) {
      NodePose ip, jp, im, jm;
      perturb(f, k, kFdStep, ip, jp);
      perturb(f, k, -kFdStep, im, jm);
      const double fd = (strain_energy(GetParam(), f.g, f.c, ip, jp) -
                         strain_energy(GetParam(), f.g, f.c, im, jm)) /
                        (2.0 * kFdStep);
      EXPECT_NEAR(force(k), fd, kFdRelTol * force.norm()) << "seed " << seed << " dof " << k;
    }
  }
}

TEST_P(BeamKinematics, TangentIsTheDerivativeOfTheForces) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const BeamState f = deformed_element(seed);
    Vec12 force, force_only;
    Mat12 k;
    internal_forces_and_tangent(GetParam(), f.g, f.c, f.i, f.j, force, k);
    internal_forces(GetParam(), f.g, f.c, f.i, f.j, force_only);
    EXPECT_LT((force - force_only).norm(), 1e-12 * force.norm());
    for (int col = 0; col < 12; ++col) {
      NodePose ip, jp, im, jm;
      perturb(f, col, kFdStep, ip, jp);
      perturb(f, col, -kFdStep, im, jm);
      Vec12 fp, fm;
      internal_forces(GetParam(), f.g, f.c, ip, jp, fp);
      internal_forces(GetParam(), f.g, f.c, im, jm, fm);
      const Vec12 fd = (fp - fm) / (2.0 * kFdStep);
      EXPECT_LT((k.col(col) - fd).norm(), kFdRelTol * k.norm())
          << "seed " << seed << " col " << col;
    }
  }
}

/// Internal forces of an element are self-equilibrated: zero resultant force and moment.
TEST_P(BeamKinematics, InternalForcesAreSelfEquilibrated) {
  const BeamState f = deformed_element(7);
  Vec12 q;
  internal_forces(GetParam(), f.g, f.c, f.i, f.j, q);
  const Vec3 fi = q.segment<3>(0), fj = q.segment<3>(6);
  const Vec3 mi = f.i.r * q.segment<3>(3), mj = f.j.r * q.segment<3>(9);  // to global
  EXPECT_LT((fi + fj).norm(), 1e-12 * q.norm());  // translation invariance of the energy
  const Vec3 moment = f.i.x.cross(fi) + f.j.x.cross(fj) + mi + mj;
  if (GetParam() == Kinematics::kRelative) {
    EXPECT_LT(moment.norm(), 1e-11 * q.norm());  // rotation invariance of the energy
  } else {
    // The paper's energy is not invariant under rigid rotations, so its internal moments are
    // not balanced: a free element under its own internal forces would gain angular momentum.
    EXPECT_GT(moment.norm(), 1e-6 * q.norm());
  }
}

INSTANTIATE_TEST_SUITE_P(BothKinematics, BeamKinematics,
                         ::testing::Values(Kinematics::kRelative, Kinematics::kPaper));

TEST(RelativeKinematics, IsObjectiveForArbitraryFrames) {
  const BeamState f = deformed_element(3);
  std::mt19937 rng(11);
  const Mat3 q = random_rotation(rng, 2.5);
  const Vec3 shift(4.0, -1.0, 2.0);
  NodePose i2{q * f.i.x + shift, q * f.i.r}, j2{q * f.j.x + shift, q * f.j.r};
  const BeamSection a = section_state(Kinematics::kRelative, f.g, f.c, f.i, f.j);
  const BeamSection b = section_state(Kinematics::kRelative, f.g, f.c, i2, j2);
  EXPECT_LT((a.gamma - b.gamma).norm(), 1e-13);
  EXPECT_LT((a.kappa - b.kappa).norm(), 1e-13);
}

/// A bent element, and the same element turned rigidly by 1 rad about an oblique axis.
struct RigidlyTurnedPair {
  BeamGeometry g;  // along global x, section frame and node frames = global axes
  BeamStiffness c;
  NodePose i, j, i_turned, j_turned;
};

RigidlyTurnedPair rigidly_turned_pair() {
  RigidlyTurnedPair p;
  const Mat3 q = exp_so3<double>(Vec3(Vec3(0.3, -0.5, 0.8).normalized()));
  const Mat3 bend = exp_so3<double>(Vec3(0.05, 0.2, -0.1));
  p.i = {Vec3::Zero(), exp_so3<double>(Vec3(0.2, 0.0, 0.0))};
  p.j = {Vec3(1.0, 0.0, 0.0), bend};
  p.i_turned = {q * p.i.x, q * p.i.r};
  p.j_turned = {q * p.j.x, q * p.j.r};
  return p;
}

TEST(RelativeKinematics, StrainsAreUnchangedByARigidRotation) {
  const RigidlyTurnedPair p = rigidly_turned_pair();
  const BeamSection a = section_state(Kinematics::kRelative, p.g, p.c, p.i, p.j);
  const BeamSection b = section_state(Kinematics::kRelative, p.g, p.c, p.i_turned, p.j_turned);
  EXPECT_LT((a.kappa - b.kappa).norm(), 1e-14);
  EXPECT_LT((a.gamma - b.gamma).norm(), 1e-14);
}

/// The paper's interpolation of total rotation parameters (eq 55) is not objective
/// (Crisfield and Jelenic 1999 show this for any interpolation of total rotations): a rigid
/// rotation of a bent element changes its strains. Measured here: about 1e-3 in gamma and
/// 2e-4 in kappa for a rigid turn of 1 rad; this test documents that the difference is real.
TEST(PaperKinematics, StrainsChangeUnderARigidRotation) {
  const RigidlyTurnedPair p = rigidly_turned_pair();
  const BeamSection a = section_state(Kinematics::kPaper, p.g, p.c, p.i, p.j);
  const BeamSection b = section_state(Kinematics::kPaper, p.g, p.c, p.i_turned, p.j_turned);
  EXPECT_GT((a.kappa - b.kappa).norm(), 1e-5);
  EXPECT_GT((a.gamma - b.gamma).norm(), 1e-4);
}

TEST(RelativeKinematics, PureBendingGivesTheRelativeAngleOverLength) {
  BeamGeometry g;  // element along global x, section frame = global axes
  g.l0 = 0.5;
  const BeamStiffness c{Vec3(1e4, 1e4, 1e4), Vec3(10.0, 20.0, 30.0)};
  const double angle = 0.3;
  NodePose i{Vec3::Zero(), Mat3::Identity()};
  // circular arc of radius l0/angle through both nodes, node j turned by angle about E3
  const double rho = g.l0 / angle;
  NodePose j{Vec3(rho * std::sin(angle), rho * (1.0 - std::cos(angle)), 0.0),
             exp_so3<double>(Vec3(0.0, 0.0, angle))};
  const BeamSection s = section_state(Kinematics::kRelative, g, c, i, j);
  EXPECT_NEAR(s.kappa(2), angle / g.l0, 1e-14);
  EXPECT_NEAR(s.kappa(0), 0.0, 1e-15);
  EXPECT_NEAR(s.kappa(1), 0.0, 1e-15);
  EXPECT_NEAR(s.moment(2), 30.0 * angle / g.l0, 1e-12);
  // the chord is shorter than the arc: gamma1 = chord/l0 - 1 = sin(a/2)/(a/2) - 1
  EXPECT_NEAR(s.gamma(0), std::sin(angle / 2) / (angle / 2) - 1.0, 1e-14);
  EXPECT_NEAR(s.gamma(1), 0.0, 1e-15);
}

TEST(RelativeKinematics, StretchGivesAxialStrain) {
  BeamGeometry g;
  g.l0 = 2.0;
  const BeamStiffness c{Vec3(100.0, 50.0, 50.0), Vec3::Ones()};
  NodePose i{Vec3::Zero(), Mat3::Identity()}, j{Vec3(2.2, 0.0, 0.0), Mat3::Identity()};
  const BeamSection s = section_state(Kinematics::kRelative, g, c, i, j);
  EXPECT_NEAR(s.gamma(0), 0.1, 1e-15);
  EXPECT_NEAR(s.force(0), 10.0, 1e-13);
  Vec12 f;
  internal_forces(Kinematics::kRelative, g, c, i, j, f);
  EXPECT_NEAR(f(6), 10.0, 1e-13);  // node j pulled back by N1 = 10: internal force +N on j
  EXPECT_NEAR(f(0), -10.0, 1e-13);
}

/// The tangent splits into the material part B^T C B (B the strain variations under the update),
/// symmetric and positive semidefinite of rank 6 (three strains, three curvatures), and the
/// geometric stiffness of the resultants: K_T - geometric_stiffness(N, M of the state) is B^T C B.
TEST(RelativeKinematics, TangentLessGeometricStiffnessIsTheMaterialPart) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const BeamState f = deformed_element(seed);
    Vec12 force;
    Mat12 k, kg;
    internal_forces_and_tangent(Kinematics::kRelative, f.g, f.c, f.i, f.j, force, k);
    const BeamSection state = section_state(Kinematics::kRelative, f.g, f.c, f.i, f.j);
    ASSERT_TRUE(geometric_stiffness(Kinematics::kRelative, f.g, state, f.i, f.j, kg));
    EXPECT_GT(kg.norm(), 1e-3 * k.norm()) << "seed " << seed;  // a stressed state
    const Mat12 material = k - kg;
    EXPECT_LT((material - material.transpose()).norm(), 1e-11 * k.norm()) << "seed " << seed;
    const Eigen::SelfAdjointEigenSolver<Mat12> es(0.5 * (material + material.transpose()));
    const double largest = es.eigenvalues().maxCoeff();
    int positive = 0;
    for (int a = 0; a < 12; ++a) {
      EXPECT_GT(es.eigenvalues()(a), -1e-11 * largest) << "seed " << seed;
      positive += es.eigenvalues()(a) > 1e-9 * largest ? 1 : 0;
    }
    EXPECT_EQ(positive, 6) << "seed " << seed;
  }
  const BeamState f = deformed_element(1);
  Mat12 kg;
  EXPECT_FALSE(geometric_stiffness(Kinematics::kPaper, f.g, BeamSection{}, f.i, f.j, kg));
}

}  // namespace
}  // namespace flexdyn::elements
