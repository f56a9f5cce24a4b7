#include "flexdyn/model/model.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace flexdyn::model {

TimeFunction TimeFunction::constant(double value) {
  return TimeFunction(std::to_string(value), [value](double) { return value; });
}

namespace {
/// Steps of the central differences of TimeFunction::derivative and second_derivative:
/// truncation ~h^2 f''' / 6 and round-off ~eps f / h (first derivative), ~h^2 f'''' / 12 and
/// ~eps f / h^2 (second): 1e-5 and 1e-4 (times max(1, |t|)) keep both near 1e-9 relative.
constexpr double kVelocityStep = 1.0e-5;
constexpr double kAccelerationStep = 1.0e-4;
}  // namespace

double TimeFunction::derivative(double t) const {
  const double h = kVelocityStep * std::max(1.0, std::abs(t));
  return ((*this)(t + h) - (*this)(t - h)) / (2.0 * h);
}

double TimeFunction::second_derivative(double t) const {
  const double h = kAccelerationStep * std::max(1.0, std::abs(t));
  return ((*this)(t + h) - 2.0 * (*this)(t) + (*this)(t - h)) / (h * h);
}

std::vector<DofFlags> constrained_components(const Model& model) {
  std::vector<DofFlags> flags(model.nodes.size(), DofFlags{});
  const auto valid = [&](int node) {
    return node >= 0 && static_cast<std::size_t>(node) < flags.size();
  };
  for (const Support& s : model.supports) {
    if (!valid(s.node)) continue;
    for (int c = 0; c < 6; ++c) flags[s.node][c] = flags[s.node][c] || s.fixed[c];
  }
  for (const Prescribed& p : model.prescribed) {
    if (!valid(p.node)) continue;
    for (int c = 0; c < 3; ++c) {
      if (p.displacement[c]) flags[p.node][c] = true;
    }
    if (p.rotation) {
      for (int c = 3; c < 6; ++c) flags[p.node][c] = true;  // rx ry rz all follow the motion
    }
  }
  return flags;
}

ModelSummary summarize(const Model& model) {
  ModelSummary summary;
  summary.nodes = static_cast<int>(model.nodes.size());
  summary.elements = static_cast<int>(model.elements.size());
  int constrained = 0;
  for (const DofFlags& f : constrained_components(model)) {
    for (bool c : f) constrained += c ? 1 : 0;
  }
  summary.joints = static_cast<int>(model.joints.size());
  int equations = 0;
  for (const Joint& j : model.joints) equations += constraint_count(j);
  summary.dofs = 6 * summary.nodes - constrained - equations;
  for (const Node& n : model.nodes) summary.mass += n.mass;
  for (const Element& e : model.elements) {
    summary.length += e.length;
    if (e.section >= 0 && static_cast<std::size_t>(e.section) < model.sections.size()) {
      summary.mass += model.sections[e.section].rhoA * e.length;
    }
  }
  return summary;
}

Mat3 joint_frame_from_axis(const Vec3& axis) {
  const Vec3 e3 = axis.normalized();
  int k = 0;
  for (int c = 1; c < 3; ++c)
    if (std::abs(e3(c)) < std::abs(e3(k))) k = c;
  const Vec3 e1 = (Vec3::Unit(k) - e3(k) * e3).normalized();
  Mat3 frame;
  frame.col(0) = e1;
  frame.col(1) = e3.cross(e1);
  frame.col(2) = e3;
  return frame;
}

int constraint_count(const Joint& joint) {
  int n = 0;
  switch (joint.type) {
    case JointType::kRigid:
      n = 6;
      break;
    case JointType::kSpherical:
      n = 3;
      break;
    case JointType::kUniversal:
    case JointType::kCylindrical:
      n = 4;
      break;
    case JointType::kRevolute:
    case JointType::kPrismatic:
      n = 5;
      break;
  }
  return n + (joint.drive ? 1 : 0);
}

const char* joint_type_name(JointType type) {
  switch (type) {
    case JointType::kRigid:
      return "rigid";
    case JointType::kSpherical:
      return "spherical";
    case JointType::kUniversal:
      return "universal";
    case JointType::kRevolute:
      return "revolute";
    case JointType::kPrismatic:
      return "prismatic";
    case JointType::kCylindrical:
      return "cylindrical";
  }
  return "spherical";
}

const char* analysis_name(AnalysisType type) {
  switch (type) {
    case AnalysisType::kStatic:
      return "static";
    case AnalysisType::kDynamic:
      return "dynamic";
    case AnalysisType::kModal:
      return "modal";
    case AnalysisType::kBuckling:
      return "buckling";
  }
  return "static";
}

}  // namespace flexdyn::model
