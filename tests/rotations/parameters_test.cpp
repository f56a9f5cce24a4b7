// Tests of the paper's rotation parameters (parameters.hpp): eq (A7) in Rodrigues and Euler
// form, conversions and round trips, Euler-parameter algebra, the kinematic equations (9)-(13)
// against finite differences of rotation matrices, the curvature (16), the behaviour at
// theta = 0 and near theta = pi, and the re-basing of the Rodrigues chart.

#include "flexdyn/rotations/parameters.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <unsupported/Eigen/AutoDiff>
#include <utility>
#include <vector>

#include "flexdyn/rotations/so3.hpp"

namespace flexdyn::rotations {
namespace {

// ---------------------------------------------------------------------------------------------
// Tolerances (absolute, on quantities of order one unless scaled explicitly at the call).

/// Closed forms evaluated in double: a few ulps of 1 per entry, summed over a few terms.
constexpr double kRoundoffTol = 1.0e-14;
/// Central differences with step kFdStep: truncation h^2/6 |f'''| ~ 2e-11 and roundoff
/// eps/h ~ 2e-11 for functions with entries and derivatives of order one.
constexpr double kFdStep = 1.0e-5;
constexpr double kFdTol = 1.0e-8;
/// Automatic derivatives are exact up to roundoff of the chain rule.
constexpr double kAutodiffTol = 1.0e-13;

using Ad = Eigen::AutoDiffScalar<Vec3>;

/// The one comparison helper: max-norm of (a - b) against an absolute tolerance, reporting both.
template <class A, class B>
::testing::AssertionResult near(const A& a, const B& b, double tol) {
  const double err = (a - b).cwiseAbs().maxCoeff();
  if (err <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "max |a - b| = " << err << " > " << tol << "\na =\n"
                                       << a << "\nb =\n"
                                       << b;
}
::testing::AssertionResult near(const EulerParameters& a, const EulerParameters& b, double tol) {
  return near(to_q0123(a), to_q0123(b), tol);
}

/// Vectors of the given norm with random directions (fixed seed: reproducible).
std::vector<Vec3> vectors_of_norm(double norm, int count, unsigned seed = 7) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> dist(0.0, 1.0);
  std::vector<Vec3> out;
  for (int i = 0; i < count; ++i) {
    out.push_back(Vec3(dist(gen), dist(gen), dist(gen)).normalized() * norm);
  }
  return out;
}

/// Random unit Euler parameters of both signs of eps4.
std::vector<EulerParameters> random_unit_euler(int count, unsigned seed = 3) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> dist(0.0, 1.0);
  std::vector<EulerParameters> out;
  for (int i = 0; i < count; ++i) {
    out.push_back(normalized(EulerParameters{Vec3(dist(gen), dist(gen), dist(gen)), dist(gen)}));
  }
  return out;
}

double q_norm(const EulerParameters& q) {
  return to_q0123(q).norm();
}

/// The rotation vector of phi by eq (7): psi = 2 atan(|phi|/2) phi / |phi| (phi != 0).
Vec3 psi_of_phi_direct(const Vec3& phi) {
  return 2.0 * std::atan(0.5 * phi.norm()) * phi.normalized();
}

/// Two vectors along n whose squared norms lie just below and at-or-above `threshold`.
std::pair<Vec3, Vec3> straddle(const Vec3& n, double threshold) {
  Vec3 above = n.normalized() * std::sqrt(threshold);
  while (above.squaredNorm() < threshold) above *= 1.0 + 1.0e-16;
  Vec3 below = above;
  while (below.squaredNorm() >= threshold) below *= 1.0 - 1.0e-16;
  return {below, above};
}

// ---------------------------------------------------------------------------------------------
// Eq (A7)

TEST(RotationFromRodrigues, MatchesThePrintedMatrixOfA7) {
  // Entry by entry as printed in Appendix A.
  for (const Vec3& phi : vectors_of_norm(1.7, 5)) {
    const double p1 = phi(0), p2 = phi(1), p3 = phi(2);
    Mat3 printed;
    printed << 1 + 0.25 * (p1 * p1 - p2 * p2 - p3 * p3), 0.5 * p1 * p2 - p3, 0.5 * p3 * p1 + p2,
        0.5 * p1 * p2 + p3, 1 + 0.25 * (p2 * p2 - p3 * p3 - p1 * p1), 0.5 * p2 * p3 - p1,
        0.5 * p3 * p1 - p2, 0.5 * p2 * p3 + p1, 1 + 0.25 * (p3 * p3 - p1 * p1 - p2 * p2);
    printed /= 1 + 0.25 * phi.squaredNorm();
    EXPECT_TRUE(near(rotation_from_rodrigues(phi), printed, kRoundoffTol));
  }
}

TEST(RotationFromRodrigues, MatchesExpOfTheRotationVector) {
  EXPECT_TRUE(near(rotation_from_rodrigues(Vec3(Vec3::Zero())), Mat3::Identity(), 0.0));
  for (double norm : {1.0e-8, 1.0e-3, 0.5, 2.0, 4.83, 50.0, 1.0e4}) {
    for (const Vec3& phi : vectors_of_norm(norm, 5)) {
      const Mat3 c = rotation_from_rodrigues(phi);
      EXPECT_TRUE(near(c, exp_so3(psi_of_phi_direct(phi)), kRoundoffTol)) << "|phi| = " << norm;
      EXPECT_TRUE(near(c.transpose() * c, Mat3::Identity(), kRoundoffTol));
      EXPECT_NEAR(c.determinant(), 1.0, kRoundoffTol);
      EXPECT_TRUE(near(c * phi, phi, kRoundoffTol * norm));  // eq (8): same components in a, b
    }
  }
}

TEST(RotationFromEuler, MatchesExpAndRodriguesForms) {
  for (const EulerParameters& q : random_unit_euler(20)) {
    const Mat3 c = rotation_from_euler(q);
    EXPECT_TRUE(near(c.transpose() * c, Mat3::Identity(), kRoundoffTol));
    EXPECT_NEAR(c.determinant(), 1.0, kRoundoffTol);
    EXPECT_TRUE(near(c, exp_so3(rotation_vector_from_euler(q)), kRoundoffTol));
    EXPECT_TRUE(near(rotation_from_euler(EulerParameters{-q.vec, -q.scalar}), c, kRoundoffTol));
    if (std::abs(q.scalar) > 0.1) {
      EXPECT_TRUE(near(rotation_from_rodrigues(rodrigues_from_euler(q)), c, kRoundoffTol));
    }
  }
  // Half turn about z: eps = e3, eps4 = 0.
  Mat3 half_turn;
  half_turn << -1, 0, 0, 0, -1, 0, 0, 0, 1;
  EXPECT_TRUE(near(rotation_from_euler(EulerParameters{Vec3::UnitZ(), 0.0}), half_turn, 0.0));
}

// ---------------------------------------------------------------------------------------------
// Conversions

TEST(EulerFromRotation, RoundTripsThroughEveryShepperdPivot) {
  const double pi = std::numbers::pi;
  std::vector<Vec3> psis = {Vec3::Zero(),
                            Vec3(0.3, -0.2, 0.1),
                            Vec3(0.99 * pi, 0.1, -0.05),
                            Vec3(0.1, -0.99 * pi, 0.05),
                            Vec3(-0.05, 0.1, 0.99 * pi),
                            Vec3(pi, 0.0, 0.0),
                            Vec3(0.0, pi, 0.0),
                            Vec3(0.0, 0.0, pi)};
  for (const EulerParameters& q : random_unit_euler(30)) {
    psis.push_back(rotation_vector_from_euler(q));
  }
  for (const Vec3& psi : psis) {
    const Mat3 r = exp_so3(psi);
    const EulerParameters q = euler_from_rotation(r);
    EXPECT_GE(q.scalar, 0.0);
    EXPECT_NEAR(q_norm(q), 1.0, kRoundoffTol);
    EXPECT_TRUE(near(rotation_from_euler(q), r, kRoundoffTol)) << "psi = " << psi.transpose();
  }
  for (const EulerParameters& q : random_unit_euler(30, 5)) {
    const EulerParameters back = euler_from_rotation(rotation_from_euler(q));
    const double sign = q.scalar >= 0.0 ? 1.0 : -1.0;
    EXPECT_TRUE(near(back, EulerParameters{sign * q.vec, sign * q.scalar}, kRoundoffTol));
  }
}

TEST(EulerFromRotation, NormalisesASlightlyNonOrthogonalMatrix) {
  const Mat3 r = exp_so3(Vec3(0.4, 1.1, -0.7)) * (1.0 + 1.0e-9);
  EXPECT_NEAR(q_norm(euler_from_rotation(r)), 1.0, kRoundoffTol);
}

TEST(Conversions, RodriguesEulerRotationVectorRoundTrips) {
  for (double norm : {0.0, 1.0e-9, 1.0e-4, 0.5, 2.0, 3.0, 3.14}) {
    for (const Vec3& psi : vectors_of_norm(norm, 5)) {
      const Vec3 phi = rodrigues_from_rotation_vector(psi);
      const EulerParameters q = euler_from_rotation_vector(psi);
      const double scale = 1.0 + phi.norm();
      // Definitions: eqs (4), (6), (7).
      const double theta = psi.norm();
      EXPECT_NEAR(q.scalar, std::cos(0.5 * theta), kRoundoffTol);
      EXPECT_NEAR(q.vec.norm(), std::sin(0.5 * theta), kRoundoffTol);
      EXPECT_NEAR(phi.norm(), 2.0 * std::tan(0.5 * theta), kRoundoffTol * scale * scale);
      EXPECT_NEAR(q_norm(q), 1.0, kRoundoffTol);
      // Round trips.
      EXPECT_TRUE(near(rotation_vector_from_rodrigues(phi), psi, kRoundoffTol));
      EXPECT_TRUE(near(rotation_vector_from_euler(q), psi, kRoundoffTol));
      EXPECT_TRUE(near(rodrigues_from_euler(q), phi, kRoundoffTol * scale * scale));
      EXPECT_TRUE(near(euler_from_rodrigues(phi), q, kRoundoffTol));
      // Same rotation everywhere.
      const Mat3 r = exp_so3(psi);
      EXPECT_TRUE(near(rotation_from_rodrigues(phi), r, kRoundoffTol));
      EXPECT_TRUE(near(rotation_from_euler(q), r, kRoundoffTol));
      EXPECT_TRUE(near(rodrigues_from_rotation(r), phi, kRoundoffTol * scale * scale));
    }
  }
}

TEST(Conversions, RotationVectorFromEulerTakesTheShorterWay) {
  // q with eps4 < 0 is a rotation by more than pi; the rotation vector returned has |psi| <= pi.
  for (const EulerParameters& q : random_unit_euler(20, 9)) {
    const Vec3 psi = rotation_vector_from_euler(q);
    EXPECT_LE(psi.norm(), std::numbers::pi + kRoundoffTol);
    EXPECT_TRUE(near(exp_so3(psi), rotation_from_euler(q), kRoundoffTol));
  }
  // Continuous sheet of euler_from_rotation_vector: |psi| > pi gives eps4 < 0.
  const EulerParameters q = euler_from_rotation_vector(Vec3(0.0, 4.0, 0.0));
  EXPECT_LT(q.scalar, 0.0);
  EXPECT_TRUE(near(rotation_from_euler(q), exp_so3(Vec3(0.0, 4.0, 0.0)), kRoundoffTol));
  // Only the direction of (eps, eps4) matters.
  const EulerParameters q2{3.0 * q.vec, 3.0 * q.scalar};
  EXPECT_TRUE(near(rotation_vector_from_euler(q2), rotation_vector_from_euler(q), kRoundoffTol));
}

TEST(Conversions, SeriesBranchesAgreeAtTheThreshold) {
  for (const Vec3& n : vectors_of_norm(1.0, 5)) {
    const auto [b, a] = straddle(n, kConversionSmallSquared);
    // Scale factors of order 1 times vectors of norm 1e-3: compare relative to 1e-3.
    const double tol = kRoundoffTol * 1.0e-3;
    EXPECT_TRUE(near(rotation_vector_from_rodrigues(b), rotation_vector_from_rodrigues(a), tol));
    EXPECT_TRUE(near(rodrigues_from_rotation_vector(b), rodrigues_from_rotation_vector(a), tol));
    EXPECT_TRUE(
        near(euler_from_rotation_vector(b).vec, euler_from_rotation_vector(a).vec, tol * 0.5));
    const EulerParameters qb{b, 1.0}, qa{a, 1.0};
    EXPECT_TRUE(near(rotation_vector_from_euler(qb), rotation_vector_from_euler(qa), tol * 2.0));
  }
}

TEST(Conversions, ScalarFirstOutputOrder) {
  const EulerParameters q{Vec3(0.1, 0.2, 0.3), 0.9};
  EXPECT_TRUE(near(to_q0123(q), Vec4(0.9, 0.1, 0.2, 0.3), 0.0));
  EXPECT_TRUE(near(from_q0123(to_q0123(q)), q, 0.0));
}

// ---------------------------------------------------------------------------------------------
// Algebra

TEST(EulerAlgebra, ComposeMultipliesRotationMatrices) {
  const std::vector<EulerParameters> qs = random_unit_euler(12, 21);
  for (std::size_t i = 0; i + 2 < qs.size(); ++i) {
    const EulerParameters &q1 = qs[i], &q2 = qs[i + 1], &q3 = qs[i + 2];
    const EulerParameters q12 = compose(q1, q2);
    EXPECT_TRUE(near(rotation_from_euler(q12),
                     Mat3(rotation_from_euler(q1) * rotation_from_euler(q2)), kRoundoffTol));
    EXPECT_NEAR(q_norm(q12), 1.0, kRoundoffTol);
    EXPECT_TRUE(near(compose(q12, q3), compose(q1, compose(q2, q3)), kRoundoffTol));
    EXPECT_TRUE(near(compose(q1, conjugate(q1)), EulerParameters{Vec3::Zero(), 1.0}, kRoundoffTol));
    EXPECT_TRUE(near(rotation_from_euler(conjugate(q1)), rotation_from_euler(q1).transpose(),
                     kRoundoffTol));
  }
}

TEST(EulerAlgebra, ComposeAgreesWithEigenQuaternions) {
  // Eigen's Hamilton product, rotation matrix and storage (x, y, z, w) as an outside reference.
  for (const EulerParameters& q : random_unit_euler(10, 27)) {
    const Eigen::Quaterniond e(q.scalar, q.vec.x(), q.vec.y(), q.vec.z());
    EXPECT_TRUE(near(rotation_from_euler(q), e.toRotationMatrix(), kRoundoffTol));
    const EulerParameters p{Vec3(0.2, -0.1, 0.4), 0.8};
    const Eigen::Quaterniond ep(p.scalar, p.vec.x(), p.vec.y(), p.vec.z());
    const Eigen::Quaterniond prod = e * ep;
    EXPECT_TRUE(
        near(to_q0123(compose(q, p)), Vec4(prod.w(), prod.x(), prod.y(), prod.z()), kRoundoffTol));
  }
}

TEST(EulerAlgebra, Normalise) {
  const EulerParameters q = normalized(EulerParameters{Vec3(1.0, -2.0, 2.0), 4.0});
  EXPECT_TRUE(near(q, EulerParameters{Vec3(0.2, -0.4, 0.4), 0.8}, kRoundoffTol));
}

TEST(EulerAlgebra, RodriguesSafety) {
  EXPECT_NEAR(kRodriguesRebaseEps4, std::cos(3.0 * std::numbers::pi / 8.0), 1.0e-16);
  EXPECT_TRUE(rodrigues_is_safe(EulerParameters{Vec3::Zero(), 1.0}));
  EXPECT_TRUE(rodrigues_is_safe(euler_from_rotation_vector(Vec3(0.0, 0.0, 2.3))));   // < 3 pi/4
  EXPECT_FALSE(rodrigues_is_safe(euler_from_rotation_vector(Vec3(0.0, 0.0, 2.4))));  // > 3 pi/4
  // The sign of eps4 does not matter: -q is the same rotation with the same phi.
  const EulerParameters q = euler_from_rotation_vector(Vec3(1.0, 0.0, 0.0));
  EXPECT_TRUE(rodrigues_is_safe(EulerParameters{-q.vec, -q.scalar}));
  EXPECT_TRUE(rodrigues_is_safe(EulerParameters{Vec3::UnitX(), 0.0}, 0.0));
  EXPECT_FALSE(rodrigues_is_safe(EulerParameters{Vec3::UnitX(), 0.0}, 1.0e-12));
}

// ---------------------------------------------------------------------------------------------
// Kinematic equations (9)-(13)

/// Test cases (R_start parameters, omega_b) for the kinematic equations.
struct KinematicCase {
  Vec3 psi0;
  Vec3 omega_b;
};
std::vector<KinematicCase> kinematic_cases() {
  std::vector<KinematicCase> out;
  const std::vector<Vec3> omegas = vectors_of_norm(1.3, 6, 41);
  const std::array<double, 6> norms = {0.0, 1.0e-6, 0.3, 1.5, 2.5, 3.0};
  for (std::size_t i = 0; i < norms.size(); ++i) {
    out.push_back({vectors_of_norm(norms[i], 1, 43 + static_cast<unsigned>(i))[0], omegas[i]});
  }
  return out;
}

TEST(Kinematics, AngularVelocityConventionOfTheRotationMatrix) {
  // R(t) = R0 exp(omega t) has dR/dt = R [omega_b x] at t = 0: omega_b in b axes.
  for (const KinematicCase& k : kinematic_cases()) {
    const Mat3 r0 = exp_so3(k.psi0);
    const Mat3 fd =
        (r0 * exp_so3(Vec3(k.omega_b * kFdStep)) - r0 * exp_so3(Vec3(-k.omega_b * kFdStep))) /
        (2.0 * kFdStep);
    EXPECT_TRUE(near(fd, Mat3(r0 * skew(k.omega_b)), kFdTol));
  }
}

TEST(Kinematics, EulerRatesAgainstFiniteDifferencesOfRotations) {
  // Eqs (10)-(11): q(t) = euler_from_rotation(R0 exp(omega t)), central differences at t = 0.
  for (const KinematicCase& k : kinematic_cases()) {
    const Mat3 r0 = exp_so3(k.psi0);
    const EulerParameters q0 = euler_from_rotation(r0);
    const EulerParameters qp = euler_from_rotation(Mat3(r0 * exp_so3(Vec3(k.omega_b * kFdStep))));
    const EulerParameters qm = euler_from_rotation(Mat3(r0 * exp_so3(Vec3(-k.omega_b * kFdStep))));
    const Vec4 fd = (to_q0123(qp) - to_q0123(qm)) / (2.0 * kFdStep);
    EXPECT_TRUE(near(to_q0123(euler_rate(q0, k.omega_b)), fd, kFdTol))
        << "|psi0| = " << k.psi0.norm();
  }
}

TEST(Kinematics, RodriguesRatesAgainstFiniteDifferencesOfRotations) {
  // Eq (13): phi(t) = rodrigues_from_rotation(R0 exp(omega t)). Derivatives of phi grow like
  // (1 + |phi|^2/4)^k with their order k, so the tolerance is scaled by the square of it.
  for (const KinematicCase& k : kinematic_cases()) {
    const Mat3 r0 = exp_so3(k.psi0);
    const Vec3 phi0 = rodrigues_from_rotation(r0);
    const Vec3 pp = rodrigues_from_rotation(Mat3(r0 * exp_so3(Vec3(k.omega_b * kFdStep))));
    const Vec3 pm = rodrigues_from_rotation(Mat3(r0 * exp_so3(Vec3(-k.omega_b * kFdStep))));
    const double g = 1.0 + 0.25 * phi0.squaredNorm();
    EXPECT_TRUE(near(rodrigues_rate(phi0, k.omega_b), (pp - pm) / (2.0 * kFdStep), kFdTol * g * g))
        << "|psi0| = " << k.psi0.norm();
  }
}

TEST(Kinematics, RatesMoveTheRotationMatrixByOmega) {
  // Independently of the inverse maps: d/dt C(p(t)) = C [omega x] along p(t) = p0 + t p_dot.
  for (const KinematicCase& k : kinematic_cases()) {
    const Vec3 phi0 = rodrigues_from_rotation_vector(k.psi0);
    const Vec3 phi_dot = rodrigues_rate(phi0, k.omega_b);
    const double g = 1.0 + 0.25 * phi0.squaredNorm();
    const Mat3 fd_r = (rotation_from_rodrigues(Vec3(phi0 + kFdStep * phi_dot)) -
                       rotation_from_rodrigues(Vec3(phi0 - kFdStep * phi_dot))) /
                      (2.0 * kFdStep);
    EXPECT_TRUE(near(fd_r, Mat3(rotation_from_rodrigues(phi0) * skew(k.omega_b)), kFdTol * g * g));

    const EulerParameters q0 = euler_from_rotation_vector(k.psi0);
    const EulerParameters q_dot = euler_rate(q0, k.omega_b);
    const auto step = [&](double h) {
      return rotation_from_euler(
          EulerParameters{q0.vec + h * q_dot.vec, q0.scalar + h * q_dot.scalar});
    };
    const Mat3 fd_e = (step(kFdStep) - step(-kFdStep)) / (2.0 * kFdStep);
    EXPECT_TRUE(near(fd_e, Mat3(rotation_from_euler(q0) * skew(k.omega_b)), kFdTol));
  }
}

TEST(Kinematics, Eq9InvertsEqs10And11) {
  for (const KinematicCase& k : kinematic_cases()) {
    const EulerParameters q = euler_from_rotation_vector(k.psi0);
    const EulerParameters q_dot = euler_rate(q, k.omega_b);
    EXPECT_TRUE(near(omega_from_euler_rate(q, q_dot), k.omega_b, kRoundoffTol));
    // The rate is tangent to the unit sphere: d|q|^2/dt = 0.
    EXPECT_NEAR(q.vec.dot(q_dot.vec) + q.scalar * q_dot.scalar, 0.0, kRoundoffTol);
    // And conversely for a tangent rate.
    const Vec4 v = Vec4(0.3, -1.1, 0.7, 0.2);
    const Vec4 q4 = to_q0123(q);
    const EulerParameters tangent = from_q0123(Vec4(v - v.dot(q4) * q4));
    EXPECT_TRUE(near(euler_rate(q, omega_from_euler_rate(q, tangent)), tangent, kRoundoffTol));
  }
}

TEST(Kinematics, PrintedEq9IsWrong) {
  // The OCR'd eq (9) "omega = 2(eps4 eps_dot - eps4 eps - eps x eps_dot)" does not invert
  // (10)-(11).
  const EulerParameters q = euler_from_rotation_vector(Vec3(0.4, -0.9, 1.3));
  const Vec3 omega(0.7, 0.2, -1.5);
  const EulerParameters q_dot = euler_rate(q, omega);
  const Vec3 printed = 2.0 * (q.scalar * q_dot.vec - q.scalar * q.vec - q.vec.cross(q_dot.vec));
  EXPECT_GT((printed - omega).norm(), 0.1);
  EXPECT_TRUE(near(omega_from_euler_rate(q, q_dot), omega, kRoundoffTol));
}

TEST(Kinematics, Eq12InvertsEq13AndRateMatrices) {
  for (const KinematicCase& k : kinematic_cases()) {
    for (double scale : {1.0, 10.0}) {  // |phi| up to 2 tan(1.5) * 10 = 282
      const Vec3 phi = scale * rodrigues_from_rotation_vector(k.psi0);
      const double g = 1.0 + 0.25 * phi.squaredNorm();
      const Vec3 phi_dot = rodrigues_rate(phi, k.omega_b);
      EXPECT_TRUE(near(omega_from_rodrigues_rate(phi, phi_dot), k.omega_b, kRoundoffTol * g));
      const Mat3 t = rodrigues_rate_matrix(phi), t_inv = rodrigues_rate_matrix_inverse(phi);
      EXPECT_TRUE(near(Mat3(t * t_inv), Mat3::Identity(), kRoundoffTol * g));
      EXPECT_TRUE(near(Vec3(t * k.omega_b), phi_dot, kRoundoffTol * g));
      EXPECT_TRUE(near(Vec3(t_inv * phi_dot), k.omega_b, kRoundoffTol * g));
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Curvature, eq (16), and its Euler-parameter form

TEST(Curvature, RodriguesCurvatureIsTheFrameDerivative) {
  // C(phi(s))^T dC/ds = [chi x] for phi(s) = phi0 + s phi1, by central differences in s and by
  // automatic differentiation (the templated path the element kernel uses).
  using Ad1 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
  const std::vector<Vec3> slopes = vectors_of_norm(0.8, 4, 51);
  for (double norm : {0.0, 0.2, 1.0, 3.0}) {
    for (const Vec3& phi0 : vectors_of_norm(norm, 2, 53)) {
      for (const Vec3& phi1 : slopes) {
        const Vec3 chi = rodrigues_curvature(phi0, phi1);
        const Mat3 c = rotation_from_rodrigues(phi0);
        const Mat3 dc = (rotation_from_rodrigues(Vec3(phi0 + kFdStep * phi1)) -
                         rotation_from_rodrigues(Vec3(phi0 - kFdStep * phi1))) /
                        (2.0 * kFdStep);
        EXPECT_TRUE(near(Mat3(c.transpose() * dc), skew(chi), kFdTol));
        Vec3T<Ad1> phi_s;
        for (int k = 0; k < 3; ++k) {
          phi_s(k) = Ad1(phi0(k), Eigen::Matrix<double, 1, 1>(phi1(k)));
        }
        const Mat3T<Ad1> c_s = rotation_from_rodrigues(phi_s);
        Mat3 dc_ad;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) dc_ad(i, j) = c_s(i, j).derivatives()(0);
        EXPECT_TRUE(near(Mat3(c.transpose() * dc_ad), skew(chi), kAutodiffTol));
      }
    }
  }
}

TEST(Curvature, EulerCurvatureIsTheFrameDerivative) {
  // A unit field q(s) = q(psi0 + s psi1); chi from euler_curvature with dq/ds by differences.
  for (const Vec3& psi0 : vectors_of_norm(1.2, 4, 57)) {
    for (const Vec3& psi1 : vectors_of_norm(0.9, 3, 59)) {
      const EulerParameters q = euler_from_rotation_vector(psi0);
      const Vec4 dq = (to_q0123(euler_from_rotation_vector(Vec3(psi0 + kFdStep * psi1))) -
                       to_q0123(euler_from_rotation_vector(Vec3(psi0 - kFdStep * psi1)))) /
                      (2.0 * kFdStep);
      const Vec3 chi = euler_curvature(q, from_q0123(dq));
      const Mat3 c = rotation_from_euler(q);
      const Mat3 dc =
          (exp_so3(Vec3(psi0 + kFdStep * psi1)) - exp_so3(Vec3(psi0 - kFdStep * psi1))) /
          (2.0 * kFdStep);
      EXPECT_TRUE(near(Mat3(c.transpose() * dc), skew(chi), kFdTol));
      // Eq (16) on the same field gives the same curvature.
      const Vec3 phi0 = rodrigues_from_euler(q);
      const Vec3 dphi = (rodrigues_from_rotation_vector(Vec3(psi0 + kFdStep * psi1)) -
                         rodrigues_from_rotation_vector(Vec3(psi0 - kFdStep * psi1))) /
                        (2.0 * kFdStep);
      EXPECT_TRUE(near(rodrigues_curvature(phi0, dphi), chi, kFdTol));
    }
  }
}

TEST(Autodiff, RodriguesVariationIsInverseRateMatrix) {
  // d/dh C(phi + h d) = C [(T(phi)^-1 d) x]: a change d of phi is the rotation increment T^-1 d
  // in b axes (the relation the element uses to turn dU/dphi into moments).
  for (double norm : {0.0, 0.5, 2.0, 8.0}) {
    for (const Vec3& phi : vectors_of_norm(norm, 3, 61)) {
      Vec3T<Ad> a;
      for (int k = 0; k < 3; ++k) a(k) = Ad(phi(k), 3, k);
      const Mat3T<Ad> c = rotation_from_rodrigues(a);
      const Mat3 c0 = rotation_from_rodrigues(phi);
      const Mat3 t_inv = rodrigues_rate_matrix_inverse(phi);
      for (int k = 0; k < 3; ++k) {
        Mat3 dc;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) dc(i, j) = c(i, j).derivatives()(k);
        EXPECT_TRUE(near(dc, Mat3(c0 * skew(Vec3(t_inv.col(k)))), kAutodiffTol));
      }
      // And through the templated curvature: d chi / d phi' = T^-1.
      Vec3T<Ad> dphi;
      for (int k = 0; k < 3; ++k) dphi(k) = Ad(0.3 * (k + 1), 3, k);
      const Vec3T<Ad> chi = rodrigues_curvature(Vec3T<Ad>(phi.cast<Ad>()), dphi);
      for (int i = 0; i < 3; ++i) {
        EXPECT_TRUE(near(Vec3(chi(i).derivatives()), Vec3(t_inv.row(i).transpose()), kAutodiffTol));
      }
    }
  }
}

TEST(Autodiff, EulerRotationMatrix) {
  // d/dh C(q + h q_dot) = C [omega x] for q_dot = euler_rate(q, omega), through the template.
  for (const EulerParameters& q : random_unit_euler(5, 63)) {
    const Vec3 omega(0.4, -1.2, 0.9);
    const EulerParameters q_dot = euler_rate(q, omega);
    using Ad1 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
    EulerParametersT<Ad1> qa;
    for (int k = 0; k < 3; ++k)
      qa.vec(k) = Ad1(q.vec(k), Eigen::Matrix<double, 1, 1>(q_dot.vec(k)));
    qa.scalar = Ad1(q.scalar, Eigen::Matrix<double, 1, 1>(q_dot.scalar));
    const Mat3T<Ad1> c = rotation_from_euler(qa);
    Mat3 dc;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) dc(i, j) = c(i, j).derivatives()(0);
    EXPECT_TRUE(near(dc, Mat3(rotation_from_euler(q) * skew(omega)), kAutodiffTol));
  }
}

// ---------------------------------------------------------------------------------------------
// Theta = 0 and theta near pi

TEST(Singularities, IdentityIsExact) {
  const Mat3 i3 = Mat3::Identity();
  const Vec3 zero = Vec3::Zero();
  const EulerParameters q1{zero, 1.0};
  EXPECT_TRUE(near(rotation_from_rodrigues(zero), i3, 0.0));
  EXPECT_TRUE(near(rotation_from_euler(q1), i3, 0.0));
  EXPECT_TRUE(near(euler_from_rotation(i3), q1, 0.0));
  EXPECT_TRUE(near(rodrigues_from_rotation(i3), zero, 0.0));
  EXPECT_TRUE(near(rotation_vector_from_rodrigues(zero), zero, 0.0));
  EXPECT_TRUE(near(rotation_vector_from_euler(q1), zero, 0.0));
  EXPECT_TRUE(near(euler_from_rodrigues(zero), q1, 0.0));
  EXPECT_TRUE(near(euler_from_rotation_vector(zero), q1, 0.0));
  const Vec3 omega(0.3, -0.4, 1.2);
  EXPECT_TRUE(near(rodrigues_rate(zero, omega), omega, 0.0));
  EXPECT_TRUE(near(euler_rate(q1, omega), EulerParameters{0.5 * omega, 0.0}, 0.0));
  EXPECT_TRUE(near(omega_from_rodrigues_rate(zero, omega), omega, 0.0));
}

TEST(Singularities, RodriguesGrowsLikeFourOverPiMinusThetaWhileEulerStaysFine) {
  const double pi = std::numbers::pi;
  for (double delta : {1.0e-1, 1.0e-2, 1.0e-4, 1.0e-6}) {
    for (const Vec3& n : vectors_of_norm(1.0, 4, 67)) {
      const Vec3 psi = (pi - delta) * n;
      const Mat3 r = exp_so3(psi);
      const EulerParameters q = euler_from_rotation(r);
      // Euler parameters: eps4 = sin(delta/2), full accuracy, no growth.
      EXPECT_NEAR(q.scalar, std::sin(0.5 * delta), kRoundoffTol);
      EXPECT_TRUE(near(rotation_from_euler(q), r, kRoundoffTol));
      // Rodrigues: |phi| = 2 cot(delta/2) = 4/delta - delta/3 + ..., relative error of the
      // computed phi ~ eps / eps4 (eps4 itself is known to a few ulps of 1).
      const Vec3 phi = rodrigues_from_rotation(r);
      const double exact = 2.0 / std::tan(0.5 * delta);
      EXPECT_NEAR(phi.norm() / exact, 1.0, kRoundoffTol / delta);
      EXPECT_NEAR(phi.norm() * delta / 4.0, 1.0,
                  delta * delta / 12.0 * 1.01 + kRoundoffTol / delta);
      EXPECT_TRUE(near(phi.normalized(), n, kRoundoffTol));
      EXPECT_EQ(rodrigues_is_safe(q), delta > pi / 4.0);
    }
  }
}

TEST(Singularities, RodriguesAtPiIsNotFinite) {
  // A half turn given exactly: eps4 = 0, phi = 2 eps / 0 is not finite (documented behaviour).
  const EulerParameters half_turn = normalized(EulerParameters{Vec3(1.0, 2.0, -2.0), 0.0});
  const Mat3 r = rotation_from_euler(half_turn);
  EXPECT_EQ(euler_from_rotation(r).scalar, 0.0);
  EXPECT_FALSE(rodrigues_from_rotation(r).allFinite());
  EXPECT_FALSE(rodrigues_from_euler(half_turn).allFinite());
  EXPECT_FALSE(rodrigues_is_safe(euler_from_rotation(r), 1.0e-300));
  // Euler parameters and the rotation vector are fine there.
  EXPECT_TRUE(near(rotation_from_euler(euler_from_rotation(r)), r, kRoundoffTol));
  EXPECT_NEAR(rotation_vector_from_euler(half_turn).norm(), std::numbers::pi, kRoundoffTol);
}

// ---------------------------------------------------------------------------------------------
// Rodrigues chart and re-basing

TEST(RodriguesChart, RebaseKeepsTheRotation) {
  RodriguesChart chart{exp_so3(Vec3(0.3, -1.1, 0.8)),
                       rodrigues_from_rotation_vector(Vec3(0.5, 2.2, -1.0))};
  ASSERT_TRUE(chart_needs_rebase(chart));  // theta = 2.46 > 3 pi / 4
  const Mat3 before = chart_rotation(chart);
  EXPECT_TRUE(rebase_if_needed(chart));
  EXPECT_TRUE(near(chart_rotation(chart), before, kRoundoffTol));
  EXPECT_TRUE(near(chart.phi, Vec3::Zero(), 0.0));
  EXPECT_TRUE(near(chart.base.transpose() * chart.base, Mat3::Identity(), kRoundoffTol));
  EXPECT_FALSE(rebase_if_needed(chart));
}

TEST(RodriguesChart, ThresholdAndNonFiniteParameters) {
  const double phi_max = 2.0 * std::tan(3.0 * std::numbers::pi / 8.0);
  EXPECT_FALSE(
      chart_needs_rebase(RodriguesChart{Mat3::Identity(), Vec3(0.0, 0.0, phi_max * 0.999)}));
  EXPECT_TRUE(
      chart_needs_rebase(RodriguesChart{Mat3::Identity(), Vec3(0.0, 0.0, phi_max * 1.001)}));
  EXPECT_TRUE(chart_needs_rebase(
      RodriguesChart{Mat3::Identity(), Vec3(std::numeric_limits<double>::infinity(), 0.0, 0.0)}));
  EXPECT_TRUE(chart_needs_rebase(
      RodriguesChart{Mat3::Identity(), Vec3(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0)}));
  // A custom threshold: eps4_min = cos(pi/4) re-bases past 90 degrees.
  const double cos45 = std::cos(std::numbers::pi / 4.0);
  EXPECT_FALSE(chart_needs_rebase(RodriguesChart{Mat3::Identity(), Vec3(0.0, 1.99, 0.0)}, cos45));
  EXPECT_TRUE(chart_needs_rebase(RodriguesChart{Mat3::Identity(), Vec3(0.0, 2.01, 0.0)}, cos45));
}

TEST(RodriguesChart, RepeatedRebasingDoesNotDrift) {
  RodriguesChart chart{exp_so3(Vec3(0.2, 0.1, -0.3)), Vec3::Zero()};
  const Vec3 step = rodrigues_from_rotation_vector(Vec3(0.7, -2.1, 0.4) * 1.05);
  Mat3 expected = chart.base;
  const Mat3 c_step = rotation_from_rodrigues(step);
  for (int i = 0; i < 10000; ++i) {
    chart.phi = step;
    rebase(chart);
    expected = expected * c_step;
  }
  EXPECT_TRUE(near(chart.base.transpose() * chart.base, Mat3::Identity(), kRoundoffTol));
  EXPECT_NEAR(chart.base.determinant(), 1.0, kRoundoffTol);
  // Both products accumulate roundoff, at worst linearly: 1e4 steps times 1e-15.
  EXPECT_TRUE(near(chart.base, expected, 1.0e-11));
}

TEST(RodriguesChart, IntegratesThroughManyTurnsWithoutTheSingularity) {
  // Constant body angular velocity (a torque-free body with a spherical inertia tensor):
  // R(t) = R0 exp(omega_b t). Integrate eq (13) in the chart with classical
  // Runge-Kutta 4, re-basing between steps, for 2.9 turns (5.8 pi, through theta = pi three
  // times). R stays continuous at every re-base and the result matches the exact rotation.
  const Vec3 omega_b(0.3, -0.5, 2.0);
  const Mat3 r0 = exp_so3(Vec3(0.4, 0.2, -0.6));
  const double period = 2.0 * std::numbers::pi / omega_b.norm();
  const double t_end = 2.9 * period;
  const int steps = 6000;
  const double dt = t_end / steps;
  RodriguesChart chart{r0, Vec3::Zero()};
  const auto f = [&](const Vec3& phi) { return rodrigues_rate(phi, omega_b); };
  int rebases = 0;
  double max_phi = 0.0;
  for (int i = 0; i < steps; ++i) {
    const Vec3 p = chart.phi;
    const Vec3 k1 = f(p), k2 = f(p + 0.5 * dt * k1), k3 = f(p + 0.5 * dt * k2), k4 = f(p + dt * k3);
    chart.phi = p + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    max_phi = std::max(max_phi, chart.phi.norm());
    const Mat3 before = chart_rotation(chart);
    if (rebase_if_needed(chart)) {
      ++rebases;
      EXPECT_TRUE(near(chart_rotation(chart), before, kRoundoffTol)) << "step " << i;
    }
  }
  // 5.8 pi of rotation in charts of 3 pi / 4 (plus part of a step): 7 re-bases.
  EXPECT_EQ(rebases, 7);
  EXPECT_LT(max_phi, 2.0 * std::tan(3.0 * std::numbers::pi / 8.0) * 1.01);
  // RK4 global error C dt^4 T with dt |omega| = 3e-3: ~1e-10; 1e-8 leaves room for the chart
  // restarts, which do not change the order.
  EXPECT_TRUE(near(chart_rotation(chart), Mat3(r0 * exp_so3(Vec3(omega_b * t_end))), 1.0e-8));
}

}  // namespace
}  // namespace flexdyn::rotations
