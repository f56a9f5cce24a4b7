// The modal and buckling analyses of the model file (MODEL_FORMAT.md, `type: modal` and
// `type: buckling`; docs/model_reader.md): every key with its default and a given value, and
// every error with its message at the line of the offending key or value.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "flexdyn/io/model_reader.hpp"
#include "io/reader_test_helpers.hpp"

namespace flexdyn::io {
namespace {

using model::Vec3;
using testing::all_errors;
using testing::has_error;
using testing::only_error;
using testing::read;
using testing::read_valid;

/// A cantilever of 6 elements (7 nodes, 42 dofs, 36 free once `a` is clamped), line by line:
/// the analysis at line 1, the geometry at lines 2-8, the support at 9-10, the tip load at
/// 11-12; `extra` starts at line 13 (at line 9 without support and load).
std::string cantilever(const std::string& analysis, const std::string& extra = "",
                       bool supports = true, bool loads = true) {
  std::string s = "analysis: " + analysis +
                  "\n"
                  "sections:\n"
                  "  - {id: s, EA: 1, GA2: 1, GA3: 1, GJ: 1, EI2: 1, EI3: 1, rhoA: 2}\n"
                  "nodes:\n"
                  "  - {id: a, position: [0, 0, 0]}\n"
                  "  - {id: b, position: [1, 0, 0]}\n"
                  "members:\n"
                  "  - {id: m, section: s, from: a, to: b, elements: 6}\n";
  if (supports) s += "supports:\n  - {node: a, fix: all}\n";
  if (loads) s += "loads:\n  - {node: b, force: [-1, 0, 0]}\n";
  return s + extra;
}

/// The same without supports and loads (free-free); `extra` from line 9.
std::string free_cantilever(const std::string& analysis, const std::string& extra = "") {
  return cantilever(analysis, extra, false, false);
}

constexpr int kFreeDofs = 36;

// --- keys and defaults ---

TEST(ModalAnalysis, Defaults) {
  const model::Model m = read_valid(cantilever("{type: modal}"));
  const model::Analysis& a = m.analysis;
  EXPECT_EQ(a.type, model::AnalysisType::kModal);
  EXPECT_EQ(a.modes, model::kDefaultModalModes);
  EXPECT_EQ(a.modes, 10);  // MODEL_FORMAT.md
  EXPECT_EQ(a.about, model::LinearizationState::kReference);
  EXPECT_FALSE(a.spin);
  // the static keys, for the static solves, keep their static defaults
  EXPECT_EQ(a.steps, 1);
  EXPECT_EQ(a.solver, model::StaticSolver::kNewton);
  EXPECT_EQ(a.tolerance, 1e-10);
  EXPECT_EQ(a.max_iterations, 100);
  EXPECT_FALSE(m.output.every);  // no time: every stays unset, as in statics
}

TEST(ModalAnalysis, EveryKey) {
  const model::Model m = read_valid(cantilever(R"({type: modal, modes: 12, about: static,
           spin: {axis: [0, 0, 2], center: [1, 2, 3], rates: [0, 50, 100.5]},
           steps: 4, solver: levenberg-marquardt, tolerance: 1.0e-8, max_iterations: 30})"));
  const model::Analysis& a = m.analysis;
  EXPECT_EQ(a.type, model::AnalysisType::kModal);
  EXPECT_EQ(a.modes, 12);
  EXPECT_EQ(a.about, model::LinearizationState::kStatic);
  ASSERT_TRUE(a.spin);
  EXPECT_EQ(a.spin->axis, Vec3::UnitZ());  // normalised
  EXPECT_EQ(a.spin->center, Vec3(1, 2, 3));
  EXPECT_EQ(a.spin->rates, (std::vector<double>{0.0, 50.0, 100.5}));  // in the order given
  EXPECT_EQ(a.steps, 4);
  EXPECT_EQ(a.solver, model::StaticSolver::kLevenbergMarquardt);
  EXPECT_EQ(a.tolerance, 1e-8);
  EXPECT_EQ(a.max_iterations, 30);
}

TEST(ModalAnalysis, SpinAxisIsNormalisedAndCenterDefaultsToTheOrigin) {
  const model::Model m =
      read_valid(cantilever("{type: modal, spin: {axis: [3, 0, -4], rates: [7]}}"));
  ASSERT_TRUE(m.analysis.spin);
  const model::Spin& spin = *m.analysis.spin;
  EXPECT_NEAR((spin.axis - Vec3(0.6, 0, -0.8)).norm(), 0.0, 1e-15);
  EXPECT_EQ(spin.center, Vec3::Zero());
  EXPECT_EQ(spin.rates, std::vector<double>{7.0});
  EXPECT_EQ(m.analysis.about, model::LinearizationState::kReference);
  // entries so large that |axis|^2 overflows still give a unit axis
  const model::Model huge =
      read_valid(cantilever("{type: modal, spin: {axis: [1e200, 0, 1e200], rates: [1]}}"));
  ASSERT_TRUE(huge.analysis.spin);
  EXPECT_NEAR(huge.analysis.spin->axis.norm(), 1.0, 1e-15);
  EXPECT_NEAR(huge.analysis.spin->axis.x(), huge.analysis.spin->axis.z(), 1e-15);
}

TEST(BucklingAnalysis, Defaults) {
  const model::Model m = read_valid(cantilever("{type: buckling}"));
  const model::Analysis& a = m.analysis;
  EXPECT_EQ(a.type, model::AnalysisType::kBuckling);
  EXPECT_EQ(a.modes, model::kDefaultBucklingModes);
  EXPECT_EQ(a.modes, 4);
  EXPECT_EQ(a.buckling_method, model::BucklingMethod::kLinear);
  EXPECT_FALSE(a.spin);
  EXPECT_EQ(a.steps, 1);
  EXPECT_EQ(a.solver, model::StaticSolver::kNewton);
  EXPECT_EQ(a.tolerance, 1e-10);
  EXPECT_EQ(a.max_iterations, 100);
}

TEST(BucklingAnalysis, EveryKey) {
  const model::Model m = read_valid(cantilever(
      "{type: buckling, modes: 2, method: nonlinear, steps: 5, solver: levenberg-marquardt, "
      "tolerance: 1.0e-9, max_iterations: 40}"));
  const model::Analysis& a = m.analysis;
  EXPECT_EQ(a.modes, 2);
  EXPECT_EQ(a.buckling_method, model::BucklingMethod::kNonlinear);
  EXPECT_EQ(a.steps, 5);
  EXPECT_EQ(a.solver, model::StaticSolver::kLevenbergMarquardt);
  EXPECT_EQ(a.tolerance, 1e-9);
  EXPECT_EQ(a.max_iterations, 40);
  const model::Model linear = read_valid(cantilever("{type: buckling, method: linear}"));
  EXPECT_EQ(linear.analysis.buckling_method, model::BucklingMethod::kLinear);
}

TEST(ModalAnalysis, ModesUpToTheFreeDofs) {
  const model::Model all = read_valid(cantilever("{type: modal, modes: 36}"));
  EXPECT_EQ(all.analysis.modes, kFreeDofs);
  EXPECT_EQ(model::summarize(all).dofs, kFreeDofs);
  const model::Model one = read_valid(cantilever("{type: buckling, modes: 1}"));
  EXPECT_EQ(one.analysis.modes, 1);
}

/// A default beyond the model's free dofs is capped to them (an explicit `modes` is not).
TEST(ModalAnalysis, DefaultModesAreCappedToTheFreeDofs) {
  const model::Model body = read_valid(
      "analysis: {type: modal}\nnodes:\n  - {id: c, position: [0, 0, 0], mass: 1, inertia: [1, "
      "1, 1]}\n");
  EXPECT_EQ(body.analysis.modes, 6);  // one free node
  const model::Model hinge = read_valid(
      "analysis: {type: buckling}\nnodes:\n  - {id: c, position: [0, 0, 0]}\nsupports:\n  - "
      "{node: c, fix: [ux, uy, uz]}\nloads:\n  - {node: c, moment: [0, 0, 1]}\n");
  EXPECT_EQ(hinge.analysis.modes, 3);  // 4 by default, 3 rotations free
}

/// Free-free modes: about the reference without spin (or with rates 0 only) needs no supports.
TEST(ModalAnalysis, FreeStructureAboutTheReference) {
  const model::Model m = read_valid(free_cantilever("{type: modal, modes: 40}"));
  EXPECT_TRUE(m.supports.empty());
  EXPECT_EQ(m.analysis.modes, 40);
  EXPECT_EQ(model::summarize(m).dofs, 42);
  const model::Model still =
      read_valid(free_cantilever("{type: modal, spin: {axis: [0, 0, 1], rates: [0, 0]}}"));
  ASSERT_TRUE(still.analysis.spin);
  EXPECT_EQ(still.analysis.spin->rates, (std::vector<double>{0.0, 0.0}));
}

/// As in statics: `output.every` and a load's `scale` are accepted (validated) and unused.
TEST(ModalAnalysis, OutputEveryAndLoadScaleAreAccepted) {
  const model::Model modal = read_valid(
      cantilever("{type: modal, about: static}",
                 "  - {node: b, moment: [0, 0, 1], scale: \"2*t\"}\noutput: {every: 0.5}\n"));
  ASSERT_TRUE(modal.output.every);
  EXPECT_EQ(*modal.output.every, 0.5);
  EXPECT_EQ(modal.loads.size(), 2u);
  const model::Model buckling = read_valid(cantilever("{type: buckling}", "output: {every: 2}\n"));
  EXPECT_EQ(buckling.output.every, 2.0);
}

TEST(ModalAnalysis, GravityAlongTheSpinAxisIsAllowed) {
  const model::Model m = read_valid(cantilever(
      "{type: modal, spin: {axis: [0, 0, 1], rates: [10]}}", "gravity: [0, 0, -9.81]\n"));
  EXPECT_EQ(m.gravity, Vec3(0, 0, -9.81));
  // a deviation of 1e-11 relative, round-off of a written axis, still counts as parallel
  read_valid(cantilever("{type: modal, spin: {axis: [0, 0, 1], rates: [10]}}",
                        "gravity: [1.0e-10, 0, -9.81]\n"));
}

/// Gravity alone loads a buckling analysis when the model has mass.
TEST(BucklingAnalysis, GravityAloneIsALoad) {
  const model::Model m =
      read_valid(cantilever("{type: buckling}", "gravity: [-9.81, 0, 0]\n", true, false));
  EXPECT_TRUE(m.loads.empty());
  EXPECT_GT(model::summarize(m).mass, 0.0);
}

// --- errors: one each, with its line and message ---

using Case = testing::ErrorCase;

class LinearizedAnalysisError : public ::testing::TestWithParam<Case> {};

TEST_P(LinearizedAnalysisError, ReportedWithKeyAndLine) {
  const Case& c = GetParam();
  EXPECT_TRUE(only_error(read(c.yaml), c.line, c.fragments)) << c.name;
}

TEST_P(LinearizedAnalysisError, SameThroughADocumentWithAnOverride) {
  EXPECT_TRUE(testing::same_through_document(GetParam().yaml)) << GetParam().name;
}

const std::string kModalKeys =
    "; expected one of type, modes, about, spin, steps, solver, tolerance, max_iterations";
const std::string kBucklingKeys =
    "; expected one of type, modes, method, steps, solver, tolerance, max_iterations";

const Case kKeyCases[] = {
    {"TEndInModal",
     cantilever("{type: modal, t_end: 2}"),
     1,
     {"key 't_end' belongs to a dynamic analysis, not a modal one" + kModalKeys}},
    {"IntegratorInBuckling",
     cantilever("{type: buckling, integrator: verner}"),
     1,
     {"key 'integrator' belongs to a dynamic analysis, not a buckling one" + kBucklingKeys}},
    {"MaxStepsInModalOnItsOwnLine",
     cantilever("\n  type: modal\n  max_steps: 10"),
     3,
     {"key 'max_steps' belongs to a dynamic analysis, not a modal one"}},
    {"AboutInBuckling",
     cantilever("{type: buckling, about: static}"),
     1,
     {"key 'about' belongs to a modal analysis, not a buckling one" + kBucklingKeys}},
    {"SpinInBuckling",
     cantilever("{type: buckling, spin: {axis: [0, 0, 1], rates: [1]}}"),
     1,
     {"key 'spin' belongs to a modal analysis, not a buckling one"}},
    {"MethodInModal",
     cantilever("{type: modal, method: linear}"),
     1,
     {"key 'method' belongs to a buckling analysis, not a modal one" + kModalKeys}},
    {"ModesInStatic",
     cantilever("{type: static, modes: 3}"),
     1,
     {"key 'modes' belongs to a modal or buckling analysis, not a static one; expected one of "
      "type, steps, solver, tolerance, max_iterations"}},
    {"AboutInDynamic",
     cantilever("{type: dynamic, t_end: 1, about: reference}"),
     1,
     {"key 'about' belongs to a modal analysis, not a dynamic one"}},
    {"SolverInDynamic",
     cantilever("{type: dynamic, t_end: 1, solver: newton}"),
     1,
     {"key 'solver' belongs to a static, modal or buckling analysis, not a dynamic one"}},
    {"UnknownKeyInModal",
     cantilever("{type: modal, mode: 3}"),
     1,
     {"unknown key 'mode' in modal analysis" + kModalKeys + " (did you mean 'modes'?)"}},
    {"UnknownKeyInBuckling",
     cantilever("{type: buckling, methd: linear}"),
     1,
     {"unknown key 'methd' in buckling analysis" + kBucklingKeys + " (did you mean 'method'?)"}},
    {"TypeMissingListsTheFourTypes",
     cantilever("{modes: 3}"),
     1,
     {"missing required key 'type' in analysis; expected type: static, dynamic, modal or "
      "buckling"}},
    {"TypeUnknownListsTheFourTypes",
     cantilever("{type: modl}"),
     1,
     {"'type' in analysis is 'modl'; expected static, dynamic, modal or buckling (did you mean "
      "'modal'?)"}},
};
INSTANTIATE_TEST_SUITE_P(Keys, LinearizedAnalysisError, ::testing::ValuesIn(kKeyCases),
                         [](const auto& info) { return info.param.name; });

const Case kValueCases[] = {
    {"ModesZero",
     cantilever("{type: modal, modes: 0}"),
     1,
     {"'modes' in modal analysis is 0; expected an integer >= 1"}},
    {"ModesFraction",
     cantilever("{type: buckling, modes: 2.5}"),
     1,
     {"'modes' in buckling analysis is '2.5'; expected an integer >= 1"}},
    {"ModesText",
     cantilever("{type: modal, modes: all}"),
     1,
     {"'modes' in modal analysis is 'all'; expected an integer >= 1"}},
    {"AboutTypo",
     cantilever("{type: modal, about: statik}"),
     1,
     {"'about' in modal analysis is 'statik'; expected reference or static (did you mean "
      "'static'?)"}},
    {"MethodTypo",
     cantilever("{type: buckling, method: linaer}"),
     1,
     {"'method' in buckling analysis is 'linaer'; expected linear or nonlinear (did you mean "
      "'linear'?)"}},
    {"StaticKeyOfModalOutOfRange",
     cantilever("{type: modal, about: static, steps: 0}"),
     1,
     {"'steps' in modal analysis is 0; expected an integer >= 1"}},
    {"StaticKeyOfBucklingOutOfRange",
     cantilever("{type: buckling, tolerance: -1}"),
     1,
     {"'tolerance' in buckling analysis is -1; expected a number > 0"}},
    {"ModesMoreThanFreeDofs",
     cantilever("{type: modal, modes: 40}"),
     1,
     {"modes: 40 is more than the model's 36 free dofs (6 per node less the fixed components); "
      "expected modes at most 36"}},
    {"BucklingModesMoreThanFreeDofs",
     cantilever("\n  type: buckling\n  modes: 37"),
     3,
     {"modes: 37 is more than the model's 36 free dofs"}},
    {"NoFreeDofs",
     "analysis: {type: modal}\nnodes:\n  - {id: c, position: [0, 0, 0]}\nsupports:\n  - {node: "
     "c, fix: all}\n",
     1,
     {"a modal analysis of a model without free dofs: the supports fix every component; "
      "expected at least one free component"}},
};
INSTANTIATE_TEST_SUITE_P(Values, LinearizedAnalysisError, ::testing::ValuesIn(kValueCases),
                         [](const auto& info) { return info.param.name; });

/// A modal analysis with `spin` on its own lines (2-4); `spin` is the text after "spin:".
std::string spin(const std::string& text, const std::string& extra = "") {
  return cantilever("\n  type: modal\n  spin: " + text, extra);
}

const Case kSpinCases[] = {
    {"AxisZero",
     spin("{axis: [0, 0, 0], rates: [1]}"),
     3,
     {"'axis' in spin has zero length; expected a nonzero spin axis"}},
    {"AxisMissing", spin("{rates: [1]}"), 3, {"missing required key 'axis' in spin"}},
    {"AxisTooShort",
     spin("{axis: [0, 1], rates: [1]}"),
     3,
     {"'axis' in spin is a list of 2 entries; expected a list of 3 numbers"}},
    {"CenterText",
     spin("{axis: [0, 0, 1], center: [0, x, 0], rates: [1]}"),
     3,
     {"entry 2 of 'center' in spin is 'x'; expected a number"}},
    {"RatesMissing", spin("{axis: [0, 0, 1]}"), 3, {"missing required key 'rates' in spin"}},
    {"RatesEmpty",
     spin("{axis: [0, 0, 1], rates: []}"),
     3,
     {"'rates' in spin is a list of 0 entries; expected a non-empty list of numbers >= 0"}},
    {"RatesNull",
     spin("\n    axis: [0, 0, 1]\n    rates:"),
     5,
     {"'rates' in spin is empty; expected a non-empty list of numbers >= 0"}},
    {"RatesScalar",
     spin("{axis: [0, 0, 1], rates: 50}"),
     3,
     {"'rates' in spin is '50'; expected a non-empty list of numbers >= 0 (rad per time unit)"}},
    {"RateNegative",
     spin("\n    axis: [0, 0, 1]\n    rates: [0, -50, 100]"),
     5,
     {"entry 2 of 'rates' in spin is -50; expected a number >= 0"}},
    {"RateText",
     spin("{axis: [0, 0, 1], rates: [fast]}"),
     3,
     {"entry 1 of 'rates' in spin is 'fast'; expected a number >= 0"}},
    {"RateInfinite",
     spin("{axis: [0, 0, 1], rates: [.inf]}"),
     3,
     {"entry 1 of 'rates' in spin is '.inf'; expected a finite number"}},
    {"UnknownKey",
     spin("{axis: [0, 0, 1], rates: [1], rate: [2]}"),
     3,
     {"unknown key 'rate' in spin; expected one of axis, center, rates (did you mean 'rates'?)"}},
    {"SpinNull",
     spin(""),
     3,
     {"'spin' in modal analysis has no value; expected {axis: [x, y, z], rates: [..]}"}},
    {"SpinNotAMap", spin("5"), 3, {"'spin' in modal analysis is '5'; expected a map"}},
    {"GravityAcrossTheAxis",
     spin("{axis: [0, 0, 1], rates: [10]}", "gravity: [0, -9.81, 0]\n"),
     15,
     {"'gravity' in the top level is not parallel to the spin axis, so the state in the "
      "rotating frame is not steady; expected no gravity or gravity along the spin axis (within "
      "a relative 1e-9)"}},
    {"GravitySlightlyOffTheAxis",
     spin("{axis: [0, 0, 1], rates: [0]}", "gravity: [1.0e-7, 0, -9.81]\n"),
     15,
     {"'gravity' in the top level is not parallel to the spin axis"}},
};
INSTANTIATE_TEST_SUITE_P(Spin, LinearizedAnalysisError, ::testing::ValuesIn(kSpinCases),
                         [](const auto& info) { return info.param.name; });

const Case kModelCases[] = {
    {"BucklingWithoutSupports",
     cantilever("{type: buckling}", "", false, true),
     1,
     {"a buckling analysis without supports: a free structure has no static solution to buckle "
      "from; expected a 'supports' list with at least one entry"}},
    {"BucklingWithEmptySupports",
     cantilever("{type: buckling}", "supports: []\n", false, true),
     11,
     {"a buckling analysis without supports"}},
    {"ModalAboutStaticWithoutSupports",
     free_cantilever("{type: modal, about: static}"),
     1,
     {"a modal analysis about: static without supports: a free structure has no static state "
      "to linearize about; expected a 'supports' list with at least one entry, or about: "
      "reference without spin rates above 0 for free-free modes"}},
    {"ModalSpinningWithoutSupports",
     free_cantilever("{type: modal, spin: {axis: [0, 0, 1], rates: [0, 5]}}"),
     1,
     {"a modal analysis with a spin rate above 0 without supports: a free structure has no "
      "steady spinning state to linearize about; expected a 'supports' list"}},
    {"BucklingWithoutLoads",
     cantilever("{type: buckling}", "", true, false),
     1,
     {"a buckling analysis without loads or gravity: there is no load for the load factor to "
      "scale; expected loads (a nonzero force or moment) or gravity on a model with mass"}},
    {"BucklingWithZeroLoads",
     cantilever("{type: buckling}", "loads:\n  - {node: b, force: [0, 0, 0]}\n", true, false),
     11,
     {"a buckling analysis without loads or gravity"}},
    {"BucklingUnderGravityWithoutMass",
     "analysis: {type: buckling}\nsections:\n  - {id: s, EA: 1, GA2: 1, GA3: 1, GJ: 1, EI2: 1, "
     "EI3: 1}\nnodes:\n  - {id: a, position: [0, 0, 0]}\n  - {id: b, position: [1, 0, "
     "0]}\nbeams:\n  - {id: e, nodes: [a, b], section: s}\nsupports:\n  - {node: a, fix: "
     "all}\ngravity: [-9.81, 0, 0]\n",
     11,
     {"a buckling analysis without loads or gravity", "gravity on a model with mass"}},
    {"PrescribedInModal",
     cantilever("{type: modal}", "prescribed:\n  - {node: b, displacement: {ux: t}}\n"),
     13,
     {"prescribed motion needs a dynamic analysis; expected supports (fixed components) in a "
      "modal analysis"}},
    {"PrescribedInBuckling",
     cantilever("{type: buckling}",
                "prescribed:\n  - {node: b, rotation: {axis: [0, 0, 1], "
                "angle: t}}\n"),
     13,
     {"prescribed motion needs a dynamic analysis; expected supports (fixed components) in a "
      "buckling analysis"}},
    {"VelocityInModal",
     "analysis: {type: modal}\nnodes:\n  - {id: c, position: [0, 0, 0], mass: 1, velocity: [1, "
     "0, 0]}\n",
     3,
     {"'velocity' in node 'c' is an initial condition of a dynamic analysis; expected no "
      "velocity in a modal analysis"}},
    {"AngularVelocityInBuckling",
     "analysis: {type: buckling}\nnodes:\n  - {id: c, position: [0, 0, 0]}\n  - {id: d, "
     "position: [1, 0, 0], angular_velocity: [0, 0, 1]}\nsupports:\n  - {node: c, fix: "
     "all}\nloads:\n  - {node: d, force: [1, 0, 0]}\n",
     4,
     {"'angular_velocity' in node 'd' is an initial condition of a dynamic analysis; expected "
      "no angular_velocity in a buckling analysis"}},
};
INSTANTIATE_TEST_SUITE_P(Model, LinearizedAnalysisError, ::testing::ValuesIn(kModelCases),
                         [](const auto& info) { return info.param.name; });

// --- positions and interplay ---

TEST(ModalAnalysisErrors, ModesErrorPointsAtTheValue) {
  // the 40 after "analysis: {type: modal, modes: "
  const ReadResult r = read(cantilever("{type: modal, modes: 40}"));
  ASSERT_EQ(r.errors.size(), 1u) << all_errors(r);
  EXPECT_EQ(format_diagnostic(r.errors[0]),
            "test.yaml:1:32: modes: 40 is more than the model's 36 free dofs (6 per node less "
            "the fixed components); expected modes at most 36");
}

TEST(ModalAnalysisErrors, MisplacedKeyPointsAtTheKey) {
  // the key after "analysis: {type: buckling, "
  const ReadResult r = read(cantilever("{type: buckling, about: static}"));
  ASSERT_EQ(r.errors.size(), 1u) << all_errors(r);
  EXPECT_EQ(r.errors[0].column, 28);
}

TEST(ModalAnalysisErrors, ZeroSpinAxisPointsAtTheAxis) {
  // "  spin: {axis: " is 15 characters: the axis list starts at column 16 of line 3
  const ReadResult r = read(spin("{axis: [0, 0, 0], rates: [1]}"));
  ASSERT_EQ(r.errors.size(), 1u) << all_errors(r);
  EXPECT_EQ(r.errors[0].line, 3);
  EXPECT_EQ(r.errors[0].column, 16);
}

/// Every rate is checked, and each broken one is named.
TEST(ModalAnalysisErrors, EveryBadRateIsReported) {
  const ReadResult r = read(spin("{axis: [0, 0, 1], rates: [-1, 2, -3]}"));
  EXPECT_FALSE(r.model);
  EXPECT_TRUE(has_error(r, 3, {"entry 1 of 'rates' in spin is -1"}));
  EXPECT_TRUE(has_error(r, 3, {"entry 3 of 'rates' in spin is -3"}));
  EXPECT_EQ(r.errors.size(), 2u) << all_errors(r);
}

/// The dof count is not checked while other errors stand: a broken arc makes no interior nodes,
/// so the count (6, node b alone) would wrongly reject 10 modes of the 36 the model will have.
TEST(ModalAnalysisErrors, ModesAreNotCheckedAgainstABrokenModel) {
  std::string yaml = cantilever("{type: modal, modes: 10}");
  const std::string good = "elements: 6}";
  yaml.replace(yaml.find(good), good.size(), "elements: 6, arc: {center: [0.5, 0, 0]}}");
  EXPECT_TRUE(only_error(read(yaml), 8, {"the arc of member 'm' has from, to and center on one"}));
}

/// A broken analysis type reports only the keys of no analysis type.
TEST(ModalAnalysisErrors, UnknownTypeReportsKeysOfNoType) {
  const ReadResult r =
      read(cantilever("{type: spectral, modes: 3, about: static, method: "
                      "linear, t_end: 1, rats: 2}"));
  EXPECT_TRUE(has_error(r, 1, {"'type' in analysis is 'spectral'"}));
  EXPECT_TRUE(has_error(r, 1, {"unknown key 'rats' in analysis"}));
  EXPECT_EQ(r.errors.size(), 2u) << all_errors(r);
}

/// The support and load rules of a buckling analysis are both reported, and neither repeats.
TEST(ModalAnalysisErrors, BucklingOfAFreeUnloadedModel) {
  const ReadResult r = read(free_cantilever("{type: buckling}"));
  EXPECT_TRUE(has_error(r, 1, {"a buckling analysis without supports"}));
  EXPECT_TRUE(has_error(r, 1, {"a buckling analysis without loads or gravity"}));
  EXPECT_EQ(r.errors.size(), 2u) << all_errors(r);
}

}  // namespace
}  // namespace flexdyn::io
