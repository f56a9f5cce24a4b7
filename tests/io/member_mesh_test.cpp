// Members meshed by the reader: interior node ids and positions, element ids, chains, frames;
// the summary of `flexdyn check`.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "flexdyn/io/model_reader.hpp"
#include "io/reader_test_helpers.hpp"

namespace flexdyn::io {
namespace {

using model::Mat3;
using model::Vec3;
using testing::all_errors;
using testing::kBase;
using testing::read_valid;

constexpr double kPi = std::numbers::pi;
// Positions of order 100 from a few flops: 1e-12 is a few ulps.
constexpr double kGeometryTolerance = 1e-12;

void expect_orthonormal_right_handed(const Mat3& e) {
  EXPECT_LT((e.transpose() * e - Mat3::Identity()).norm(), 1e-14);
  EXPECT_NEAR(e.determinant(), 1.0, 1e-14);
}

TEST(MemberMesh, StraightMemberIdsPositionsAndChain) {
  const model::Model m = read_valid(R"(analysis: {type: static}
sections:
  - {id: s, EA: 1, GA2: 1, GA3: 1, GJ: 1, EI2: 1, EI3: 1, rhoA: 2}
nodes:
  - {id: a, position: [0, 0, 0], mass: 0.5}
  - {id: b, position: [4, 2, 0]}
members:
  - {id: m, section: s, from: a, to: b, elements: 4}
supports:
  - {node: a, fix: all}
)");
  ASSERT_EQ(m.nodes.size(), 5u);  // user nodes first, then m/1 .. m/3
  ASSERT_EQ(m.elements.size(), 4u);
  for (int k = 1; k <= 3; ++k) {
    const model::Node& n = m.nodes[1 + k];
    EXPECT_EQ(n.id, "m/" + std::to_string(k));
    EXPECT_TRUE(n.generated);
    EXPECT_EQ(n.mass, 0.0);
    EXPECT_EQ(n.orientation, Mat3::Identity());
    EXPECT_LT((n.position - Vec3(k, 0.5 * k, 0)).norm(), kGeometryTolerance);
  }
  const int chain[] = {0, 2, 3, 4, 1};  // a, m/1, m/2, m/3, b
  for (int k = 1; k <= 4; ++k) {
    const model::Element& e = m.elements[k - 1];
    EXPECT_EQ(e.id, "m:" + std::to_string(k));
    EXPECT_EQ(e.node_i, chain[k - 1]);
    EXPECT_EQ(e.node_j, chain[k]);
    EXPECT_EQ(e.section, 0);
    EXPECT_NEAR(e.length, std::sqrt(1.25), kGeometryTolerance);
    // Default e2 = global z; E1 = (2, 1, 0)/sqrt 5, E3 = E1 x z = (1, -2, 0)/sqrt 5.
    EXPECT_LT((e.frame.col(0) - Vec3(2, 1, 0) / std::sqrt(5.0)).norm(), 1e-15);
    EXPECT_LT((e.frame.col(1) - Vec3::UnitZ()).norm(), 1e-15);
    EXPECT_LT((e.frame.col(2) - Vec3(1, -2, 0) / std::sqrt(5.0)).norm(), 1e-15);
  }
  // Summary: 5 nodes, 30 - 6 dofs, mass 0.5 + rhoA L = 0.5 + 2 sqrt(20), length sqrt(20).
  const model::ModelSummary s = model::summarize(m);
  EXPECT_EQ(s.nodes, 5);
  EXPECT_EQ(s.elements, 4);
  EXPECT_EQ(s.dofs, 24);
  EXPECT_NEAR(s.mass, 0.5 + 2 * std::sqrt(20.0), 1e-12);
  EXPECT_NEAR(s.length, std::sqrt(20.0), 1e-12);
}

TEST(MemberMesh, VerticalMemberTakesGlobalYAsDefaultE2) {
  const model::Model m = read_valid(std::string(R"(analysis: {type: dynamic, t_end: 1}
sections:
  - {id: s, EA: 1, GA2: 1, GA3: 1, GJ: 1, EI2: 1, EI3: 1}
nodes:
  - {id: a, position: [0, 0, 0]}
  - {id: b, position: [0, 0, 3]}
  - {id: c, position: [3, 0, 0]}
members:
  - {id: up, section: s, from: a, to: b, elements: 2}
  - {id: side, section: s, from: a, to: c, e2: [0, 1, 1]}
)"));
  ASSERT_EQ(m.elements.size(), 3u);
  // E1 = z, E2 = y, E3 = z x y = -x.
  EXPECT_LT((m.elements[0].frame.col(1) - Vec3::UnitY()).norm(), 1e-15);
  EXPECT_LT((m.elements[0].frame.col(2) + Vec3::UnitX()).norm(), 1e-15);
  // Explicit e2 (0, 1, 1) is already normal to x: normalised.
  EXPECT_EQ(m.elements[2].id, "side:1");
  EXPECT_LT((m.elements[2].frame.col(1) - Vec3(0, 1, 1).normalized()).norm(), 1e-15);
  EXPECT_EQ(m.nodes.size(), 4u);  // one interior node up/1; side has one element, none
  EXPECT_EQ(m.nodes[3].id, "up/1");
}

TEST(MemberMesh, FortyFiveDegreeBend) {
  const ReadResult r =
      read_model_file(std::string(FLEXDYN_SOURCE_DIR) + "/tests/io/models/bend45.yaml");
  ASSERT_TRUE(r.model) << all_errors(r);
  const model::Model& m = *r.model;
  const Vec3 center(100, 0, 0);
  ASSERT_EQ(m.nodes.size(), 9u);
  ASSERT_EQ(m.elements.size(), 8u);
  // Interior node k at angle k pi/32 from the root, on the circle in the x-z plane:
  // (100 - 100 cos phi, 0, 100 sin phi).
  for (int k = 1; k <= 7; ++k) {
    const model::Node& n = m.nodes[1 + k];
    const double phi = k * kPi / 32;
    EXPECT_EQ(n.id, "bend/" + std::to_string(k));
    EXPECT_LT((n.position - Vec3(100 - 100 * std::cos(phi), 0, 100 * std::sin(phi))).norm(),
              kGeometryTolerance)
        << n.id;
  }
  double length = 0;
  for (const model::Element& e : m.elements) {
    length += e.length;
    EXPECT_NEAR(e.length, 200 * std::sin(kPi / 64), kGeometryTolerance) << e.id;
    // Default e2 of an arc member: the plane normal (from - c) x (to - c) = +y.
    EXPECT_LT((e.frame.col(1) - Vec3::UnitY()).norm(), 1e-15) << e.id;
    const Vec3 chord = m.nodes[e.node_j].position - m.nodes[e.node_i].position;
    EXPECT_LT((e.frame.col(0) - chord.normalized()).norm(), 1e-15) << e.id;
    expect_orthonormal_right_handed(e.frame);
  }
  EXPECT_EQ(m.elements.back().id, "bend:8");
  EXPECT_EQ(m.elements.back().node_j, 1);  // ends at tip
  // The chord sum: 8 chords of 2 R sin(pi/64), R = 100.
  EXPECT_NEAR(length, 16 * 100 * std::sin(kPi / 64), kGeometryTolerance);
  const model::ModelSummary s = model::summarize(m);
  EXPECT_NEAR(s.length, 16 * 100 * std::sin(kPi / 64), kGeometryTolerance);
  EXPECT_EQ(s.dofs, 9 * 6 - 6);
  EXPECT_EQ(s.mass, 0.0);
}

TEST(MemberMesh, ArcWithExplicitE2GoesTheShortWay) {
  // Quarter circle about the origin from (1,0,0) to (0,-1,0): the short way passes -45 degrees.
  // e2 = z is the (negative) plane normal itself; the default would be (0, 0, -1).
  const std::string head = R"(analysis: {type: dynamic, t_end: 1}
sections:
  - {id: s, EA: 1, GA2: 1, GA3: 1, GJ: 1, EI2: 1, EI3: 1}
nodes:
  - {id: p, position: [1, 0, 0]}
  - {id: q, position: [0, -1, 0]}
members:
  - {id: arc, section: s, from: p, to: q, elements: 2, arc: {center: [0, 0, 0]})";
  const std::string with_e2 = head + ", e2: [0, 0, 1]}\n";
  const std::string without = head + "}\n";
  const model::Model m = read_valid(with_e2);
  ASSERT_EQ(m.nodes.size(), 3u);
  EXPECT_EQ(m.nodes[2].id, "arc/1");
  EXPECT_LT((m.nodes[2].position - Vec3(std::sqrt(0.5), -std::sqrt(0.5), 0)).norm(),
            kGeometryTolerance);
  EXPECT_LT((m.elements[0].frame.col(1) - Vec3::UnitZ()).norm(), 1e-15);
  const model::Model d = read_valid(without);
  EXPECT_LT((d.elements[0].frame.col(1) + Vec3::UnitZ()).norm(), 1e-15);
}

TEST(MemberMesh, OneElementByDefaultAndElementsOrderedMembersThenBeams) {
  const model::Model m = read_valid(std::string(kBase) + R"(beams:
  - {id: first_in_file, nodes: [b, a], section: s}
members:
  - {id: m, section: s, from: a, to: b}
)");
  ASSERT_EQ(m.elements.size(), 2u);
  EXPECT_EQ(m.elements[0].id, "m:1");
  EXPECT_EQ(m.elements[1].id, "first_in_file");
  EXPECT_EQ(m.elements[1].node_i, 1);
  EXPECT_EQ(m.nodes.size(), 2u);
}

}  // namespace
}  // namespace flexdyn::io
