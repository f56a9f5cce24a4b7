// The `joints:` section of the model file (MODEL_FORMAT.md; docs/model_reader.md, "Joints"):
// every type with its defaults and frames, ground on either side, drives and springs, every
// error with its message at the line and column of the offending key or value, and the
// summary of `flexdyn check`.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "flexdyn/io/model_reader.hpp"
#include "io/check_helpers.hpp"
#include "io/reader_test_helpers.hpp"

namespace flexdyn::io {
namespace {

using model::JointType;
using model::Mat3;
using model::Vec3;
using testing::all_errors;
using testing::has_error;
using testing::only_error;
using testing::read;

/// Joint frames are built from unit vectors by a few products: round-off only.
constexpr double kFrameTolerance = 1e-15;

/// A dynamic model of 8 lines: nodes a [0,0,0], b [1,0,0] (mass and inertia), c [2,0,0] turned
/// 90 degrees about z (a1 = y, a2 = -x), with a beam b-c. `joints` starts at line 9.
std::string model(const std::string& joints,
                  const std::string& analysis = "{type: dynamic, t_end: 1}") {
  return "analysis: " + analysis +
         "\n"
         "sections:\n"
         "  - {id: s, EA: 1, GA2: 1, GA3: 1, GJ: 1, EI2: 1, EI3: 1, rhoA: 1, rhoJ: 1}\n"
         "nodes:\n"
         "  - {id: a, position: [0, 0, 0], mass: 1, inertia: [1, 1, 1]}\n"
         "  - {id: b, position: [1, 0, 0], mass: 1, inertia: [1, 1, 1]}\n"
         "  - {id: c, position: [2, 0, 0], orientation: {axis: [0, 0, 1], angle_deg: 90}}\n"
         "beams: [{id: bc, nodes: [b, c], section: s}]\n" +
         joints;
}

/// One joint entry at line 10.
std::string joint(const std::string& entry) {
  return model("joints:\n  - " + entry + "\n");
}

/// `frame` is `expected` within round-off, and orthonormal and right-handed.
::testing::AssertionResult frame_is(const Mat3& frame, const Mat3& expected) {
  const double error = (frame - expected).cwiseAbs().maxCoeff();
  const double orthonormal = (frame.transpose() * frame - Mat3::Identity()).cwiseAbs().maxCoeff();
  if (error <= kFrameTolerance && orthonormal <= kFrameTolerance && frame.determinant() > 0.0) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "frame\n"
                                       << frame << "\nexpected\n"
                                       << expected << "\n(error " << error << ")";
}

Mat3 columns(const Vec3& e1, const Vec3& e2, const Vec3& e3) {
  Mat3 m;
  m << e1, e2, e3;
  return m;
}

// --- good models ---

TEST(Joints, EveryTypeWithItsFrame) {
  const model::Model m = testing::read_valid(model(R"(joints:
  - {id: weld, type: rigid, nodes: [a, b]}
  - {id: ball, type: spherical, nodes: [b, ground]}
  - {id: cardan, type: universal, nodes: [a, c], axes: [[0, 0, 2], [0, -3, 0]]}
  - {id: hinge, type: revolute, nodes: [ground, a], axis: [0, 0, 5]}
  - {id: slider, type: prismatic, nodes: [b, c], axis: [1, 1, 0]}
  - {id: sleeve, type: cylindrical, nodes: [c, ground], axis: [0, 1, 0]}
)"));
  ASSERT_EQ(m.joints.size(), 6u);
  const std::vector<JointType> types{JointType::kRigid,     JointType::kSpherical,
                                     JointType::kUniversal, JointType::kRevolute,
                                     JointType::kPrismatic, JointType::kCylindrical};
  const std::vector<std::string> ids{"weld", "ball", "cardan", "hinge", "slider", "sleeve"};
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(m.joints[i].id, ids[i]);  // file order
    EXPECT_EQ(m.joints[i].type, types[i]) << ids[i];
    EXPECT_FALSE(m.joints[i].drive) << ids[i];
    EXPECT_FALSE(m.joints[i].spring) << ids[i];
  }
  // nodes: indices in file order, ground on either side
  EXPECT_EQ(m.joints[0].node_a, 0);
  EXPECT_EQ(m.joints[0].node_b, 1);
  EXPECT_EQ(m.joints[1].node_a, 1);
  EXPECT_EQ(m.joints[1].node_b, model::kGround);
  EXPECT_EQ(m.joints[3].node_a, model::kGround);
  EXPECT_EQ(m.joints[3].node_b, 0);
  EXPECT_EQ(m.joints[5].node_a, 2);
  EXPECT_EQ(m.joints[5].node_b, model::kGround);
  // rigid and spherical: the global axes
  EXPECT_EQ(m.joints[0].frame, Mat3::Identity());
  EXPECT_EQ(m.joints[1].frame, Mat3::Identity());
  // universal: e1, e2 the two axes normalised, e3 = e1 x e2
  EXPECT_TRUE(frame_is(m.joints[2].frame, columns(Vec3::UnitZ(), -Vec3::UnitY(), Vec3::UnitX())));
  // revolute, prismatic, cylindrical: e3 the axis, e1 e2 as joint_frame_from_axis completes it
  EXPECT_TRUE(frame_is(m.joints[3].frame, Mat3::Identity()));  // z: e1 = x (first smallest)
  const double h = std::sqrt(0.5);
  // (1, 1, 0): smallest along z, so e1 = z and e2 = e3 x e1
  EXPECT_TRUE(frame_is(m.joints[4].frame, columns(Vec3::UnitZ(), Vec3(h, -h, 0), Vec3(h, h, 0))));
  // y: x and z tie at 0, the first wins: e1 = x, e2 = y x x = -z
  EXPECT_TRUE(frame_is(m.joints[5].frame, columns(Vec3::UnitX(), -Vec3::UnitZ(), Vec3::UnitY())));
  for (const model::Joint& j : {m.joints[3], m.joints[4], m.joints[5]}) {
    EXPECT_TRUE(frame_is(j.frame, model::joint_frame_from_axis(j.frame.col(2)))) << j.id;
  }
}

TEST(Joints, AtDefaultsToTheFirstNodeOrTheSecondAfterGround) {
  const model::Model m = testing::read_valid(model(R"(joints:
  - {id: j1, type: spherical, nodes: [b, a]}
  - {id: j2, type: spherical, nodes: [ground, c]}
  - {id: j3, type: spherical, nodes: [c, ground]}
  - {id: j4, type: spherical, nodes: [a, b], at: [0.5, -1, 2]}
  - {id: j5, type: spherical, nodes: [ground, b], at: [7, 8, 9]}
)"));
  ASSERT_EQ(m.joints.size(), 5u);
  EXPECT_EQ(m.joints[0].at, Vec3(1, 0, 0));
  EXPECT_EQ(m.joints[1].at, Vec3(2, 0, 0));
  EXPECT_EQ(m.joints[2].at, Vec3(2, 0, 0));
  EXPECT_EQ(m.joints[3].at, Vec3(0.5, -1, 2));
  EXPECT_EQ(m.joints[4].at, Vec3(7, 8, 9));
}

TEST(Joints, DriveAndSpringOfRevoluteAndPrismaticJoints) {
  const model::Model m = testing::read_valid(model(R"(joints:
  - {id: motor, type: revolute, nodes: [a, ground], axis: [0, 0, 1], drive: "2*pi*t"}
  - id: damper
    type: prismatic
    nodes: [b, c]
    axis: [1, 0, 0]
    drive: 0.25
    spring: {stiffness: 100, damping: 0.5, rest: -0.1}
  - {id: spring_only, type: revolute, nodes: [c, ground], axis: [0, 0, 1], spring: {damping: 3}}
  - {id: empty_spring, type: prismatic, nodes: [c, a], axis: [0, 1, 0], spring: {}}
)"));
  ASSERT_EQ(m.joints.size(), 4u);
  ASSERT_TRUE(m.joints[0].drive);
  EXPECT_EQ(m.joints[0].drive->text(), "2*pi*t");
  EXPECT_NEAR((*m.joints[0].drive)(0.5), M_PI, 1e-15);
  EXPECT_FALSE(m.joints[0].spring);
  ASSERT_TRUE(m.joints[1].drive);
  EXPECT_EQ((*m.joints[1].drive)(3.0), 0.25);  // a number is a constant
  ASSERT_TRUE(m.joints[1].spring);
  EXPECT_EQ(m.joints[1].spring->stiffness, 100.0);
  EXPECT_EQ(m.joints[1].spring->damping, 0.5);
  EXPECT_EQ(m.joints[1].spring->rest, -0.1);
  EXPECT_FALSE(m.joints[2].drive);
  ASSERT_TRUE(m.joints[2].spring);
  EXPECT_EQ(m.joints[2].spring->stiffness, 0.0);  // each key defaults to 0
  EXPECT_EQ(m.joints[2].spring->damping, 3.0);
  EXPECT_EQ(m.joints[2].spring->rest, 0.0);
  ASSERT_TRUE(m.joints[3].spring);
  EXPECT_EQ(m.joints[3].spring->stiffness, 0.0);
}

TEST(Joints, NoJointsSectionOrAnEmptyOne) {
  EXPECT_TRUE(testing::read_valid(model("")).joints.empty());
  EXPECT_TRUE(testing::read_valid(model("joints:\n")).joints.empty());
  EXPECT_TRUE(testing::read_valid(model("joints: []\n")).joints.empty());
  // an empty list in a modal analysis is no joint either
  EXPECT_TRUE(testing::read_valid(model("joints: []\n", "{type: modal}")).joints.empty());
}

TEST(Joints, IdsAreIntegersOrTextAndNodesMayBeGenerated) {
  const model::Model m =
      testing::read_valid(model(R"(members: [{id: m, section: s, from: a, to: c, elements: 2}]
joints:
  - {id: 007, type: spherical, nodes: [m/1, ground]}
  - {id: "007", type: rigid, nodes: [m/1, b]}
)"));
  ASSERT_EQ(m.joints.size(), 2u);
  EXPECT_EQ(m.joints[0].id, "7");  // a plain integer id has one spelling
  EXPECT_EQ(m.joints[1].id, "007");
  EXPECT_EQ(m.nodes[static_cast<std::size_t>(m.joints[0].node_a)].id, "m/1");
  EXPECT_EQ(m.joints[0].at, Vec3(1, 0, 0));  // the interior node's position
}

/// A universal joint whose axes are orthogonal only to the round-off of written digits.
TEST(Joints, UniversalAxesOrthogonalWithinTheTolerance) {
  const model::Model m = testing::read_valid(
      joint("{id: u, type: universal, nodes: [a, b], axes: [[1, 0, 0], [1e-10, 1, 0]]}"));
  ASSERT_EQ(m.joints.size(), 1u);
  EXPECT_NEAR(m.joints[0].frame.col(1).norm(), 1.0, kFrameTolerance);
  EXPECT_NEAR(m.joints[0].frame.col(2).z(), 1.0, kFrameTolerance);
}

/// Axes of any length give unit frame columns: entries whose squares overflow or underflow too.
TEST(Joints, AxesOfAnyLength) {
  const model::Model m = testing::read_valid(model(R"(joints:
  - {id: h, type: revolute, nodes: [a, ground], axis: [1e200, 0, 1e200]}
  - {id: u, type: universal, nodes: [ground, b], axes: [[1e300, 0, 0], [0, 1e-300, 0]]}
)"));
  ASSERT_EQ(m.joints.size(), 2u);
  const double h = std::sqrt(0.5);
  EXPECT_TRUE(frame_is(m.joints[0].frame, model::joint_frame_from_axis(Vec3(h, 0, h))));
  EXPECT_NEAR((m.joints[0].frame.col(2) - Vec3(h, 0, h)).norm(), 0.0, kFrameTolerance);
  EXPECT_TRUE(frame_is(m.joints[1].frame, Mat3::Identity()));
}

/// Prescribed motion of the node of a rigid joint to ground is fine: the reader adds no rule.
TEST(Joints, PrescribedNodeOfARigidJointToGround) {
  const model::Model m = testing::read_valid(model(R"(prescribed:
  - {node: a, rotation: {axis: [0, 0, 1], angle: "t"}}
joints:
  - {id: weld, type: rigid, nodes: [a, ground]}
)"));
  EXPECT_EQ(m.joints.size(), 1u);
}

/// A drive is accepted while one side can follow it: a free node, a node whose support leaves
/// the axis component free, or ground against a node that is free about the axis.
TEST(Joints, DrivesWhereOneSideIsFree) {
  const model::Model m = testing::read_valid(model(R"(supports:
  - {node: a, fix: [ux, uy, uz, rx, ry]}
  - {node: b, fix: all}
prescribed:
  - {node: c, displacement: {uy: "t"}}
joints:
  - {id: motor, type: revolute, nodes: [a, ground], axis: [0, 0, 1], drive: "t"}
  - {id: tilt, type: revolute, nodes: [b, c], axis: [0, 1, 0], drive: "t"}
  - {id: push, type: prismatic, nodes: [c, ground], axis: [1, 0, 0], drive: "t"}
  - {id: both, type: prismatic, nodes: [c, b], axis: [1, 1, 0], drive: "t"}
)"));
  EXPECT_EQ(m.joints.size(), 4u);
}

/// A static model held only by a joint to ground needs no supports.
TEST(Joints, StaticModelHeldByAJointToGround) {
  const model::Model m =
      testing::read_valid(model("joints:\n  - {id: weld, type: rigid, nodes: [a, ground]}\n"
                                "  - {id: w2, type: rigid, nodes: [a, b]}\n",
                                "{type: static}"));
  EXPECT_EQ(m.joints.size(), 2u);
  const model::ModelSummary s = model::summarize(m);
  EXPECT_EQ(s.joints, 2);
  EXPECT_EQ(s.dofs, 18 - 12);
}

// --- errors: one per file, at its line ---

using Case = testing::ErrorCase;

class JointError : public ::testing::TestWithParam<Case> {};

TEST_P(JointError, ReportedWithKeyAndLine) {
  const Case& c = GetParam();
  EXPECT_TRUE(only_error(read(c.yaml), c.line, c.fragments)) << c.name;
}

TEST_P(JointError, SameThroughADocumentWithAnOverride) {
  EXPECT_TRUE(testing::same_through_document(GetParam().yaml)) << GetParam().name;
}

const Case kJointCases[] = {
    {"UnknownType",
     joint("{id: j, type: revolut, nodes: [a, b], axis: [0, 0, 1]}"),
     10,
     {"'type' in joint 'j' is 'revolut'; expected rigid, spherical, universal, revolute, "
      "prismatic or cylindrical (did you mean 'revolute'?)"}},
    {"MissingType",
     joint("{id: j, nodes: [a, b]}"),
     10,
     {"missing required key 'type' in joint 'j'; expected type: the relative motion it allows"}},
    {"MissingNodes",
     joint("{id: j, type: spherical}"),
     10,
     {"missing required key 'nodes' in joint 'j'; expected nodes: the two node ids; ground for "
      "the fixed global frame"}},
    {"MissingId",
     joint("{type: spherical, nodes: [a, b]}"),
     10,
     {"missing required key 'id' in joint #1"}},
    {"UnknownKey",
     joint("{id: j, type: revolute, nodes: [a, b], axis: [0, 0, 1], drvie: t}"),
     10,
     {"unknown key 'drvie' in joint 'j'; expected one of id, type, nodes, at, axis, axes, drive, "
      "spring (did you mean 'drive'?)"}},
    {"OneNode",
     joint("{id: j, type: spherical, nodes: [a]}"),
     10,
     {"'nodes' in joint 'j' is a list of 1 entry; expected a list of 2 node ids (or ground)"}},
    {"ThreeNodes",
     joint("{id: j, type: spherical, nodes: [a, b, c]}"),
     10,
     {"'nodes' in joint 'j' is a list of 3 entries; expected a list of 2 node ids (or ground)"}},
    {"NodesNotList",
     joint("{id: j, type: spherical, nodes: a}"),
     10,
     {"'nodes' in joint 'j' is 'a'; expected a list of 2 node ids (or ground)"}},
    {"UnknownNode",
     joint("{id: j, type: spherical, nodes: [a, bb]}"),
     10,
     {"entry 2 of 'nodes' in joint 'j' names the unknown node 'bb'; expected an existing node "
      "id or ground (did you mean 'b'?)"}},
    {"GroundMisspelt",
     joint("{id: j, type: spherical, nodes: [a, grund]}"),
     10,
     {"names the unknown node 'grund'; expected an existing node id or ground (did you mean "
      "'ground'?)"}},
    {"UnknownNodeListsTheIds",
     joint("{id: j, type: spherical, nodes: [xyzzy, a]}"),
     10,
     {"entry 1 of 'nodes' in joint 'j' names the unknown node 'xyzzy'; expected an existing "
      "node id or ground (one of a, b, c, ground)"}},
    {"NodeToItself",
     joint("{id: j, type: spherical, nodes: [b, b]}"),
     10,
     {"joint 'j' joins node 'b' to itself; expected two different nodes, or a node and ground"}},
    {"GroundToGround",
     joint("{id: j, type: rigid, nodes: [ground, ground]}"),
     10,
     {"joint 'j' joins the ground to itself; expected two different nodes, or a node and "
      "ground"}},
    {"DuplicateId",
     model("joints:\n  - {id: j, type: spherical, nodes: [a, b]}\n"
           "  - {id: j, type: rigid, nodes: [b, c]}\n"),
     11,
     {"duplicate joint id 'j'; expected unique joint ids (first defined at line 10)"}},
    {"AtTooShort",
     joint("{id: j, type: spherical, nodes: [a, b], at: [1, 2]}"),
     10,
     {"'at' in joint 'j' is a list of 2 entries; expected a list of 3 numbers"}},
    {"AtEntryText",
     joint("{id: j, type: spherical, nodes: [a, b], at: [1, x, 2]}"),
     10,
     {"entry 2 of 'at' in joint 'j' is 'x'; expected a number"}},
    {"RevoluteWithoutAxis",
     joint("{id: j, type: revolute, nodes: [a, b]}"),
     10,
     {"missing required key 'axis' in joint 'j'; expected axis: the joint axis of a revolute "
      "joint, a list of 3 numbers (global, at t = 0)"}},
    {"PrismaticWithoutAxis",
     joint("{id: j, type: prismatic, nodes: [a, b]}"),
     10,
     {"missing required key 'axis' in joint 'j'; expected axis: the joint axis of a prismatic"}},
    {"CylindricalWithoutAxis",
     joint("{id: j, type: cylindrical, nodes: [a, b]}"),
     10,
     {"missing required key 'axis' in joint 'j'; expected axis: the joint axis of a "
      "cylindrical"}},
    {"AxisTooLong",
     joint("{id: j, type: revolute, nodes: [a, b], axis: [0, 0, 1, 0]}"),
     10,
     {"'axis' in joint 'j' is a list of 4 entries; expected a list of 3 numbers"}},
    {"AxisZero",
     joint("{id: j, type: cylindrical, nodes: [a, b], axis: [0, 0, 0]}"),
     10,
     {"'axis' in joint 'j' has zero length; expected a nonzero joint axis"}},
    {"AxisOnSpherical",
     joint("{id: j, type: spherical, nodes: [a, b], axis: [0, 0, 1]}"),
     10,
     {"key 'axis' in joint 'j' belongs to a revolute, prismatic or cylindrical joint, not a "
      "spherical one; expected one of id, type, nodes, at"}},
    {"AxisOnUniversal",
     joint("{id: j, type: universal, nodes: [a, b], axes: [[1, 0, 0], [0, 1, 0]], axis: [0, 0, "
           "1]}"),
     10,
     {"key 'axis' in joint 'j' belongs to a revolute, prismatic or cylindrical joint, not a "
      "universal one; expected one of id, type, nodes, at, axes"}},
    {"AxesOnRevolute",
     joint("{id: j, type: revolute, nodes: [a, b], axis: [0, 0, 1], axes: [[1, 0, 0], [0, 1, "
           "0]]}"),
     10,
     {"key 'axes' in joint 'j' belongs to a universal joint, not a revolute one; expected one "
      "of id, type, nodes, at, axis, drive, spring"}},
    {"UniversalWithoutAxes",
     joint("{id: j, type: universal, nodes: [a, b]}"),
     10,
     {"missing required key 'axes' in joint 'j'; expected axes: the two orthogonal axes of a "
      "universal joint, a list of 2 lists of 3 numbers"}},
    {"AxesOne",
     joint("{id: j, type: universal, nodes: [a, b], axes: [[1, 0, 0]]}"),
     10,
     {"'axes' in joint 'j' is a list of 1 entry; expected a list of 2 axes, each a list of 3 "
      "numbers"}},
    {"AxesFlat",
     joint("{id: j, type: universal, nodes: [a, b], axes: [1, 0, 0]}"),
     10,
     {"'axes' in joint 'j' is a list of 3 entries; expected a list of 2 axes"}},
    {"AxesEntryTooShort",
     joint("{id: j, type: universal, nodes: [a, b], axes: [[1, 0, 0], [0, 1]]}"),
     10,
     {"entry 2 of 'axes' in joint 'j' is a list of 2 entries; expected a list of 3 numbers"}},
    {"AxesEntryZero",
     joint("{id: j, type: universal, nodes: [a, b], axes: [[0, 0, 0], [0, 1, 0]]}"),
     10,
     {"entry 1 of 'axes' in joint 'j' has zero length; expected a nonzero joint axis"}},
    {"AxesNotOrthogonal",
     joint("{id: j, type: universal, nodes: [a, b], axes: [[1, 0, 0], [1, 1, 0]]}"),
     10,
     {"the axes of joint 'j' are not orthogonal (45 degrees apart, |a.b| = 0.707107 |a| |b|); "
      "expected two orthogonal axes (|a.b| <= 1e-9 |a| |b|)"}},
    {"AxesJustNotOrthogonal",
     joint("{id: j, type: universal, nodes: [a, b], axes: [[1, 0, 0], [1e-8, 1, 0]]}"),
     10,
     {"the axes of joint 'j' are not orthogonal"}},
    {"DriveOnRigid",
     joint("{id: j, type: rigid, nodes: [a, b], drive: t}"),
     10,
     {"key 'drive' in joint 'j' belongs to a revolute or prismatic joint, not a rigid one; "
      "expected one of id, type, nodes, at"}},
    {"DriveOnSpherical",
     joint("{id: j, type: spherical, nodes: [a, b], drive: t}"),
     10,
     {"key 'drive' in joint 'j' belongs to a revolute or prismatic joint, not a spherical one"}},
    {"DriveOnUniversal",
     joint("{id: j, type: universal, nodes: [a, b], axes: [[1, 0, 0], [0, 1, 0]], drive: t}"),
     10,
     {"key 'drive' in joint 'j' belongs to a revolute or prismatic joint, not a universal one"}},
    {"DriveOnCylindrical",
     joint("{id: j, type: cylindrical, nodes: [a, b], axis: [1, 0, 0], drive: t}"),
     10,
     {"key 'drive' in joint 'j' belongs to a revolute or prismatic joint, not a cylindrical "
      "one; expected one of id, type, nodes, at, axis"}},
    {"SpringOnCylindrical",
     joint("{id: j, type: cylindrical, nodes: [a, b], axis: [1, 0, 0], spring: {stiffness: 1}}"),
     10,
     {"key 'spring' in joint 'j' belongs to a revolute or prismatic joint, not a cylindrical "
      "one"}},
    {"SpringOnRigid",
     joint("{id: j, type: rigid, nodes: [a, b], spring: {stiffness: 1}}"),
     10,
     {"key 'spring' in joint 'j' belongs to a revolute or prismatic joint, not a rigid one"}},
    {"DriveNotAnExpression",
     joint("{id: j, type: revolute, nodes: [a, b], axis: [0, 0, 1], drive: \"2*x\"}"),
     10,
     {"'drive' in joint 'j' is '2*x', not a valid expression", "expected an expression in t"}},
    {"DriveList",
     joint("{id: j, type: revolute, nodes: [a, b], axis: [0, 0, 1], drive: [1]}"),
     10,
     {"'drive' in joint 'j' is a list of 1 entry; expected an expression in t"}},
    {"SpringNegativeStiffness",
     joint("{id: j, type: revolute, nodes: [a, b], axis: [0, 0, 1], spring: {stiffness: -1}}"),
     10,
     {"'stiffness' in the spring of joint 'j' is -1; expected a number >= 0"}},
    {"SpringNegativeDamping",
     joint("{id: j, type: prismatic, nodes: [a, b], axis: [0, 0, 1], spring: {damping: -2}}"),
     10,
     {"'damping' in the spring of joint 'j' is -2; expected a number >= 0"}},
    {"SpringRestText",
     joint("{id: j, type: prismatic, nodes: [a, b], axis: [0, 0, 1], spring: {rest: abc}}"),
     10,
     {"'rest' in the spring of joint 'j' is 'abc'; expected a number"}},
    {"SpringUnknownKey",
     joint("{id: j, type: revolute, nodes: [a, b], axis: [0, 0, 1], spring: {stifness: 1}}"),
     10,
     {"unknown key 'stifness' in the spring of joint 'j'; expected one of stiffness, damping, "
      "rest (did you mean 'stiffness'?)"}},
    {"SpringNotMap",
     joint("{id: j, type: revolute, nodes: [a, b], axis: [0, 0, 1], spring: 5}"),
     10,
     {"'spring' in joint 'j' is '5'; expected a map"}},
    {"SpringEmpty",
     model("joints:\n  - id: j\n    type: revolute\n    nodes: [a, b]\n    axis: [0, 0, 1]\n"
           "    spring:\n"),
     14,
     {"'spring' in joint 'j' has no value; expected {stiffness, damping, rest} (each optional, "
      "default 0)"}},
    {"EntryNotMap", model("joints:\n  - hinge\n"), 10, {"entry 1 of 'joints' is 'hinge'"}},
    {"JointsNotList",
     model("joints: {id: j}\n"),
     9,
     {"'joints' in the top level is a map; expected a list"}},
    {"NodeNamedGround",
     "analysis: {type: dynamic, t_end: 1}\nnodes:\n  - {id: ground, position: [0, 0, 0], mass: "
     "1, inertia: [1, 1, 1]}\n",
     3,
     {"'id' in node 'ground' is 'ground', the reserved id of the fixed global frame in joints; "
      "expected another node id"}},
    {"ModalWithJoints",
     model("joints:\n  - {id: j, type: spherical, nodes: [a, ground]}\n", "{type: modal}"),
     9,
     {"joints are supported by static and dynamic analyses; expected no joints in a modal "
      "analysis (the linearized analyses do not include joint constraints yet: use supports)"}},
    {"BucklingWithJoints",
     model("supports: [{node: a, fix: all}]\nloads: [{node: c, force: [-1, 0, 0]}]\n"
           "joints:\n  - {id: j, type: rigid, nodes: [b, c]}\n",
           "{type: buckling}"),
     11,
     {"joints are supported by static and dynamic analyses; expected no joints in a buckling "
      "analysis"}},
    // drives of motion that supports or prescribed motion hold on both sides
    {"RevoluteDriveOfAClampedNode",
     model("supports:\n  - {node: a, fix: all}\n"
           "joints:\n  - {id: j, type: revolute, nodes: [a, ground], axis: [0, 0, 1], drive: "
           "t}\n"),
     12,
     {"'drive' in joint 'j' drives the rotation about the joint axis [0, 0, 1], which is "
      "already held on both sides, by the support of node 'a' (line 10) and by the ground; "
      "expected a drive of a motion that supports and prescribed motion leave free on at least "
      "one side"}},
    {"RevoluteDriveHeldInTheNodeAxes",
     // node c has a1 = y, a2 = -x: a global x axis is its a2, held by ry
     model("supports:\n  - {node: c, fix: [ry]}\n"
           "joints:\n  - {id: j, type: revolute, nodes: [ground, c], axis: [-2, 0, 0], drive: "
           "t}\n"),
     12,
     {"drives the rotation about the joint axis [-1, 0, 0], which is already held on both "
      "sides, by the ground and by the support of node 'c' (line 10)"}},
    {"RevoluteDriveBetweenHeldNodes",
     model("supports:\n  - {node: a, fix: [rx, ry, rz]}\n"
           "prescribed:\n  - {node: b, rotation: {axis: [1, 0, 0], angle: t}}\n"
           "joints:\n  - {id: j, type: revolute, nodes: [a, b], axis: [0, 1, 1], drive: t}\n"),
     14,
     {"by the support of node 'a' (line 10) and by the prescribed motion of node 'b' (line "
      "12)"}},
    {"PrismaticDriveOfAHeldTranslation",
     model("supports:\n  - {node: b, fix: [ux, uy]}\n"
           "prescribed:\n  - {node: b, displacement: {uz: \"0\"}}\n"
           "joints:\n  - {id: j, type: prismatic, nodes: [b, ground], axis: [1, 1, 1], drive: "
           "t}\n"),
     14,
     {"'drive' in joint 'j' drives the translation along the joint axis [0.57735, 0.57735, "
      "0.57735], which is already held on both sides, by the support (line 10) and the "
      "prescribed motion (line 12) of node 'b' and by the ground"}},
};
INSTANTIATE_TEST_SUITE_P(Joints, JointError, ::testing::ValuesIn(kJointCases),
                         [](const auto& info) { return info.param.name; });

/// Each diagnostic of `r` as flexdyn prints it, in order.
std::vector<std::string> printed(const ReadResult& r) {
  std::vector<std::string> out;
  for (const Diagnostic& d : r.errors) out.push_back(format_diagnostic(d));
  return out;
}

/// Line and column of each diagnostic of `r`.
std::vector<std::pair<int, int>> positions(const ReadResult& r) {
  std::vector<std::pair<int, int>> out;
  for (const Diagnostic& d : r.errors) out.emplace_back(d.line, d.column);
  return out;
}

TEST(JointErrors, ColumnsOfKeysAndValues) {
  // line 10: "  - {id: j, type: spherical, nodes: [b, b], axis: [0, 0, 1]}": the list of nodes at
  // column 37, the key axis at 45
  EXPECT_EQ(printed(read(joint("{id: j, type: spherical, nodes: [b, b], axis: [0, 0, 1]}"))),
            (std::vector<std::string>{
                "test.yaml:10:37: joint 'j' joins node 'b' to itself; expected two different "
                "nodes, or a node and ground",
                "test.yaml:10:45: key 'axis' in joint 'j' belongs to a revolute, prismatic or "
                "cylindrical joint, not a spherical one; expected one of id, type, nodes, at"}));
  using At = std::vector<std::pair<int, int>>;
  // a missing key at the entry (column 5), a wrong value at the value, an unknown id at itself
  EXPECT_EQ(positions(read(joint("{id: j, type: revolute, nodes: [a, b]}"))), (At{{10, 5}}));
  EXPECT_EQ(positions(read(joint("{id: j, type: hinge, nodes: [a, b]}"))), (At{{10, 19}}));
  EXPECT_EQ(positions(read(joint("{id: j, type: rigid, nodes: [a, q]}"))), (At{{10, 37}}));
}

TEST(JointErrors, ReservedGroundNodeDoesNotCascade) {
  // A node named ground is one error; supports naming it are not "unknown node" errors.
  const ReadResult r = read(R"(analysis: {type: static}
nodes:
  - {id: ground, position: [0, 0, 0]}
  - {id: b, position: [1, 0, 0]}
supports:
  - {node: ground, fix: all}
joints:
  - {id: j, type: rigid, nodes: [b, ground]}
)");
  EXPECT_TRUE(only_error(r, 3, {"'id' in node 'ground' is 'ground', the reserved id"}));
  EXPECT_EQ(r.errors[0].column, 10);
}

TEST(JointErrors, EveryErrorOfSeveralJointsIsReported) {
  const ReadResult r = read(model(R"(supports:
  - {node: a, fix: all}
joints:
  - {id: j1, type: hinge, nodes: [a, b]}
  - {id: j2, type: revolute, nodes: [a, zz]}
  - {id: j3, type: universal, nodes: [b, c], axes: [[1, 0, 0], [1, 0, 0]]}
  - {id: j1, type: spherical, nodes: [c, c]}
  - {id: j5, type: revolute, nodes: [a, ground], axis: [0, 0, 1], drive: t}
  - {id: j6, type: prismatic, nodes: [b, c], axis: [0, 0, 0], spring: {stiffness: -1}}
  - {id: j7, type: rigid, nodes: [b, ground], drive: t}
)"));
  EXPECT_FALSE(r.model);
  EXPECT_EQ(r.errors.size(), 10u) << all_errors(r);
  EXPECT_TRUE(has_error(r, 12, {"'type' in joint 'j1' is 'hinge'"}));
  EXPECT_TRUE(has_error(r, 13, {"names the unknown node 'zz'"}));
  EXPECT_TRUE(has_error(r, 13, {"missing required key 'axis' in joint 'j2'"}));
  EXPECT_TRUE(has_error(r, 14, {"the axes of joint 'j3' are not orthogonal (0 degrees apart"}));
  EXPECT_TRUE(has_error(r, 15, {"joint 'j1' joins node 'c' to itself"}));
  EXPECT_TRUE(has_error(r, 15, {"duplicate joint id 'j1'"}));
  EXPECT_TRUE(has_error(r, 16, {"'drive' in joint 'j5' drives the rotation", "line 10"}));
  EXPECT_TRUE(has_error(r, 17, {"'axis' in joint 'j6' has zero length"}));
  EXPECT_TRUE(has_error(r, 17, {"'stiffness' in the spring of joint 'j6' is -1"}));
  EXPECT_TRUE(has_error(r, 18, {"key 'drive' in joint 'j7' belongs to a revolute or prismatic"}));
  for (std::size_t i = 1; i < r.errors.size(); ++i) {  // sorted by position
    EXPECT_LE(r.errors[i - 1].line, r.errors[i].line);
  }
}

/// Joints of a static model without supports: one to ground holds it, others do not.
TEST(JointErrors, StaticModelWithoutSupportsOrAJointToGround) {
  const ReadResult r =
      read(model("joints:\n  - {id: j, type: rigid, nodes: [a, b]}\n", "{type: static}"));
  EXPECT_TRUE(only_error(r, 1,
                         {"a static analysis without supports: a free structure has no static "
                          "solution; expected a 'supports' list with at least one entry, or a "
                          "joint to ground"}));
}

// --- flexdyn check ---

class CheckJoints : public testing::CheckCommand {};

/// A pendulum: one rigid body (mass and inertia) on a revolute joint to ground, 6 - 5 = 1 dof.
TEST_F(CheckJoints, PendulumHasOneDof) {
  const testing::Outcome o = testing::check("pendulum", R"(analysis: {type: dynamic, t_end: 1}
gravity: [0, -9.81, 0]
nodes:
  - {id: bob, position: [1, 0, 0], mass: 2, inertia: [0.1, 0.1, 0.1]}
joints:
  - {id: pivot, type: revolute, nodes: [bob, ground], axis: [0, 0, 1], at: [0, 0, 0]}
)");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_NE(o.out.find("nodes: 1\nelements: 0\njoints: 1\ndofs: 1\nmass: 2\n"), std::string::npos)
      << o.out;
}

/// A driven joint holds one more equation; a model without joints prints joints: 0.
TEST_F(CheckJoints, DrivesCountAndModelsWithoutJointsPrintZero) {
  const testing::Outcome driven = testing::check("driven", model(R"(joints:
  - {id: pivot, type: revolute, nodes: [a, ground], axis: [0, 0, 1], drive: "t"}
  - {id: link, type: spherical, nodes: [a, b]}
)"));
  ASSERT_EQ(driven.exit_code, 0) << driven.err;
  // 3 nodes, 18 components, less 6 (driven revolute) and 3 (spherical)
  EXPECT_TRUE(testing::has_lines(driven.out, {"nodes: 3", "elements: 1", "joints: 2", "dofs: 9"}));
  const testing::Outcome none = testing::check("no_joints", model(""));
  ASSERT_EQ(none.exit_code, 0) << none.err;
  EXPECT_NE(none.out.find("elements: 1\njoints: 0\ndofs: 18\n"), std::string::npos) << none.out;
}

TEST_F(CheckJoints, BadJointExitsTwoWithFileLineAndColumn) {
  const testing::Outcome o =
      testing::check("bad_joint", joint("{id: j, type: revolute, nodes: [a, b], axis: [0, 0]}"));
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("bad_joint.yaml:10:50: 'axis' in joint 'j' is a list of 2 entries; "
                       "expected a list of 3 numbers"),
            std::string::npos)
      << o.err;
  EXPECT_TRUE(o.out.empty()) << o.out;
}

}  // namespace
}  // namespace flexdyn::io
