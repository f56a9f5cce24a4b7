// Every key of MODEL_FORMAT.md is read, and every default holds when the key is absent.

#include "flexdyn/io/model_reader.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "io/reader_test_helpers.hpp"

namespace flexdyn::io {
namespace {

using model::Mat3;
using model::Vec3;
using testing::all_errors;
using testing::kBase;
using testing::read_valid;

constexpr double kPi = std::numbers::pi;

/// MODEL_FORMAT.md gives `output.every` and a load's `scale` a meaning in statics ("static:
/// every step", "static: the load factor of the load step multiplies it"): a static model that
/// carries them is valid.
TEST(ReadModel, StaticModelAcceptsEveryAndScale) {
  const model::Model m = read_valid(std::string(kBase) +
                                    "loads:\n  - {node: b, force: [1, 0, 0], scale: \"1\"}\n"
                                    "output: {every: 0.1}\n");
  ASSERT_EQ(m.loads.size(), 1u);
  EXPECT_EQ(m.analysis.type, model::AnalysisType::kStatic);
}

TEST(ReadModel, SwitchingRotationParameters) {
  const model::Model m = read_valid(std::string(kBase) + "rotations: {parameters: switching}\n");
  EXPECT_EQ(m.rotation_parameters, model::RotationParameters::kSwitching);
  EXPECT_EQ(m.rotary_inertia, model::RotaryInertia::kPaper);  // the default
}

TEST(ReadModel, SectionRotaryInertiaLumping) {
  const model::Model m =
      read_valid(std::string(kBase) + "formulation: {rotary_inertia: section}\n");
  EXPECT_EQ(m.rotary_inertia, model::RotaryInertia::kSection);
}

TEST(ReadModel, DefaultsOfAStaticModel) {
  const model::Model m = read_valid(kBase);
  EXPECT_EQ(m.title, "");
  EXPECT_EQ(m.source_path, "test.yaml");
  EXPECT_EQ(m.analysis.type, model::AnalysisType::kStatic);
  EXPECT_EQ(m.analysis.steps, 1);
  EXPECT_EQ(m.analysis.solver, model::StaticSolver::kNewton);
  EXPECT_EQ(m.analysis.tolerance, 1e-10);
  EXPECT_EQ(m.analysis.max_iterations, 100);
  EXPECT_EQ(m.rotation_parameters, model::RotationParameters::kRodrigues);
  EXPECT_EQ(m.kinematics, model::Kinematics::kRelative);
  EXPECT_EQ(m.inertia, model::InertiaModel::kConserving);
  EXPECT_EQ(m.gravity, Vec3::Zero());
  EXPECT_FALSE(m.output.dir);
  EXPECT_FALSE(m.output.every);  // a static analysis writes every load step
  EXPECT_FALSE(m.output.nodes);
  EXPECT_FALSE(m.output.elements);
  EXPECT_TRUE(m.output.vtk);
  ASSERT_EQ(m.nodes.size(), 2u);
  const model::Node& a = m.nodes[0];
  EXPECT_EQ(a.id, "a");
  EXPECT_EQ(a.orientation, Mat3::Identity());
  EXPECT_EQ(a.mass, 0.0);
  EXPECT_EQ(a.inertia, Vec3::Zero());
  EXPECT_EQ(a.velocity, Vec3::Zero());
  EXPECT_EQ(a.angular_velocity, Vec3::Zero());
  EXPECT_FALSE(a.generated);
  EXPECT_EQ(m.nodes[1].position, Vec3(1, 0, 0));
  ASSERT_EQ(m.sections.size(), 1u);
  const model::Section& s = m.sections[0];
  EXPECT_EQ(s.rhoA, 0.0);
  EXPECT_EQ(s.rhoJ, 0.0);
  EXPECT_EQ(s.rhoI2, 0.0);
  EXPECT_EQ(s.rhoI3, 0.0);
  ASSERT_EQ(m.supports.size(), 1u);
  EXPECT_EQ(m.supports[0].node, 0);
  EXPECT_EQ(m.supports[0].fixed, (model::DofFlags{true, true, true, true, true, true}));
}

TEST(ReadModel, DefaultsOfADynamicModel) {
  const model::Model m = read_valid(testing::dynamic_base());
  EXPECT_EQ(m.analysis.type, model::AnalysisType::kDynamic);
  EXPECT_EQ(m.analysis.t_end, 2.0);
  EXPECT_EQ(m.analysis.integrator, "verner");
  EXPECT_EQ(m.analysis.rtol, 1e-6);
  EXPECT_EQ(m.analysis.atol, 1e-9);
  EXPECT_FALSE(m.analysis.max_step);
  EXPECT_FALSE(m.analysis.step);  // adaptive steps
  EXPECT_EQ(m.analysis.max_steps, 50'000'000);
  ASSERT_TRUE(m.output.every);
  EXPECT_DOUBLE_EQ(*m.output.every, 2.0 / 100);  // t_end / 100
}

/// The implicit integrator and fixed steps (docs/model_reader.md, the dynamic analysis table):
/// `integrator: esdirk`, `step` a number > 0, without max_step.
TEST(ReadModel, ImplicitIntegratorWithFixedStep) {
  const model::Model m = read_valid(
      "analysis: {type: dynamic, t_end: 2, integrator: esdirk, step: 0.01, rtol: 1.0e-8}\n" +
      std::string(kBase).substr(std::string(kBase).find('\n') + 1));
  EXPECT_EQ(m.analysis.type, model::AnalysisType::kDynamic);
  EXPECT_EQ(m.analysis.integrator, "esdirk");
  ASSERT_TRUE(m.analysis.step);
  EXPECT_EQ(*m.analysis.step, 0.01);
  EXPECT_FALSE(m.analysis.max_step);
  EXPECT_EQ(m.analysis.rtol, 1e-8);
  // each on its own: esdirk adaptive, verner with a fixed step
  const std::string rest = std::string(kBase).substr(std::string(kBase).find('\n') + 1);
  const model::Model adaptive =
      read_valid("analysis: {type: dynamic, t_end: 2, integrator: esdirk}\n" + rest);
  EXPECT_EQ(adaptive.analysis.integrator, "esdirk");
  EXPECT_FALSE(adaptive.analysis.step);
  const model::Model fixed = read_valid("analysis: {type: dynamic, t_end: 2, step: 0.5}\n" + rest);
  EXPECT_EQ(fixed.analysis.integrator, "verner");
  ASSERT_TRUE(fixed.analysis.step);
  EXPECT_EQ(*fixed.analysis.step, 0.5);
}

TEST(ReadModel, DynamicFreeStructureNeedsNoSupport) {
  const model::Model m = read_valid(R"(analysis: {type: dynamic, t_end: 1}
nodes:
  - {id: body, position: [0, 0, 0], mass: 2, inertia: [1, 2, 3], angular_velocity: [0, 0, 5]}
)");
  EXPECT_TRUE(m.supports.empty());
  EXPECT_EQ(m.nodes[0].angular_velocity, Vec3(0, 0, 5));
}

TEST(ReadModel, EveryStaticAnalysisKey) {
  const model::Model m = read_valid(std::string(R"(analysis:
  type: static
  steps: 10
  solver: levenberg-marquardt
  tolerance: 1.0e-8
  max_iterations: 25
)") + std::string(kBase).substr(std::string(kBase).find('\n') + 1));
  EXPECT_EQ(m.analysis.steps, 10);
  EXPECT_EQ(m.analysis.solver, model::StaticSolver::kLevenbergMarquardt);
  EXPECT_EQ(m.analysis.tolerance, 1e-8);
  EXPECT_EQ(m.analysis.max_iterations, 25);
}

TEST(ReadModel, EveryTopLevelAndDynamicKey) {
  const model::Model m = read_valid(R"(title: spinning beam
analysis:
  type: dynamic
  t_end: 15
  integrator: verner
  rtol: 1.0e-7
  atol: 1.0e-10
  max_step: 0.05
  max_steps: 123456
rotations: {parameters: euler}
formulation: {kinematics: paper, inertia: paper}
gravity: [0, 0, -9.81]
sections:
  - {id: s, EA: 1e7, GA2: 5e6, GA3: 4e6, GJ: 7e5, EI2: 8e5, EI3: 9e5,
     rhoA: 1.2, rhoJ: 0.3, rhoI2: 0.1, rhoI3: 0.2}
nodes:
  - {id: hub, position: [0, 0, 0]}
  - {id: tip, position: [10, 0, 0], mass: 0.05, inertia: [2, 2, 1],
     velocity: [1, 2, 3], angular_velocity: [4, 5, 6]}
beams:
  - {id: b1, nodes: [hub, tip], section: s, e2: [0, 0, 1]}
output:
  dir: results
  every: 0.01
  nodes: [tip]
  elements: [b1]
  vtk: false
)");
  EXPECT_EQ(m.title, "spinning beam");
  EXPECT_EQ(m.analysis.t_end, 15.0);
  EXPECT_EQ(m.analysis.rtol, 1e-7);
  EXPECT_EQ(m.analysis.atol, 1e-10);
  ASSERT_TRUE(m.analysis.max_step);
  EXPECT_EQ(*m.analysis.max_step, 0.05);
  EXPECT_EQ(m.analysis.max_steps, 123456);
  EXPECT_EQ(m.rotation_parameters, model::RotationParameters::kEuler);
  EXPECT_EQ(m.kinematics, model::Kinematics::kPaper);
  EXPECT_EQ(m.inertia, model::InertiaModel::kPaper);
  EXPECT_EQ(m.gravity, Vec3(0, 0, -9.81));
  const model::Section& s = m.sections[0];
  EXPECT_EQ(s.EA, 1e7);
  EXPECT_EQ(s.GA2, 5e6);
  EXPECT_EQ(s.GA3, 4e6);
  EXPECT_EQ(s.GJ, 7e5);
  EXPECT_EQ(s.EI2, 8e5);
  EXPECT_EQ(s.EI3, 9e5);
  EXPECT_EQ(s.rhoA, 1.2);
  EXPECT_EQ(s.rhoJ, 0.3);
  EXPECT_EQ(s.rhoI2, 0.1);
  EXPECT_EQ(s.rhoI3, 0.2);
  const model::Node& tip = m.nodes[1];
  EXPECT_EQ(tip.mass, 0.05);
  EXPECT_EQ(tip.inertia, Vec3(2, 2, 1));
  EXPECT_EQ(tip.velocity, Vec3(1, 2, 3));
  EXPECT_EQ(tip.angular_velocity, Vec3(4, 5, 6));
  EXPECT_EQ(m.output.dir, "results");
  EXPECT_EQ(m.output.every, 0.01);
  EXPECT_EQ(m.output.nodes, std::vector<int>{1});
  EXPECT_EQ(m.output.elements, std::vector<int>{0});
  EXPECT_FALSE(m.output.vtk);
  ASSERT_EQ(m.elements.size(), 1u);
  EXPECT_EQ(m.elements[0].id, "b1");
  EXPECT_EQ(m.elements[0].length, 10.0);
  // e2 = z along an x beam: E = [x, z, x cross z = -y].
  Mat3 frame;
  frame << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  EXPECT_EQ(m.elements[0].frame, frame);
}

TEST(ReadModel, NodeOrientations) {
  const model::Model m = read_valid(R"(analysis: {type: dynamic, t_end: 1}
nodes:
  - {id: deg, position: [0, 0, 0], orientation: {axis: [0, 0, 2], angle_deg: 90}}
  - {id: rad, position: [1, 0, 0], orientation: {axis: [1, 0, 0], angle: 0.5}}
  - id: mat
    position: [2, 0, 0]
    orientation: {matrix: [[0, -1, 0], [1, 0, 0], [0, 0, 1]]}
)");
  // 90 degrees about z: a1 = y, a2 = -x, a3 = z; the matrix rows above give the same columns.
  Mat3 rz;
  rz << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  EXPECT_LT((m.nodes[0].orientation - rz).norm(), 1e-15);
  EXPECT_LT((m.nodes[2].orientation - rz).norm(), 1e-15);
  EXPECT_LT((m.nodes[2].orientation.col(0) - Vec3::UnitY()).norm(), 1e-15);  // column = a1
  const Mat3 rx = Eigen::AngleAxisd(0.5, Vec3::UnitX()).toRotationMatrix();
  EXPECT_LT((m.nodes[1].orientation - rx).norm(), 1e-15);
}

TEST(ReadModel, SupportsPrescribedMotionAndLoads) {
  const model::Model m = read_valid(R"yaml(analysis: {type: dynamic, t_end: 15}
nodes:
  - {id: hub, position: [0, 0, 0]}
  - {id: mid, position: [1, 0, 0]}
  - {id: tip, position: [2, 0, 0]}
  - {id: far, position: [3, 0, 0]}
supports:
  - {node: hub, fix: translations}
  - {node: mid, fix: rotations}
  - {node: tip, fix: [uz, rx]}
prescribed:
  - node: hub
    rotation: {axis: [0, 0, 3], angle: "0.4*(t^2/2 + (15/(2*pi))^2*(cos(2*pi*t/15)-1))"}
  - node: far
    displacement: {ux: "0.01*sin(2*pi*t)", uz: 0.5}
loads:
  - {node: tip, force: [0, 600, 0]}
  - {node: far, moment: [1, 2, 3], frame: node, scale: "t < 1 ? t : 1"}
)yaml");
  ASSERT_EQ(m.supports.size(), 3u);
  EXPECT_EQ(m.supports[0].fixed, (model::DofFlags{true, true, true, false, false, false}));
  EXPECT_EQ(m.supports[1].fixed, (model::DofFlags{false, false, false, true, true, true}));
  EXPECT_EQ(m.supports[2].fixed, (model::DofFlags{false, false, true, true, false, false}));
  EXPECT_EQ(m.supports[2].node, 2);
  ASSERT_EQ(m.prescribed.size(), 2u);
  const model::Prescribed& hub = m.prescribed[0];
  EXPECT_EQ(hub.node, 0);
  ASSERT_TRUE(hub.rotation);
  EXPECT_EQ(hub.rotation->axis, Vec3::UnitZ());  // normalised
  const double t = 3.0;
  const double c = 15 / (2 * kPi);
  EXPECT_NEAR(hub.rotation->angle(t), 0.4 * (t * t / 2 + c * c * (std::cos(2 * kPi * t / 15) - 1)),
              1e-14);
  EXPECT_FALSE(hub.displacement[0]);
  const model::Prescribed& far = m.prescribed[1];
  EXPECT_FALSE(far.rotation);
  ASSERT_TRUE(far.displacement[0]);
  EXPECT_FALSE(far.displacement[1]);
  ASSERT_TRUE(far.displacement[2]);
  EXPECT_NEAR((*far.displacement[0])(0.25), 0.01, 1e-15);
  EXPECT_EQ((*far.displacement[2])(7.0), 0.5);  // a plain number is a constant function
  ASSERT_EQ(m.loads.size(), 2u);
  EXPECT_EQ(m.loads[0].force, Vec3(0, 600, 0));
  EXPECT_EQ(m.loads[0].moment, Vec3::Zero());
  EXPECT_EQ(m.loads[0].frame, model::LoadFrame::kGlobal);
  EXPECT_EQ(m.loads[0].scale(12.0), 1.0);  // default scale 1
  EXPECT_EQ(m.loads[1].moment, Vec3(1, 2, 3));
  EXPECT_EQ(m.loads[1].force, Vec3::Zero());
  EXPECT_EQ(m.loads[1].frame, model::LoadFrame::kNode);
  EXPECT_EQ(m.loads[1].scale(0.25), 0.25);
  EXPECT_EQ(m.loads[1].scale(4.0), 1.0);
  EXPECT_EQ(m.loads[1].scale.text(), "t < 1 ? t : 1");
  // dofs: 24 - hub (3 fixed + 3 prescribed) - mid 3 - tip 2 - far 2 = 11.
  EXPECT_EQ(model::summarize(m).dofs, 11);
}

TEST(ReadModel, DerivedSectionWithOverride) {
  // Steel rod r = 0.01 with nu 0.3 (hand values in section_properties_test.cpp); EA overridden,
  // and a rectangle with G and an explicit shear factor.
  const model::Model m = read_valid(R"(analysis: {type: dynamic, t_end: 1}
sections:
  - id: rod
    material: {E: 2.1e11, nu: 0.3, rho: 7850}
    shape: {circle: {radius: 0.01}}
    EA: 123
  - id: bar
    material: {E: 3, G: 1}
    shape: {rectangle: {width: 1, height: 2}}
    shear_factor: 0.9
  - id: pipe
    material: {E: 1, nu: 0}
    shape: {tube: {outer_radius: 2, inner_radius: 1}}
nodes:
  - {id: a, position: [0, 0, 0]}
)");
  const model::Section& rod = m.sections[0];
  EXPECT_EQ(rod.EA, 123.0);
  const double a = kPi * 1e-4;
  const double i = kPi * 1e-8 / 4;
  EXPECT_NEAR(rod.EI2, 2.1e11 * i, 1e-14 * 2.1e11 * i);
  EXPECT_NEAR(rod.GA2, 7.8 / 8.8 * 2.1e11 / 2.6 * a, 1e-14 * 2.1e11 * a);
  EXPECT_NEAR(rod.rhoA, 7850 * a, 1e-14 * 7850 * a);
  const model::Section& bar = m.sections[1];
  EXPECT_DOUBLE_EQ(bar.GA2, 0.9 * 1.0 * 2.0);         // k G A
  EXPECT_DOUBLE_EQ(bar.EI2, 3.0 * 1.0 * 8.0 / 12.0);  // E b h^3 / 12
  EXPECT_DOUBLE_EQ(bar.EI3, 3.0 * 2.0 * 1.0 / 12.0);  // E h b^3 / 12
  EXPECT_EQ(bar.rhoA, 0.0);                           // rho defaults to 0
  const model::Section& pipe = m.sections[2];
  EXPECT_DOUBLE_EQ(pipe.GJ, 0.5 * 15 * kPi / 2);  // G = 1/2, J = 15 pi / 2
}

TEST(ReadModel, IntegerAndStringIdsAreTheSameId) {
  const model::Model m = read_valid(R"(analysis: {type: static}
sections:
  - {id: 1, EA: 1, GA2: 1, GA3: 1, GJ: 1, EI2: 1, EI3: 1}
nodes:
  - {id: 7, position: [0, 0, 0]}
  - {id: "8", position: [1, 0, 0]}
beams:
  - {id: 3, nodes: ["7", 008], section: "1"}
supports:
  - {node: 7, fix: all}
output:
  nodes: [8]
  elements: ["3"]
)");
  EXPECT_EQ(m.nodes[0].id, "7");
  EXPECT_EQ(m.elements[0].node_i, 0);
  EXPECT_EQ(m.elements[0].node_j, 1);
  EXPECT_EQ(m.elements[0].id, "3");
  EXPECT_EQ(m.output.nodes, std::vector<int>{1});
}

TEST(ReadModel, OutputSelections) {
  const std::string members = R"(members:
  - {id: m, section: s, from: a, to: b, elements: 3}
)";
  const model::Model none = read_valid(std::string(kBase) + members + "output: {elements: none}\n");
  ASSERT_TRUE(none.output.elements);
  EXPECT_TRUE(none.output.elements->empty());
  const model::Model all =
      read_valid(std::string(kBase) + members + "output: {elements: all, nodes: all}\n");
  EXPECT_FALSE(all.output.elements);
  EXPECT_FALSE(all.output.nodes);
  // A member id selects all its elements; generated node ids may be listed.
  const model::Model some =
      read_valid(std::string(kBase) + members + "output: {elements: [m], nodes: [m/2, a]}\n");
  EXPECT_EQ(some.output.elements, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(some.output.nodes, (std::vector<int>{3, 0}));
}

TEST(ReadModel, NumbersInYamlSpellings) {
  const model::Model m = read_valid(R"(analysis: {type: static, tolerance: 1e-12, steps: +3}
sections:
  - {id: s, EA: "2.5", GA2: 1., GA3: .5, GJ: 1E3, EI2: 1, EI3: 1}
nodes:
  - {id: a, position: [-0, +1, 2e0]}
supports:
  - {node: a, fix: all}
)");
  EXPECT_EQ(m.analysis.tolerance, 1e-12);
  EXPECT_EQ(m.analysis.steps, 3);
  EXPECT_EQ(m.sections[0].EA, 2.5);
  EXPECT_EQ(m.sections[0].GA3, 0.5);
  EXPECT_EQ(m.sections[0].GJ, 1000.0);
  EXPECT_EQ(m.nodes[0].position, Vec3(0, 1, 2));
}

TEST(ReadModelFile, ReadsTheFileAndKeepsItsPath) {
  const std::string path = std::string(FLEXDYN_SOURCE_DIR) + "/tests/io/models/bend45.yaml";
  const ReadResult r = read_model_file(path);
  ASSERT_TRUE(r.model) << all_errors(r);
  EXPECT_EQ(r.model->source_path, path);
  EXPECT_EQ(r.model->title, "45-degree bend (Bathe and Bolourchi 1979)");
}

TEST(ReadModelFile, MissingFileIsADiagnostic) {
  const ReadResult r = read_model_file("/nonexistent/dir/model.yaml");
  EXPECT_FALSE(r.model);
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].file, "/nonexistent/dir/model.yaml");
  EXPECT_EQ(r.errors[0].line, 0);
  EXPECT_EQ(format_diagnostic(r.errors[0]),
            "/nonexistent/dir/model.yaml: no such model file; expected the path of a YAML model "
            "file");
}

TEST(ReadModelFile, DirectoryIsADiagnostic) {
  const ReadResult r = read_model_file(FLEXDYN_SOURCE_DIR);
  EXPECT_FALSE(r.model);
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_NE(r.errors[0].message.find("not a regular file"), std::string::npos);
}

TEST(FormatDiagnostic, FileLineColumnMessage) {
  EXPECT_EQ(format_diagnostic(Diagnostic{"bend.yaml", 12, 5, "bad; good"}),
            "bend.yaml:12:5: bad; good");
  EXPECT_EQ(format_diagnostic(Diagnostic{"bend.yaml", 0, 0, "bad; good"}), "bend.yaml: bad; good");
}

}  // namespace
}  // namespace flexdyn::io
