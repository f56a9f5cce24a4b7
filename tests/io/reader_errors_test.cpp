// Every validation error of the reader: the message names the key or value and what was
// expected, at the line of the offending key or value.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "flexdyn/io/model_reader.hpp"
#include "io/reader_test_helpers.hpp"

namespace flexdyn::io {
namespace {

using testing::all_errors;
using testing::has_error;
using testing::kBase;
using testing::only_error;
using testing::read;

using Case = testing::ErrorCase;

/// kBase (8 lines) with `text` from line 9.
std::string base(const std::string& text) {
  return std::string(kBase) + text;
}
/// The dynamic base with `text` from line 9.
std::string dyn(const std::string& text) {
  return testing::dynamic_base() + text;
}
/// An analysis line (line 1) before the nodes and supports of kBase.
std::string analysis(const std::string& line) {
  const std::string b = kBase;
  return "analysis: " + line + "\n" + b.substr(b.find('\n') + 1);
}
/// One section entry at line 3.
std::string section(const std::string& entry) {
  return "analysis: {type: static}\nsections:\n  - " + entry +
         "\nnodes:\n  - {id: a, position: [0, 0, 0]}\nsupports:\n  - {node: a, fix: all}\n";
}
/// One node entry at line 3 (before a clamped node z).
std::string node(const std::string& entry) {
  return "analysis: {type: static}\nnodes:\n  - " + entry +
         "\n  - {id: z, position: [9, 9, 9]}\nsupports:\n  - {node: z, fix: all}\n";
}

class SingleError : public ::testing::TestWithParam<Case> {};

TEST_P(SingleError, ReportedWithKeyAndLine) {
  const Case& c = GetParam();
  EXPECT_TRUE(only_error(read(c.yaml), c.line, c.fragments)) << c.name;
}

TEST_P(SingleError, SameThroughADocumentWithAnOverride) {
  EXPECT_TRUE(testing::same_through_document(GetParam().yaml)) << GetParam().name;
}

const Case kAnalysisCases[] = {
    {"StepsZero",
     analysis("{type: static, steps: 0}"),
     1,
     {"'steps' in static analysis is 0; expected an integer >= 1"}},
    {"StepsNotInteger",
     analysis("{type: static, steps: 2.5}"),
     1,
     {"'steps' in static analysis is '2.5'; expected an integer >= 1"}},
    {"ToleranceZero",
     analysis("{type: static, tolerance: 0}"),
     1,
     {"'tolerance' in static analysis is 0; expected a number > 0"}},
    {"ToleranceText",
     analysis("{type: static, tolerance: abc}"),
     1,
     {"'tolerance' in static analysis is 'abc'; expected a number > 0"}},
    {"MaxIterationsZero",
     analysis("{type: static, max_iterations: 0}"),
     1,
     {"'max_iterations' in static analysis is 0; expected an integer >= 1"}},
    {"SolverTypo",
     analysis("{type: static, solver: newtn}"),
     1,
     {"'solver' in static analysis is 'newtn'; expected newton or levenberg-marquardt (did you "
      "mean 'newton'?)"}},
    {"TEndInStatic",
     analysis("{type: static, t_end: 2}"),
     1,
     {"key 't_end' belongs to a dynamic analysis, not a static one; expected one of type, "
      "steps, solver, tolerance, max_iterations"}},
    {"StepsInDynamic",
     analysis("{type: dynamic, t_end: 1, steps: 3}"),
     1,
     {"key 'steps' belongs to a static, modal or buckling analysis, not a dynamic one"}},
    {"TEndNegative",
     analysis("{type: dynamic, t_end: -1}"),
     1,
     {"'t_end' in dynamic analysis is -1; expected a number > 0"}},
    {"TEndMissing",
     analysis("{type: dynamic}"),
     1,
     {"missing required key 't_end' in dynamic analysis"}},
    {"RtolZero",
     analysis("{type: dynamic, t_end: 1, rtol: 0}"),
     1,
     {"'rtol' in dynamic analysis is 0; expected a number > 0"}},
    {"AtolNegative",
     analysis("{type: dynamic, t_end: 1, atol: -1e-9}"),
     1,
     {"'atol' in dynamic analysis is -1e-9; expected a number > 0"}},
    {"MaxStepZero",
     analysis("{type: dynamic, t_end: 1, max_step: 0}"),
     1,
     {"'max_step' in dynamic analysis is 0; expected a number > 0"}},
    {"IntegratorUnknown",
     analysis("{type: dynamic, t_end: 1, integrator: rk4}"),
     1,
     {"'integrator' in dynamic analysis is 'rk4'; expected verner, esdirk or auto"}},
    {"StepZero",
     analysis("{type: dynamic, t_end: 1, step: 0}"),
     1,
     {"'step' in dynamic analysis is 0; expected a number > 0"}},
    {"StepNegative",
     analysis("{type: dynamic, t_end: 1, step: -1}"),
     1,
     {"'step' in dynamic analysis is -1; expected a number > 0"}},
    {"StepWithMaxStep",
     analysis("{type: dynamic, t_end: 1, integrator: esdirk, step: 0.01, max_step: 0.1}"),
     1,
     {"'max_step' and 'step' exclude each other in dynamic analysis; expected step: a fixed "
      "step, or max_step: a bound on adaptive steps"}},
    {"MaxStepsZero",
     analysis("{type: dynamic, t_end: 1, max_steps: 0}"),
     1,
     {"'max_steps' in dynamic analysis is 0; expected an integer >= 1"}},
    {"MaxStepsNegative",
     analysis("{type: dynamic, t_end: 1, max_steps: -5}"),
     1,
     {"'max_steps' in dynamic analysis is -5; expected an integer >= 1"}},
    {"MaxStepsNotInteger",
     analysis("{type: dynamic, t_end: 1, max_steps: 2.5}"),
     1,
     {"'max_steps' in dynamic analysis is '2.5'; expected an integer >= 1"}},
    {"MaxStepsExponent",
     analysis("{type: dynamic, t_end: 1, max_steps: 1e6}"),
     1,
     {"'max_steps' in dynamic analysis is '1e6'; expected an integer >= 1"}},
    {"MaxStepsText",
     analysis("{type: dynamic, t_end: 1, max_steps: many}"),
     1,
     {"'max_steps' in dynamic analysis is 'many'; expected an integer >= 1"}},
    {"MaxStepsInStatic",
     analysis("{type: static, max_steps: 100}"),
     1,
     {"key 'max_steps' belongs to a dynamic analysis, not a static one; expected one of type, "
      "steps, solver, tolerance, max_iterations"}},
    {"StepInStatic",
     analysis("{type: static, step: 2}"),
     1,
     {"key 'step' belongs to a dynamic analysis, not a static one; expected one of type, steps,"}},
    {"TypeTypo",
     analysis("{type: statc}"),
     1,
     {"'type' in analysis is 'statc'; expected static, dynamic, modal or buckling (did you mean "
      "'static'?)"}},
    {"TypeMissing", analysis("{steps: 2}"), 1, {"missing required key 'type' in analysis"}},
    {"AnalysisNotAMap",
     analysis("static"),
     1,
     {"'analysis' in the top level is 'static'; expected a map"}},
};
INSTANTIATE_TEST_SUITE_P(Analysis, SingleError, ::testing::ValuesIn(kAnalysisCases),
                         [](const auto& info) { return info.param.name; });

const Case kSectionCases[] = {
    {"EAZero",
     section("{id: s, EA: 0, GA2: 1, GA3: 1, GJ: 1, EI2: 1, EI3: 1}"),
     3,
     {"'EA' in section 's' is 0; expected a number > 0"}},
    {"GA2Negative",
     section("{id: s, EA: 1, GA2: -5, GA3: 1, GJ: 1, EI2: 1, EI3: 1}"),
     3,
     {"'GA2' in section 's' is -5; expected a number > 0"}},
    {"RhoANegative",
     section("{id: s, EA: 1, GA2: 1, GA3: 1, GJ: 1, EI2: 1, EI3: 1, rhoA: -1}"),
     3,
     {"'rhoA' in section 's' is -1; expected a number >= 0"}},
    {"RhoI3Negative",
     section("{id: s, EA: 1, GA2: 1, GA3: 1, GJ: 1, EI2: 1, EI3: 1, rhoI3: -0.1}"),
     3,
     {"'rhoI3' in section 's' is -0.1; expected a number >= 0"}},
    {"StiffnessMissing",
     section("{id: s, EA: 1, GA2: 1}"),
     3,
     {"section 's' lacks GA3, GJ, EI2 and EI3; expected all of EA, GA2, GA3, GJ, EI2, EI3"}},
    {"MaterialWithoutShape",
     section("{id: s, material: {E: 1, nu: 0.3}}"),
     3,
     {"section 's' gives a material but no shape"}},
    {"ShapeWithoutMaterial",
     section("{id: s, shape: {circle: {radius: 1}}}"),
     3,
     {"section 's' gives a shape but no material"}},
    {"NuAndG",
     section("{id: s, material: {E: 1, nu: 0.3, G: 1}, shape: {circle: {radius: 1}}}"),
     3,
     {"the material of section 's' gives both nu and G; expected one of them"}},
    {"NeitherNuNorG",
     section("{id: s, material: {E: 1}, shape: {circle: {radius: 1}}}"),
     3,
     {"gives neither nu nor G"}},
    {"NuHalf",
     section("{id: s, material: {E: 1, nu: 0.5}, shape: {circle: {radius: 1}}}"),
     3,
     {"'nu' in the material of section 's' is 0.5; expected a number in (-1, 0.5)"}},
    {"NuMinusOne",
     section("{id: s, material: {E: 1, nu: -1}, shape: {circle: {radius: 1}}}"),
     3,
     {"'nu' in the material of section 's' is -1; expected a number in (-1, 0.5)"}},
    {"EMissing",
     section("{id: s, material: {nu: 0.3}, shape: {circle: {radius: 1}}}"),
     3,
     {"missing required key 'E' in the material of section 's'"}},
    {"ShearFactorZero",
     section("{id: s, material: {E: 1, nu: 0}, shape: {circle: {radius: 1}}, shear_factor: 0}"),
     3,
     {"'shear_factor' in section 's' is 0; expected a number > 0"}},
    {"ShearFactorWithoutShape",
     section("{id: s, EA: 1, GA2: 1, GA3: 1, GJ: 1, EI2: 1, EI3: 1, shear_factor: 0.8}"),
     3,
     {"'shear_factor' in section 's' applies to a section derived from material and shape"}},
    {"RectangleWidthZero",
     section("{id: s, material: {E: 1, nu: 0}, shape: {rectangle: {width: 0, height: 1}}}"),
     3,
     {"'width' in the rectangle of section 's' is 0; expected a number > 0"}},
    {"RectangleHeightNegative",
     section("{id: s, material: {E: 1, nu: 0}, shape: {rectangle: {width: 1, height: -2}}}"),
     3,
     {"'height' in the rectangle of section 's' is -2; expected a number > 0"}},
    {"RectangleHeightMissing",
     section("{id: s, material: {E: 1, nu: 0}, shape: {rectangle: {width: 1}}}"),
     3,
     {"missing required key 'height' in the rectangle of section 's'"}},
    {"TubeInnerNotBelowOuter",
     section("{id: s, material: {E: 1, nu: 0}, shape: {tube: {outer_radius: 1, inner_radius: "
             "1}}}"),
     3,
     {"'inner_radius' in the tube of section 's' is 1, not below outer_radius 1; expected 0 <= "
      "inner_radius < outer_radius"}},
    {"TwoShapes",
     section("{id: s, material: {E: 1, nu: 0}, shape: {circle: {radius: 1}, tube: "
             "{outer_radius: 2, inner_radius: 1}}}"),
     3,
     {"the shape of section 's' gives circle and tube; expected exactly one of circle, "
      "rectangle, tube"}},
    {"CircleRadiusText",
     section("{id: s, material: {E: 1, nu: 0}, shape: {circle: {radius: big}}}"),
     3,
     {"'radius' in the circle of section 's' is 'big'; expected a number > 0"}},
    {"SectionIdMissing",
     section("{EA: 1, GA2: 1, GA3: 1, GJ: 1, EI2: 1, EI3: 1}"),
     3,
     {"missing required key 'id' in section #1"}},
};
INSTANTIATE_TEST_SUITE_P(Section, SingleError, ::testing::ValuesIn(kSectionCases),
                         [](const auto& info) { return info.param.name; });

const Case kNodeCases[] = {
    {"MassNegative",
     node("{id: a, position: [0, 0, 0], mass: -1}"),
     3,
     {"'mass' in node 'a' is -1; expected a number >= 0"}},
    {"InertiaNegative",
     node("{id: a, position: [0, 0, 0], inertia: [1, -2, 1]}"),
     3,
     {"entry 2 of 'inertia' in node 'a' is -2; expected a number >= 0"}},
    {"PositionMissing", node("{id: a}"), 3, {"missing required key 'position' in node 'a'"}},
    {"PositionTooShort",
     node("{id: a, position: [0, 0]}"),
     3,
     {"'position' in node 'a' is a list of 2 entries; expected a list of 3 numbers"}},
    {"PositionNotNumeric",
     node("{id: a, position: [0, zero, 0]}"),
     3,
     {"entry 2 of 'position' in node 'a' is 'zero'; expected a number"}},
    {"PositionInfinite",
     node("{id: a, position: [0, 0, .inf]}"),
     3,
     {"entry 3 of 'position' in node 'a' is '.inf'; expected a finite number"}},
    {"PositionNan", node("{id: a, position: [.nan, 0, 0]}"), 3, {"expected a finite number"}},
    {"PositionOverflow", node("{id: a, position: [1e999, 0, 0]}"), 3, {"expected a finite number"}},
    {"VelocityInStatic",
     node("{id: a, position: [0, 0, 0], velocity: [1, 0, 0]}"),
     3,
     {"'velocity' in node 'a' is an initial condition of a dynamic analysis"}},
    {"AngularVelocityInStatic",
     node("{id: a, position: [0, 0, 0], angular_velocity: [1, 0, 0]}"),
     3,
     {"'angular_velocity' in node 'a' is an initial condition of a dynamic analysis"}},
    {"MatrixNotOrthonormal",
     node("{id: a, position: [0, 0, 0], orientation: {matrix: [[1, 0, 0], [0, 1, 0.001], [0, 0, "
          "1]]}}"),
     3,
     {"'matrix' in the orientation of node 'a' is not orthonormal", "within 1e-9"}},
    {"MatrixLeftHanded",
     node("{id: a, position: [0, 0, 0], orientation: {matrix: [[1, 0, 0], [0, 1, 0], [0, 0, "
          "-1]]}}"),
     3,
     {"'matrix' in the orientation of node 'a' is left-handed"}},
    {"MatrixRowTooShort",
     node("{id: a, position: [0, 0, 0], orientation: {matrix: [[1, 0], [0, 1, 0], [0, 0, 1]]}}"),
     3,
     {"row 1 of 'matrix' in the orientation of node 'a' is a list of 2 entries; expected a list "
      "of 3 numbers"}},
    {"OrientationAxisZero",
     node("{id: a, position: [0, 0, 0], orientation: {axis: [0, 0, 0], angle_deg: 30}}"),
     3,
     {"'axis' in the orientation of node 'a' has zero length"}},
    {"OrientationBothAngles",
     node("{id: a, position: [0, 0, 0], orientation: {axis: [0, 0, 1], angle_deg: 30, angle: "
          "0.5}}"),
     3,
     {"the orientation of node 'a' gives both angle_deg and angle"}},
    {"OrientationNoAngle",
     node("{id: a, position: [0, 0, 0], orientation: {axis: [0, 0, 1]}}"),
     3,
     {"the orientation of node 'a' gives no angle"}},
    {"OrientationMatrixAndAxis",
     node("{id: a, position: [0, 0, 0], orientation: {axis: [0, 0, 1], matrix: [[1, 0, 0], [0, "
          "1, 0], [0, 0, 1]]}}"),
     3,
     {"gives both a matrix and an axis or angle"}},
    {"OrientationUnknownKey",
     node("{id: a, position: [0, 0, 0], orientation: {axis: [0, 0, 1], angle: 1, angel: 1}}"),
     3,
     {"unknown key 'angel' in the orientation of node 'a'", "(did you mean 'angle'?)"}},
    {"IdNotScalar",
     node("{id: [1], position: [0, 0, 0]}"),
     3,
     {"'id' in node #1 is a list of 1 entry; expected a string or integer id"}},
    {"DuplicateId",
     node("{id: z, position: [0, 0, 0]}"),
     4,
     {"duplicate node id 'z'; expected unique node ids (first defined at line 3)"}},
    {"IntegerAndStringIdsCollide",
     node("{id: 9, position: [0, 0, 0]}\n  - {id: \"9\", position: "
          "[1, 0, 0]}"),
     4,
     {"duplicate node id '9'"}},
};
INSTANTIATE_TEST_SUITE_P(Node, SingleError, ::testing::ValuesIn(kNodeCases),
                         [](const auto& info) { return info.param.name; });

const Case kElementCases[] = {
    {"BeamUnknownNode",
     base("beams:\n  - {id: b1, nodes: [a, bb], section: s}\n"),
     10,
     {"entry 2 of 'nodes' in beam 'b1' names the unknown node 'bb'; expected an existing node "
      "id (did you mean 'b'?)"}},
    {"BeamUnknownSection",
     base("beams:\n  - {id: b1, nodes: [a, b], section: ss}\n"),
     10,
     {"'section' in beam 'b1' names the unknown section 'ss'", "(did you mean 's'?)"}},
    {"BeamToItself",
     base("beams:\n  - {id: b1, nodes: [a, a], section: s}\n"),
     10,
     {"beam 'b1' has zero length: it joins node 'a' to itself"}},
    {"BeamThreeNodes",
     base("beams:\n  - {id: b1, nodes: [a, b, a], section: s}\n"),
     10,
     {"'nodes' in beam 'b1' is a list of 3 entries; expected a list of 2 node ids"}},
    {"BeamE2Parallel",
     base("beams:\n  - {id: b1, nodes: [a, b], section: s, e2: [2, 0, 0]}\n"),
     10,
     {"'e2' in beam 'b1' is parallel to the beam axis"}},
    {"BeamE2Zero",
     base("beams:\n  - {id: b1, nodes: [a, b], section: s, e2: [0, 0, 0]}\n"),
     10,
     {"'e2' in beam 'b1' has zero length; expected a direction"}},
    {"BeamDuplicateId",
     base("beams:\n  - {id: b1, nodes: [a, b], section: s}\n  - {id: b1, nodes: [b, a], "
          "section: s}\n"),
     11,
     {"duplicate element id 'b1'", "first defined at line 10"}},
    {"BeamIdClashesWithMemberElement",
     base("members:\n  - {id: m, section: s, from: a, to: b, elements: 2}\nbeams:\n  - {id: "
          "\"m:2\", nodes: [a, b], section: s}\n"),
     12,
     {"duplicate element id 'm:2'", "generated by member 'm' at line 10"}},
    {"MemberE2Parallel",
     base("members:\n  - {id: m, section: s, from: a, to: b, elements: 3, e2: [1, 0, 0]}\n"),
     10,
     {"'e2' in member 'm' is parallel to the axis of element 'm:1'"}},
    {"MemberToItself",
     base("members:\n  - {id: m, section: s, from: a, to: a}\n"),
     10,
     {"member 'm' has zero length: it joins node 'a' to itself"}},
    {"MemberUnknownFrom",
     base("members:\n  - {id: m, section: s, from: aa, to: b}\n"),
     10,
     {"'from' in member 'm' names the unknown node 'aa'", "(did you mean 'a'?)"}},
    {"MemberElementsZero",
     base("members:\n  - {id: m, section: s, from: a, to: b, elements: 0}\n"),
     10,
     {"'elements' in member 'm' is 0; expected an integer >= 1"}},
    {"MemberElementsFraction",
     base("members:\n  - {id: m, section: s, from: a, to: b, elements: 2.5}\n"),
     10,
     {"'elements' in member 'm' is '2.5'; expected an integer >= 1"}},
    {"MemberTooManyElements",
     base("members:\n  - {id: m, section: s, from: a, to: b, elements: 2000000}\n"),
     10,
     {"'elements' in member 'm' is 2000000, which makes the model exceed 1000000 elements"}},
    {"MemberDuplicateId",
     base("members:\n  - {id: m, section: s, from: a, to: b}\n  - {id: m, section: s, from: b, "
          "to: a}\n"),
     11,
     {"duplicate member id 'm'", "first defined at line 10"}},
    {"ArcRadiiDiffer",
     base("members:\n  - {id: m, section: s, from: a, to: b, arc: {center: [0.2, 1, 0]}}\n"),
     10,
     {"the arc of member 'm' has end radii 1.0198 and 1.28", "expected equal radii"}},
    {"ArcCollinear",
     base("members:\n  - {id: m, section: s, from: a, to: b, arc: {center: [0.5, 0, 0]}}\n"),
     10,
     {"the arc of member 'm' has from, to and center on one line, so its plane is undefined"}},
    {"ArcCenterOnNode",
     base("members:\n  - {id: m, section: s, from: a, to: b, arc: {center: [0, 0, 0]}}\n"),
     10,
     {"the arc of member 'm' has its center on an end node"}},
    {"ArcWithoutCenter",
     base("members:\n  - {id: m, section: s, from: a, to: b, arc: {}}\n"),
     10,
     {"missing required key 'center' in the arc of member 'm'"}},
    {"ArcUnknownKey",
     base("members:\n  - {id: m, section: s, from: a, to: b, arc: {center: [0.5, 1, 0], centre: "
          "[0.5, 1, 0]}}\n"),
     10,
     {"unknown key 'centre' in the arc of member 'm'", "(did you mean 'center'?)"}},
};
INSTANTIATE_TEST_SUITE_P(Element, SingleError, ::testing::ValuesIn(kElementCases),
                         [](const auto& info) { return info.param.name; });

const Case kConditionCases[] = {
    {"StaticPrescribed",
     base("prescribed:\n  - {node: b, displacement: {ux: 1}}\n"),
     9,
     {"prescribed motion needs a dynamic analysis"}},
    {"SupportedAndPrescribed",
     dyn("prescribed:\n  - {node: a, displacement: {ux: 1}}\n"),
     10,
     {"component ux of node 'a' is both supported (line 8) and prescribed"}},
    {"RotationSupportedAndPrescribed",
     dyn("  - {node: b, fix: [rz]}\nprescribed:\n  - {node: b, rotation: {axis: [0, 0, 1], "
         "angle: t}}\n"),
     11,
     {"component rz of node 'b' is both supported (line 9) and prescribed"}},
    {"TwoSupports",
     base("  - {node: a, fix: [ux]}\n"),
     9,
     {"node 'a' already has a support at line 8"}},
    {"UnknownComponent",
     base("  - {node: b, fix: [ux, uw]}\n"),
     9,
     {"component 'uw' in 'fix' in support of node 'b' is unknown; expected one of ux, uy, uz, "
      "rx, ry, rz (did you mean 'ux'?)"}},
    {"FixTypo",
     base("  - {node: b, fix: al}\n"),
     9,
     {"'fix' in support of node 'b' is 'al'; expected all, translations, rotations or a list of "
      "ux uy uz rx ry rz (did you mean 'all'?)"}},
    {"FixEmptyList",
     base("  - {node: b, fix: []}\n"),
     9,
     {"'fix' in support of node 'b' is a list of 0 entries"}},
    {"ComponentTwice",
     base("  - {node: b, fix: [ux, ux]}\n"),
     9,
     {"component 'ux' in 'fix' in support of node 'b' is listed twice"}},
    {"SupportWithoutFix",
     base("  - {node: b}\n"),
     9,
     {"missing required key 'fix' in support of node 'b'"}},
    {"SupportUnknownNode",
     base("  - {node: c, fix: all}\n"),
     9,
     {"'node' in support of node 'c' names the unknown node 'c'"}},
    {"PrescribedNeither",
     dyn("prescribed:\n  - {node: b}\n"),
     10,
     {"prescribed motion of node 'b' gives neither rotation nor displacement"}},
    {"PrescribedAxisZero",
     dyn("prescribed:\n  - {node: b, rotation: {axis: [0, 0, 0], angle: t}}\n"),
     10,
     {"'axis' in the rotation of prescribed motion of node 'b' has zero length"}},
    {"PrescribedAngleMissing",
     dyn("prescribed:\n  - {node: b, rotation: {axis: [0, 0, 1]}}\n"),
     10,
     {"missing required key 'angle' in the rotation of prescribed motion of node 'b'"}},
    {"PrescribedDisplacementEmpty",
     dyn("prescribed:\n  - {node: b, displacement: {}}\n"),
     10,
     {"the displacement of prescribed motion of node 'b' gives no component"}},
    {"PrescribedDisplacementUnknown",
     dyn("prescribed:\n  - {node: b, displacement: {ux: t, uw: t}}\n"),
     10,
     {"unknown key 'uw' in the displacement of prescribed motion of node 'b'",
      "(did you mean 'ux'?)"}},
    {"PrescribedTwice",
     dyn("prescribed:\n  - {node: b, displacement: {ux: t}}\n  - {node: b, displacement: {uy: "
         "t}}\n"),
     11,
     {"node 'b' already has prescribed motion at line 10"}},
    {"ExpressionUnknownVariable",
     dyn("loads:\n  - {node: b, force: [1, 0, 0], scale: sin(x)}\n"),
     10,
     {"'scale' in load of node 'b' is 'sin(x)', not a valid expression (Unexpected token \"x\"",
      "expected an expression in t"}},
    {"ExpressionSyntax",
     dyn("prescribed:\n  - node: b\n    rotation: {axis: [0, 0, 1], angle: \"2*(t+\"}\n"),
     11,
     {"'angle' in the rotation of prescribed motion of node 'b' is '2*(t+', not a valid "
      "expression"}},
    {"ExpressionEmpty",
     dyn("prescribed:\n  - {node: b, displacement: {uy: \"\"}}\n"),
     10,
     {"'uy' in the displacement of prescribed motion of node 'b' is '', not a valid expression "
      "(empty expression)"}},
    {"ExpressionNotScalar",
     dyn("loads:\n  - {node: b, scale: [1]}\n"),
     10,
     {"'scale' in load of node 'b' is a list of 1 entry; expected an expression in t"}},
    {"ScaleInStaticMustStillParse",
     base("loads:\n  - {node: b, force: [1, 0, 0], scale: \"2*\"}\n"),
     10,
     {"'scale' in load of node 'b' is '2*', not a valid expression"}},
    {"LoadFrameTypo",
     base("loads:\n  - {node: b, force: [1, 0, 0], frame: nod}\n"),
     10,
     {"'frame' in load of node 'b' is 'nod'; expected global or node (did you mean 'node'?)"}},
    {"LoadForceLength",
     base("loads:\n  - {node: b, force: [1, 0]}\n"),
     10,
     {"'force' in load of node 'b' is a list of 2 entries; expected a list of 3 numbers"}},
    {"LoadUnknownNode",
     base("loads:\n  - {node: bb, force: [1, 0, 0]}\n"),
     10,
     {"'node' in load of node 'bb' names the unknown node 'bb'", "(did you mean 'b'?)"}},
    {"LoadMomentNotList",
     base("loads:\n  - {node: b, moment: 5}\n"),
     10,
     {"'moment' in load of node 'b' is '5'; expected a list of 3 numbers"}},
};
INSTANTIATE_TEST_SUITE_P(Condition, SingleError, ::testing::ValuesIn(kConditionCases),
                         [](const auto& info) { return info.param.name; });

const Case kTopCases[] = {
    {"UnknownTopKey",
     base("node: 1\n"),
     9,
     {"unknown key 'node' in the top level; expected one of title, analysis, rotations, "
      "formulation, gravity, sections, nodes, members, beams, supports, prescribed, loads, "
      "joints, output (did you mean 'nodes'?)"}},
    {"GravityEntryText",
     base("gravity: [0, x, 0]\n"),
     9,
     {"entry 2 of 'gravity' in the top level is 'x'; expected a number"}},
    {"GravityInfinite", base("gravity: [0, 0, -.inf]\n"), 9, {"expected a finite number"}},
    {"GravityTooLong",
     base("gravity: [0, 0, 0, 1]\n"),
     9,
     {"'gravity' in the top level is a list of 4 entries; expected a list of 3 numbers"}},
    {"RotationsUnknownValue",
     base("rotations: {parameters: quaternion}\n"),
     9,
     {"'parameters' in rotations is 'quaternion'; expected rodrigues, euler or switching"}},
    {"FormulationTypo",
     base("formulation: {kinematics: relativ}\n"),
     9,
     {"'kinematics' in formulation is 'relativ'; expected relative or paper (did you mean "
      "'relative'?)"}},
    {"FormulationUnknownKey",
     base("formulation: {inertial: paper}\n"),
     9,
     {"unknown key 'inertial' in formulation", "(did you mean 'inertia'?)"}},
    {"TitleList",
     base("title: [a]\n"),
     9,
     {"'title' in the top level is a list of 1 entry; expected text"}},
    {"EntryNotMap",
     base("loads:\n  - 5\n"),
     10,
     {"entry 1 of 'loads' is '5'; expected a map (a load)"}},
    {"LoadsNotList",
     base("loads: {node: b}\n"),
     9,
     {"'loads' in the top level is a map; expected a list"}},
    {"DuplicateKey",
     base("output: {vtk: true, vtk: false}\n"),
     9,
     {"duplicate key 'vtk' in output; expected each key once (first at line 9)"}},
    {"OutputDirEmpty", base("output: {dir: ''}\n"), 9, {"'dir' in output is empty"}},
    {"OutputVtkNotBool",
     base("output: {vtk: maybe}\n"),
     9,
     {"'vtk' in output is 'maybe'; expected true or false"}},
    {"OutputEveryInStaticMustBePositive",
     base("output: {every: -1}\n"),
     9,
     {"'every' in output is -1; expected a number > 0"}},
    {"OutputEveryZero",
     dyn("output: {every: 0}\n"),
     9,
     {"'every' in output is 0; expected a number > 0"}},
    {"OutputUnknownNode",
     base("output: {nodes: [a, bb]}\n"),
     9,
     {"entry 2 of 'nodes' in output names the unknown node 'bb'", "(did you mean 'b'?)"}},
    {"OutputRepeatedNode",
     base("output: {nodes: [a, a]}\n"),
     9,
     {"entry 2 of 'nodes' in output repeats 'a'"}},
    {"OutputNodesWord",
     base("output: {nodes: al}\n"),
     9,
     {"'nodes' in output is 'al'; expected all or a list of node ids (did you mean 'all'?)"}},
    {"OutputUnknownElement",
     base("beams:\n  - {id: beam1, nodes: [a, b], section: s}\noutput: {elements: [beam2]}\n"),
     11,
     {"unknown element 'beam2'", "(did you mean 'beam1'?)"}},
    {"OutputElementsWord",
     base("output: {elements: non}\n"),
     9,
     {"expected all, none or a list of element ids (did you mean 'none'?)"}},
    {"StaticWithoutSupports",
     "analysis: {type: static}\nnodes:\n  - {id: a, position: [0, 0, 0]}\n",
     1,
     {"a static analysis without supports: a free structure has no static solution"}},
    {"StaticWithEmptySupports",
     "analysis: {type: static}\nnodes:\n  - {id: a, position: [0, 0, 0]}\nsupports: []\n",
     4,
     {"a static analysis without supports"}},
    {"NodesMissing",
     "analysis: {type: dynamic, t_end: 1}\n",
     1,
     {"missing required key 'nodes' in the top level"}},
    {"AnalysisMissing",
     "nodes:\n  - {id: a, position: [0, 0, 0]}\n",
     1,
     {"missing required key 'analysis' in the top level"}},
    {"NodesNull",
     "analysis: {type: dynamic, t_end: 1}\nnodes:\n",
     2,
     {"'nodes' in the top level has no value; expected a list"}},
    {"PositionNull",
     "analysis: {type: dynamic, t_end: 1}\nnodes:\n  - id: a\n    position:\n",
     4,
     {"'position' in node 'a' is empty; expected a list of 3 numbers"}},
    {"MembersWithoutSections",
     "analysis: {type: dynamic, t_end: 1}\nnodes:\n  - {id: a, position: [0, 0, 0]}\n  - {id: "
     "b, position: [1, 0, 0]}\nmembers:\n  - {id: m, section: s, from: a, to: b}\n",
     5,
     {"'members' needs sections but the model has none"}},
    {"BeamCoincidentNodes",
     "analysis: {type: dynamic, t_end: 1}\nsections:\n  - {id: s, EA: 1, GA2: 1, GA3: 1, GJ: 1, "
     "EI2: 1, EI3: 1}\nnodes:\n  - {id: a, position: [1, 2, 3]}\n  - {id: b, position: [1, 2, "
     "3]}\nbeams:\n  - {id: b1, nodes: [a, b], section: s}\n",
     8,
     {"beam 'b1' has zero length: nodes 'a' and 'b' coincide"}},
    {"MemberCoincidentNodes",
     "analysis: {type: dynamic, t_end: 1}\nsections:\n  - {id: s, EA: 1, GA2: 1, GA3: 1, GJ: 1, "
     "EI2: 1, EI3: 1}\nnodes:\n  - {id: a, position: [1, 2, 3]}\n  - {id: b, position: [1, 2, "
     "3]}\nmembers:\n  - {id: m, section: s, from: a, to: b, elements: 4}\n",
     8,
     {"member 'm' has zero length: nodes 'a' and 'b' coincide"}},
    {"GeneratedNodeClash",
     "analysis: {type: dynamic, t_end: 1}\nsections:\n  - {id: s, EA: 1, GA2: 1, GA3: 1, GJ: 1, "
     "EI2: 1, EI3: 1}\nnodes:\n  - {id: a, position: [0, 0, 0]}\n  - {id: b, position: [3, 0, "
     "0]}\n  - {id: m/2, position: [5, 5, 5]}\nmembers:\n  - {id: m, section: s, from: a, to: "
     "b, elements: 3}\n",
     9,
     {"interior node 'm/2' of member 'm' clashes with node 'm/2' (line 7)"}},
};
INSTANTIATE_TEST_SUITE_P(TopLevel, SingleError, ::testing::ValuesIn(kTopCases),
                         [](const auto& info) { return info.param.name; });

TEST(ReaderErrors, UnknownKeyWithSuggestionExactMessageAndColumn) {
  const ReadResult r = read(R"(analysis: {type: static}
sections:
  - id: square
    EA: 1
    GA2: 1
    GA3: 1
    GJ: 1
    EI2: 1
    EI4: 1
nodes:
  - {id: a, position: [0, 0, 0]}
supports:
  - {node: a, fix: all}
)");
  ASSERT_EQ(r.errors.size(), 2u) << all_errors(r);
  // Sorted by line: the missing EI3 (at the section, line 3) before the unknown EI4 (line 9).
  EXPECT_EQ(format_diagnostic(r.errors[0]),
            "test.yaml:3:5: section 'square' lacks EI3; expected all of EA, GA2, GA3, GJ, EI2, "
            "EI3, or a material and a shape to derive them from");
  EXPECT_EQ(format_diagnostic(r.errors[1]),
            "test.yaml:9:5: unknown key 'EI4' in section 'square'; expected one of id, EA, GA2, "
            "GA3, GJ, EI2, EI3, rhoA, rhoJ, rhoI2, rhoI3, material, shape, shear_factor (did "
            "you mean 'EI3'?)");
}

TEST(ReaderErrors, ValueErrorPointsAtTheValueColumn) {
  const ReadResult r = read(analysis("{type: static, steps: 0}"));
  ASSERT_EQ(r.errors.size(), 1u) << all_errors(r);
  EXPECT_EQ(r.errors[0].line, 1);
  EXPECT_EQ(r.errors[0].column, 33);  // the 0 after "analysis: {type: static, steps: "
}

/// The only error is at `line`:`column`.
::testing::AssertionResult one_error_at(const ReadResult& r, int line, int column) {
  if (r.errors.size() != 1) {
    return ::testing::AssertionFailure() << r.errors.size() << " errors, expected 1:\n"
                                         << all_errors(r);
  }
  if (r.errors[0].line != line || r.errors[0].column != column) {
    return ::testing::AssertionFailure()
           << "expected the error at " << line << ":" << column << ":\n"
           << all_errors(r);
  }
  return ::testing::AssertionSuccess();
}

TEST(ReaderErrors, FixedStepErrorsPointAtTheValueAndTheKey) {
  // a bad step: at its value, the 0 after "analysis: {type: dynamic, t_end: 1, step: "
  for (const char* value : {"0", "-1"}) {
    EXPECT_TRUE(one_error_at(
        read(analysis(std::string("{type: dynamic, t_end: 1, step: ") + value + "}")), 1, 43))
        << value;
  }
  // step with max_step: at the key max_step, whichever comes first
  const ReadResult after = read(analysis("{type: dynamic, t_end: 1, step: 0.01, max_step: 0.1}"));
  ASSERT_EQ(after.errors.size(), 1u) << all_errors(after);
  EXPECT_EQ(format_diagnostic(after.errors[0]),
            "test.yaml:1:49: 'max_step' and 'step' exclude each other in dynamic analysis; "
            "expected step: a fixed step, or max_step: a bound on adaptive steps");
  // the key after "analysis: {type: dynamic, t_end: 1, "
  EXPECT_TRUE(
      one_error_at(read(analysis("{type: dynamic, t_end: 1, max_step: 0.1, step: 0.01}")), 1, 37));
}

TEST(ReaderErrors, MaxStepsErrorsPointAtTheValueOrTheKey) {
  // a bad value: at the value after "analysis: {type: dynamic, t_end: 1, max_steps: "
  for (const char* value : {"0", "-5", "2.5", "1e6"}) {
    EXPECT_TRUE(one_error_at(
        read(analysis(std::string("{type: dynamic, t_end: 1, max_steps: ") + value + "}")), 1, 48))
        << value;
  }
  // in a static analysis: at the key after "analysis: {type: static, "
  EXPECT_TRUE(one_error_at(read(analysis("{type: static, max_steps: 100}")), 1, 26));
}

TEST(ReaderErrors, NoSuggestionWhenNothingIsClose) {
  const ReadResult r = read(base("wibble: 1\n"));
  ASSERT_TRUE(only_error(r, 9, {"unknown key 'wibble' in the top level"}));
  EXPECT_EQ(r.errors[0].message.find("did you mean"), std::string::npos);
  EXPECT_EQ(r.errors[0].column, 1);
}

TEST(ReaderErrors, AllErrorsOfAFileAreReported) {
  const ReadResult r = read(R"(analysis:
  type: static
  steps: 0
  tolerance: -1
sections:
  - {id: s, EA: 1, GA2: 1, GA3: 1, GJ: 1, EI2: 1, EI3: 0}
nodes:
  - {id: a, position: [0, 0, 0]}
  - {id: b, position: [1, 0]}
  - {id: a, position: [2, 0, 0]}
beams:
  - {id: b1, nodes: [a, c], section: s}
supports:
  - {node: a, fix: [ux, wz]}
loads:
  - {node: a, force: [0, 0, 1], colour: red}
)");
  EXPECT_FALSE(r.model);
  EXPECT_TRUE(has_error(r, 3, {"'steps' in static analysis is 0"}));
  EXPECT_TRUE(has_error(r, 4, {"'tolerance' in static analysis is -1"}));
  EXPECT_TRUE(has_error(r, 6, {"'EI3' in section 's' is 0"}));
  EXPECT_TRUE(has_error(r, 9, {"'position' in node 'b' is a list of 2 entries"}));
  EXPECT_TRUE(has_error(r, 10, {"duplicate node id 'a'"}));
  EXPECT_TRUE(has_error(r, 12, {"unknown node 'c'"}));
  EXPECT_TRUE(has_error(r, 14, {"component 'wz'"}));
  EXPECT_TRUE(has_error(r, 16, {"unknown key 'colour' in load of node 'a'"}));
  EXPECT_EQ(r.errors.size(), 8u) << all_errors(r);
  for (std::size_t i = 1; i < r.errors.size(); ++i) {
    EXPECT_LE(r.errors[i - 1].line, r.errors[i].line);  // sorted
  }
}

TEST(ReaderErrors, BrokenEntriesDoNotCascade) {
  // Node b has a bad position: the beam that uses it is not checked again (no zero-length or
  // frame error), and the output may still name b and the beam.
  const ReadResult r = read(R"(analysis: {type: dynamic, t_end: 1}
sections:
  - {id: s, EA: 1, GA2: 1, GA3: 1, GJ: 1, EI2: 1, EI3: 1}
nodes:
  - {id: a, position: [0, 0, 0]}
  - {id: b, position: [0, 0, x]}
members:
  - {id: m, section: s, from: a, to: b, elements: 2}
output: {nodes: [b, m/1], elements: ["m:2"]}
)");
  ASSERT_TRUE(only_error(r, 6, {"entry 3 of 'position' in node 'b' is 'x'"}));
}

TEST(ReaderErrors, YamlSyntaxErrorHasItsLine) {
  const ReadResult r = read("analysis: {type: static\nnodes: [\n");
  ASSERT_EQ(r.errors.size(), 1u) << all_errors(r);
  EXPECT_GT(r.errors[0].line, 0);
  EXPECT_NE(r.errors[0].message.find("YAML syntax error"), std::string::npos);
  const ReadResult tab = read("analysis:\n\ttype: static\n");
  ASSERT_EQ(tab.errors.size(), 1u) << all_errors(tab);
  EXPECT_EQ(tab.errors[0].line, 2);
}

TEST(ReaderErrors, TopLevelMustBeAMap) {
  EXPECT_TRUE(only_error(read("- 1\n- 2\n"), 1,
                         {"the top level is a list of 2 entries; expected a map with the keys"}));
  EXPECT_TRUE(only_error(read("hello\n"), 1, {"the top level is 'hello'; expected a map"}));
  const ReadResult empty = read("");
  ASSERT_EQ(empty.errors.size(), 1u);
  EXPECT_EQ(format_diagnostic(empty.errors[0]),
            "test.yaml: the file is empty; expected a map with at least the keys analysis and "
            "nodes");
  EXPECT_TRUE(only_error(read("# only a comment\n"), 0, {"the file is empty"}));
}

TEST(ReaderErrors, OneDocumentPerFile) {
  EXPECT_TRUE(only_error(read(base("---\ntitle: second\n")), 9,
                         {"a second YAML document begins here; expected one model per file"}));
}

TEST(ReaderErrors, StrayCommaIsASyntaxErrorNotAHang) {
  // yaml-cpp 0.7 loops forever in LoadAll on this input (its issue #1040).
  EXPECT_TRUE(only_error(read(","), 1, {"YAML syntax error: unexpected ','"}));
  EXPECT_TRUE(only_error(read("\n\n  ,\nnodes: []\n"), 3, {"YAML syntax error: unexpected ','"}));
}

TEST(ReaderErrors, DerivedStiffnessThatUnderflowsIsAnError) {
  const ReadResult r =
      read(section("{id: s, material: {E: 1, nu: 0}, shape: {circle: {radius: 1e-100}}}"));
  EXPECT_FALSE(r.model);
  EXPECT_TRUE(
      has_error(r, 3, {"the derived EI2 of section 's' is 0", "expected a finite value > 0"}));
}

TEST(ReaderErrors, ShapeOfUnknownKind) {
  const ReadResult r =
      read(section("{id: s, material: {E: 1, nu: 0}, shape: {square: {side: 1}}}"));
  EXPECT_TRUE(has_error(r, 3, {"unknown key 'square' in the shape of section 's'"}));
  EXPECT_TRUE(has_error(r, 3, {"gives no shape; expected exactly one of circle, rectangle, tube"}));
}

TEST(ReaderErrors, UnknownTypeStillReportsKeysOfNoAnalysisType) {
  const ReadResult r = read(analysis("{type: transient, t_end: 1, stpes: 2}"));
  EXPECT_TRUE(has_error(r, 1, {"'type' in analysis is 'transient'"}));
  EXPECT_TRUE(has_error(r, 1, {"unknown key 'stpes' in analysis", "(did you mean 'steps'?)"}));
  EXPECT_EQ(r.errors.size(), 2u) << all_errors(r);  // t_end belongs to an analysis type
}

TEST(ReaderErrors, DeepNestingIsAnErrorNotAStackOverflow) {
  const ReadResult r = read("analysis: " + std::string(100000, '['));
  ASSERT_EQ(r.errors.size(), 1u) << all_errors(r);
  EXPECT_EQ(r.errors[0].line, 1);
  EXPECT_NE(r.errors[0].message.find("YAML nesting too deep"), std::string::npos) << all_errors(r);
}

TEST(ReaderErrors, NeverThrowsOnGarbage) {
  const std::string inputs[] = {"{",
                                "]",
                                "analysis: *unknown_alias",
                                "? [a, b]\n: c\n",
                                "analysis: {type: static}\nnodes: [[[[[[[]]]]]]]\n",
                                "nodes:\n  - {id: a, position: [0, 0, 0], orientation: 5}\n",
                                std::string(5000, '[')};
  for (const std::string& in : inputs) {
    ReadResult r;
    EXPECT_NO_THROW(r = read(in));
    EXPECT_FALSE(r.model);
    EXPECT_FALSE(r.errors.empty()) << in;
  }
}

}  // namespace
}  // namespace flexdyn::io
