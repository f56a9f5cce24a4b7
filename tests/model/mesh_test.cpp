#include "flexdyn/model/mesh.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace flexdyn::model {
namespace {

constexpr double kPi = std::numbers::pi;
// Positions come from a handful of flops on numbers of order 100: 1e-12 is a few ulps there.
constexpr double kGeometryTolerance = 1e-12;

TEST(LinePoints, EqualSpacingWithExactEnds) {
  const Vec3 a(1, 2, 3), b(5, -2, 3.5);
  const auto p = line_points(a, b, 4);
  ASSERT_EQ(p.size(), 5u);
  EXPECT_EQ(p.front(), a);
  EXPECT_EQ(p.back(), b);
  for (int k = 0; k <= 4; ++k) {
    EXPECT_LT((p[k] - (a + (b - a) * k / 4.0)).norm(), kGeometryTolerance) << k;
  }
}

TEST(ArcPoints, QuarterCircleHitsTheCirclePointsAtEqualAngles) {
  // Quarter circle of radius 2 about (1, 1, 0) from (3, 1, 0) to (1, 3, 0): point k at angle
  // k * 90/3 degrees is (1 + 2 cos, 1 + 2 sin, 0).
  const Vec3 c(1, 1, 0);
  const auto p = arc_points(Vec3(3, 1, 0), Vec3(1, 3, 0), c, 3);
  ASSERT_EQ(p.size(), 4u);
  for (int k = 0; k <= 3; ++k) {
    const double phi = kPi / 2 * k / 3;
    EXPECT_LT((p[k] - Vec3(1 + 2 * std::cos(phi), 1 + 2 * std::sin(phi), 0)).norm(),
              kGeometryTolerance)
        << k;
  }
  EXPECT_EQ(p.front(), Vec3(3, 1, 0));
  EXPECT_EQ(p.back(), Vec3(1, 3, 0));
}

TEST(ArcPoints, GoesTheShorterWay) {
  // From (1,0,0) to (0,-1,0) about the origin: the short way is 90 degrees clockwise about z,
  // so the midpoint is at -45 degrees, not at 135 degrees.
  const auto p = arc_points(Vec3(1, 0, 0), Vec3(0, -1, 0), Vec3::Zero(), 2);
  EXPECT_LT((p[1] - Vec3(std::sqrt(0.5), -std::sqrt(0.5), 0)).norm(), kGeometryTolerance);
  EXPECT_LT((arc_normal(Vec3(1, 0, 0), Vec3(0, -1, 0), Vec3::Zero()) - Vec3(0, 0, -1)).norm(),
            kGeometryTolerance);
}

TEST(ArcPoints, FortyFiveDegreeBendOfThePaper) {
  // Radius 100, center (100, 0, 0), from the origin to (100 - 100 cos 45, 0, 100 sin 45), in the
  // x-z plane. Eight elements of pi/32 each: chord 2 R sin(pi/64), total 16 R sin(pi/64).
  const double r = 100.0;
  const Vec3 c(100, 0, 0);
  const Vec3 to(100 - r * std::cos(kPi / 4), 0, r * std::sin(kPi / 4));
  ASSERT_EQ(check_arc(Vec3::Zero(), to, c), ArcError::kNone);
  const auto p = arc_points(Vec3::Zero(), to, c, 8);
  double length = 0;
  for (int k = 1; k <= 8; ++k) {
    EXPECT_NEAR((p[k] - c).norm(), r, kGeometryTolerance);
    EXPECT_NEAR((p[k] - p[k - 1]).norm(), 2 * r * std::sin(kPi / 64), kGeometryTolerance);
    EXPECT_NEAR(p[k].y(), 0.0, kGeometryTolerance);
    length += (p[k] - p[k - 1]).norm();
  }
  EXPECT_NEAR(length, 16 * r * std::sin(kPi / 64), kGeometryTolerance);
  // The plane normal (from - c) x (to - c) is +y for this bend.
  EXPECT_LT((arc_normal(Vec3::Zero(), to, c) - Vec3::UnitY()).norm(), kGeometryTolerance);
}

TEST(CheckArc, RejectsUnequalRadiiCollinearPointsAndZeroRadius) {
  const Vec3 c = Vec3::Zero();
  EXPECT_EQ(check_arc(Vec3(1, 0, 0), Vec3(0, 1, 0), c), ArcError::kNone);
  EXPECT_EQ(check_arc(Vec3(1, 0, 0), Vec3(0, 1 + 1e-6, 0), c), ArcError::kRadiiDiffer);
  // Within the relative tolerance 1e-9 the radii count as equal.
  EXPECT_EQ(check_arc(Vec3(1, 0, 0), Vec3(0, 1 + 1e-11, 0), c), ArcError::kNone);
  EXPECT_EQ(check_arc(Vec3(1, 0, 0), Vec3(-1, 0, 0), c), ArcError::kCollinear);  // 180 degrees
  EXPECT_EQ(check_arc(Vec3(1, 0, 0), Vec3(1, 0, 0), c), ArcError::kCollinear);   // same point
  EXPECT_EQ(check_arc(c, Vec3(1, 0, 0), c), ArcError::kZeroRadius);
}

TEST(DefaultE2, GlobalZThenGlobalYNearZThenArcNormal) {
  EXPECT_EQ(default_e2(Vec3::UnitX(), std::nullopt), Vec3::UnitZ());
  EXPECT_EQ(default_e2(Vec3(0.6, 0, 0.8), std::nullopt), Vec3::UnitZ());
  EXPECT_EQ(default_e2(Vec3::UnitZ(), std::nullopt), Vec3::UnitY());
  EXPECT_EQ(default_e2(-Vec3::UnitZ(), std::nullopt), Vec3::UnitY());
  // |E1 . z| = 1 - 1e-7 > 1 - 1e-6: switches to y.
  const Vec3 near_z(std::sqrt(1 - (1 - 1e-7) * (1 - 1e-7)), 0, 1 - 1e-7);
  EXPECT_EQ(default_e2(near_z, std::nullopt), Vec3::UnitY());
  EXPECT_EQ(default_e2(Vec3::UnitX(), Vec3(0, -1, 0)), Vec3(0, -1, 0));
}

TEST(SectionFrame, ProjectsE2NormalToTheAxis) {
  const auto f = section_frame(Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 1, 1));
  ASSERT_TRUE(f);
  EXPECT_LT((f->col(0) - Vec3::UnitX()).norm(), 1e-15);
  EXPECT_LT((f->col(1) - Vec3(0, 1, 1).normalized()).norm(), 1e-15);
  EXPECT_LT((f->col(2) - Vec3(0, -1, 1).normalized()).norm(), 1e-15);
  // e2 with an axial part: only its normal part counts.
  const auto g = section_frame(Vec3(0, 0, 0), Vec3(0, 3, 0), Vec3(5, 7, 0));
  ASSERT_TRUE(g);
  EXPECT_LT((g->col(1) - Vec3::UnitX()).norm(), 1e-15);
  EXPECT_LT((g->col(2) - Vec3(0, 0, -1)).norm(), 1e-15);  // y x x = -z
  EXPECT_NEAR(g->determinant(), 1.0, 1e-15);
}

TEST(SectionFrame, FailsForParallelZeroOrDegenerateInput) {
  EXPECT_FALSE(section_frame(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(3, 0, 0)));
  EXPECT_FALSE(section_frame(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1e-7, 0)));  // < 1e-6
  EXPECT_TRUE(section_frame(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1e-5, 0)));   // > 1e-6
  EXPECT_FALSE(section_frame(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3::Zero()));
  EXPECT_FALSE(section_frame(Vec3(1, 1, 1), Vec3(1, 1, 1), Vec3::UnitZ()));
}

}  // namespace
}  // namespace flexdyn::model
