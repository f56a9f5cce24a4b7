#include "flexdyn/model/section_properties.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace flexdyn::model {
namespace {

constexpr double kPi = std::numbers::pi;
// Closed forms evaluated in a few flops: relative 1e-14 is a few ulps.
constexpr double kRelative = 1e-14;

void expect_rel(double actual, double expected, double tolerance = kRelative) {
  EXPECT_NEAR(actual, expected, tolerance * std::abs(expected)) << "expected " << expected;
}

TEST(ShapeProperties, Circle) {
  // r = 0.01: A = pi 1e-4, I2 = I3 = pi 1e-8 / 4, J = pi 1e-8 / 2.
  const ShapeProperties p = shape_properties(Circle{0.01});
  expect_rel(p.A, kPi * 1e-4);
  expect_rel(p.I2, kPi * 1e-8 / 4);
  expect_rel(p.I3, kPi * 1e-8 / 4);
  expect_rel(p.J, kPi * 1e-8 / 2);
}

TEST(ShapeProperties, RectangleWidthAlongAxisTwo) {
  // b = 2 (axis 2), h = 1 (axis 3): A = 2, I2 = b h^3 / 12 = 1/6, I3 = h b^3 / 12 = 2/3.
  // J = k1 a b^3 with a/b = 2: Timoshenko & Goodier's table gives k1 = 0.229, so J = 0.458.
  const ShapeProperties p = shape_properties(Rectangle{2.0, 1.0});
  expect_rel(p.A, 2.0);
  expect_rel(p.I2, 1.0 / 6.0);
  expect_rel(p.I3, 2.0 / 3.0);
  EXPECT_NEAR(p.J, 0.229 * 2.0, 0.0005 * 2.0);
  // Swapping width and height swaps I2 and I3 and keeps J.
  const ShapeProperties q = shape_properties(Rectangle{1.0, 2.0});
  expect_rel(q.I2, 2.0 / 3.0);
  expect_rel(q.I3, 1.0 / 6.0);
  expect_rel(q.J, p.J);
}

TEST(ShapeProperties, Tube) {
  // ro = 2, ri = 1: A = pi (4 - 1) = 3 pi, I = pi (16 - 1) / 4 = 15 pi / 4, J = 2 I.
  const ShapeProperties p = shape_properties(Tube{2.0, 1.0});
  expect_rel(p.A, 3 * kPi);
  expect_rel(p.I2, 15 * kPi / 4);
  expect_rel(p.I3, 15 * kPi / 4);
  expect_rel(p.J, 15 * kPi / 2);
}

TEST(RectangleTorsion, SquareIsPointOneFourZeroSixTimesSideToTheFourth) {
  // Square of side a: J = 0.1406 a^4 (Roark; Timoshenko & Goodier 0.141); the exact series
  // sums to 0.14057701...
  EXPECT_NEAR(rectangle_torsion_constant(1.0, 1.0), 0.1406, 0.00005);
  EXPECT_NEAR(rectangle_torsion_constant(1.0, 1.0), 0.1405770, 1e-7);
  EXPECT_NEAR(rectangle_torsion_constant(3.0, 3.0) / 81.0, 0.1405770, 1e-7);
}

TEST(RectangleTorsion, MatchesTimoshenkoGoodierTable) {
  // k1 of J = k1 a b^3 (a long side, b short side), Theory of Elasticity, sec. 109 table,
  // given there to 3 digits; the thin-strip limit is 1/3.
  const std::pair<double, double> table[] = {{1.5, 0.196}, {2, 0.229}, {3, 0.263},
                                             {4, 0.281},   {5, 0.291}, {10, 0.312}};
  for (const auto& [ratio, k1] : table) {
    EXPECT_NEAR(rectangle_torsion_constant(ratio, 1.0) / ratio, k1, 0.0005) << ratio;
  }
  EXPECT_NEAR(rectangle_torsion_constant(1e4, 1.0) / 1e4, 1.0 / 3.0, 1e-4);
}

TEST(CowperShearFactor, HandValues) {
  // nu = 0.3. circle 6 (1.3) / (7 + 1.8) = 7.8 / 8.8; rectangle 10 (1.3) / (12 + 3.3) =
  // 13 / 15.3; tube m = 1/2: (1 + m^2)^2 = 1.5625, 6 (1.3) 1.5625 = 12.1875 over
  // 8.8 (1.5625) + 23.6 (0.25) = 19.65.
  expect_rel(cowper_shear_factor(Circle{1.0}, 0.3), 7.8 / 8.8);
  expect_rel(cowper_shear_factor(Rectangle{1.0, 2.0}, 0.3), 13.0 / 15.3);
  expect_rel(cowper_shear_factor(Tube{2.0, 1.0}, 0.3), 12.1875 / 19.65);
  // A tube without a hole is a circle.
  expect_rel(cowper_shear_factor(Tube{2.0, 0.0}, 0.3), 7.8 / 8.8);
  // nu = 0: circle 6/7, rectangle 10/12.
  expect_rel(cowper_shear_factor(Circle{1.0}, 0.0), 6.0 / 7.0);
  expect_rel(cowper_shear_factor(Rectangle{1.0, 1.0}, 0.0), 10.0 / 12.0);
}

TEST(DeriveSection, SteelRod) {
  // E = 2.1e11, nu = 0.3, rho = 7850, r = 0.01: G = 2.1e11 / 2.6, k = 7.8 / 8.8,
  // A = pi 1e-4, I = pi 1e-8 / 4.
  const Material steel{2.1e11, 0.3, std::nullopt, 7850};
  const Section s = derive_section(steel, Circle{0.01}, std::nullopt);
  const double a = kPi * 1e-4;
  const double i = kPi * 1e-8 / 4;
  const double g = 2.1e11 / 2.6;
  expect_rel(s.EA, 2.1e11 * a);
  expect_rel(s.GA2, 7.8 / 8.8 * g * a);
  expect_rel(s.GA3, s.GA2);
  expect_rel(s.GJ, g * 2 * i);
  expect_rel(s.EI2, 2.1e11 * i);
  expect_rel(s.EI3, 2.1e11 * i);
  expect_rel(s.rhoA, 7850 * a);
  expect_rel(s.rhoJ, 7850 * 2 * i);
  expect_rel(s.rhoI2, 7850 * i);
  expect_rel(s.rhoI3, 7850 * i);
}

TEST(DeriveSection, ShearModulusGivenAndShearFactorGiven) {
  // E = 3, G = 1: nu = 3 / 2 - 1 = 0.5 for the Cowper factor of a rectangle:
  // 10 (1.5) / (12 + 5.5) = 15 / 17.5. Rectangle 1 x 2: A = 2.
  const Material m{3.0, std::nullopt, 1.0, 0.0};
  EXPECT_DOUBLE_EQ(poisson_ratio(m), 0.5);
  EXPECT_DOUBLE_EQ(shear_modulus(m), 1.0);
  const Section s = derive_section(m, Rectangle{1.0, 2.0}, std::nullopt);
  expect_rel(s.GA2, 15.0 / 17.5 * 1.0 * 2.0);
  EXPECT_EQ(s.rhoA, 0.0);
  const Section t = derive_section(m, Rectangle{1.0, 2.0}, 0.9);
  expect_rel(t.GA2, 0.9 * 2.0);
  expect_rel(t.GA3, 0.9 * 2.0);
}

}  // namespace
}  // namespace flexdyn::model
