#pragma once
// Plain data of a validated, meshed model: what the reader produces and every solver reads
// as `const Model&`. Members are already divided into elements; ids are resolved to indices.
// Notation (docs/notation.md): G global frame; a node's initial axes a1 a2 a3 (columns of
// Node::orientation), its current axes b1 b2 b3; an element's initial section frame E0
// (columns E1 E2 E3 of Element::frame).

#include <Eigen/Core>
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace flexdyn::model {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// A scalar function of time parsed once at load time. Default: the constant 1.
class TimeFunction {
 public:
  TimeFunction() = default;
  TimeFunction(std::string text, std::function<double(double)> f)
      : text_(std::move(text)), f_(std::move(f)) {}
  static TimeFunction constant(double value);
  double operator()(double t) const { return f_ ? f_(t) : 1.0; }
  /// f'(t) and f''(t) by central differences (steps in model.cpp), for prescribed motion and
  /// joint drives.
  double derivative(double t) const;
  double second_derivative(double t) const;
  const std::string& text() const { return text_; }

 private:
  std::string text_ = "1";
  std::function<double(double)> f_;
};

/// kModal: natural frequencies and modes of the linearized model; kBuckling: linearized buckling
/// (docs/modal.md).
enum class AnalysisType { kStatic, kDynamic, kModal, kBuckling };
/// The state a modal analysis linearizes about (`about`): the unloaded reference, or the static
/// equilibrium under the model's loads (solved first with the static keys).
enum class LinearizationState { kReference, kStatic };
/// `buckling` `method`: kLinear the classical linearized problem about the reference,
/// (K0 + lambda K1) phi = 0; kNonlinear the load factor at which the tangent along the
/// nonlinear static path turns singular (docs/modal.md).
enum class BucklingMethod { kLinear, kNonlinear };
enum class StaticSolver { kNewton, kLevenbergMarquardt };
/// kRodrigues: re-based Rodrigues vectors; kEuler: Euler parameters throughout; kSwitching: the
/// paper's section 6 literally, each node's total Rodrigues vector switched to Euler parameters
/// near 180 degrees and back (docs/dynamics.md).
enum class RotationParameters { kRodrigues, kEuler, kSwitching };
enum class Kinematics { kRelative, kPaper };
enum class InertiaModel { kConserving, kPaper };
/// The beam rotary inertia lumped at the nodes: kPaper the section's plus rhoA l0^3 / 12 (eq 63,
/// MODEL_FORMAT.md), kSection the section's alone (rhoJ, rhoI2, rhoI3 times l0 / 2).
enum class RotaryInertia { kPaper, kSection };
enum class LoadFrame { kGlobal, kNode };

/// A modal analysis of the whole model turning steadily about a fixed axis (`spin`): one set of
/// modes per rate, each about its own steady deformed state (a Campbell diagram).
struct Spin {
  Vec3 axis = Vec3::UnitZ();   // unit, global
  Vec3 center = Vec3::Zero();  // a point of the axis
  std::vector<double> rates;   // rad per time unit, >= 0, in the order given
};

/// Default number of modes of a modal and of a buckling analysis (`modes`).
inline constexpr int kDefaultModalModes = 10;
inline constexpr int kDefaultBucklingModes = 4;

/// Integrator steps of a dynamic analysis before it stops as failed (analysis key max_steps).
inline constexpr long kDefaultMaxSteps = 50'000'000;

struct Analysis {
  AnalysisType type = AnalysisType::kStatic;
  // static
  int steps = 1;
  StaticSolver solver = StaticSolver::kNewton;
  double tolerance = 1.0e-10;
  int max_iterations = 100;
  // dynamic
  double t_end = 0.0;
  std::string integrator = "verner";
  double rtol = 1.0e-6;
  double atol = 1.0e-9;
  std::optional<double> max_step;
  std::optional<double> step;  // fixed step, no error control
  long max_steps = kDefaultMaxSteps;
  // modal and buckling (the static keys above serve their static solves)
  int modes = kDefaultModalModes;
  LinearizationState about = LinearizationState::kReference;
  std::optional<Spin> spin;
  BucklingMethod buckling_method = BucklingMethod::kLinear;
};

struct Section {
  std::string id;
  double EA = 0, GA2 = 0, GA3 = 0;  // diag of the force-strain law (paper eq 18)
  double GJ = 0, EI2 = 0, EI3 = 0;  // diag of the moment-curvature law (paper eq 19)
  double rhoA = 0, rhoJ = 0, rhoI2 = 0, rhoI3 = 0;  // inertia per unit length
};

struct Node {
  std::string id;
  Vec3 position = Vec3::Zero();
  Mat3 orientation = Mat3::Identity();  // columns a1 a2 a3 in global components
  double mass = 0.0;
  Vec3 inertia = Vec3::Zero();           // principal moments about a1 a2 a3
  Vec3 velocity = Vec3::Zero();          // global components
  Vec3 angular_velocity = Vec3::Zero();  // node-frame components
  bool generated = false;                // interior node of a member
};

struct Element {
  std::string id;  // "<member>:<k>" for member elements, the beam id otherwise
  int node_i = -1, node_j = -1;
  int section = -1;
  Mat3 frame = Mat3::Identity();  // E0: columns E1 (node_i -> node_j), E2, E3 = E1 x E2
  double length = 0.0;            // initial length l0 (straight chord between the nodes)
};

/// Component order of every 6-vector of flags: ux uy uz rx ry rz.
using DofFlags = std::array<bool, 6>;

struct Support {
  int node = -1;
  DofFlags fixed{};  // rx ry rz: about the node's current axes b1 b2 b3
};

struct PrescribedRotation {
  Vec3 axis = Vec3::UnitZ();  // unit, global
  TimeFunction angle;         // radians
};

struct Prescribed {
  int node = -1;
  std::optional<PrescribedRotation> rotation;
  std::array<std::optional<TimeFunction>, 3> displacement;  // ux uy uz
};

struct Load {
  int node = -1;
  Vec3 force = Vec3::Zero();
  Vec3 moment = Vec3::Zero();
  LoadFrame frame = LoadFrame::kGlobal;
  TimeFunction scale;  // dynamic: multiplies the load; static: unused (load factor)
};

/// Joint types of MODEL_FORMAT.md `joints:` (docs/joints.md: the constraint equations of each).
enum class JointType { kRigid, kSpherical, kUniversal, kRevolute, kPrismatic, kCylindrical };

/// The node index that stands for the reserved id `ground`: the fixed global frame.
inline constexpr int kGround = -1;

/// A spring-damper on a joint coordinate q: generalized force -stiffness (q - rest) - damping q'.
struct JointSpring {
  double stiffness = 0.0;
  double damping = 0.0;
  double rest = 0.0;
};

struct Joint {
  std::string id;
  JointType type = JointType::kSpherical;
  int node_a = -1;         // the first node of `nodes:`, or kGround
  int node_b = -1;         // the second node, or kGround (never both)
  Vec3 at = Vec3::Zero();  // joint point at t = 0, global
  /// Joint frame at t = 0, columns e1 e2 e3 (orthonormal, right-handed, global): e3 the `axis`
  /// of a revolute, prismatic or cylindrical joint and e1 e2 completing it as
  /// model::joint_frame_from_axis says; for a universal joint e1 the first axis (turning with
  /// the first node), e2 the second (turning with the second node), e3 = e1 x e2; the global
  /// axes for rigid and spherical joints.
  Mat3 frame = Mat3::Identity();
  std::optional<TimeFunction> drive;  // revolute, prismatic: q prescribed (statics: of the factor)
  std::optional<JointSpring> spring;  // revolute, prismatic
};

/// The joint frame of a revolute, prismatic or cylindrical joint whose axis is `axis` (nonzero):
/// e3 = axis / |axis|, e1 the unit vector normal to e3 nearest to the global axis along which e3
/// has its smallest component (the first such axis), e2 = e3 x e1.
Mat3 joint_frame_from_axis(const Vec3& axis);

/// Constraint equations of one joint of this type: rigid 6, spherical 3, universal 4,
/// revolute 5, prismatic 5, cylindrical 4, and one more with a drive.
int constraint_count(const Joint& joint);

/// The type as the model file spells it: "rigid", "spherical", ...
const char* joint_type_name(JointType type);

struct Output {
  std::optional<std::string> dir;
  std::optional<double> every;               // dynamic: default t_end/100
  std::optional<std::vector<int>> nodes;     // nullopt: all
  std::optional<std::vector<int>> elements;  // nullopt: all; empty: none
  bool vtk = true;
};

struct Model {
  std::string title;
  std::string source_path;  // the model file, for messages and the default output dir
  Analysis analysis;
  RotationParameters rotation_parameters = RotationParameters::kRodrigues;
  Kinematics kinematics = Kinematics::kRelative;
  InertiaModel inertia = InertiaModel::kConserving;
  RotaryInertia rotary_inertia = RotaryInertia::kPaper;
  Vec3 gravity = Vec3::Zero();
  std::vector<Section> sections;
  std::vector<Node> nodes;
  std::vector<Element> elements;
  std::vector<Support> supports;
  std::vector<Prescribed> prescribed;
  std::vector<Load> loads;
  std::vector<Joint> joints;
  Output output;
};

/// Figures of `flexdyn check` (MODEL_FORMAT.md).
struct ModelSummary {
  int nodes = 0;
  int elements = 0;
  int dofs = 0;  // 6 per node less fixed and prescribed components less joint equations
  int joints = 0;
  double mass = 0.0;    // node masses plus rhoA l0 of every element
  double length = 0.0;  // sum of element lengths l0
};

ModelSummary summarize(const Model& model);

/// The analysis type as the model file spells it: "static", "dynamic", "modal", "buckling".
const char* analysis_name(AnalysisType type);

/// Per node, the components (ux uy uz rx ry rz) held by a support or prescribed motion.
std::vector<DofFlags> constrained_components(const Model& model);

}  // namespace flexdyn::model
