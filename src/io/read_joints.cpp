// Joints: ideal connections between two nodes, or a node and the ground (MODEL_FORMAT.md
// `joints:`), with the checks of docs/model_reader.md, "Joints".

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "model_builder.hpp"
#include "suggest.hpp"

namespace flexdyn::io::detail {
namespace {

/// Two universal-joint axes count as orthogonal when |a.b| <= this |a| |b|: the round-off of
/// axes written with a few digits, not a physical tolerance.
constexpr double kOrthogonalAxes = 1.0e-9;

/// A joint axis counts as held by a node's held components when its parts along the node's
/// free components are at most this (the axis is a unit vector): the round-off of node frames
/// turned by written angles.
constexpr double kFreePart = 1.0e-9;

/// Every joint type, in the order of the schema's choices.
constexpr std::array kJointTypes{model::JointType::kRigid,     model::JointType::kSpherical,
                                 model::JointType::kUniversal, model::JointType::kRevolute,
                                 model::JointType::kPrismatic, model::JointType::kCylindrical};

/// The keys beyond id, type, nodes and at that a joint type takes.
struct TypeKeys {
  bool axis = false;    // revolute, prismatic, cylindrical
  bool axes = false;    // universal
  bool driven = false;  // drive and spring: revolute, prismatic
};

TypeKeys type_keys(model::JointType type) {
  switch (type) {
    case model::JointType::kRigid:
    case model::JointType::kSpherical:
      return {};
    case model::JointType::kUniversal:
      return {false, true, false};
    case model::JointType::kRevolute:
    case model::JointType::kPrismatic:
      return {true, false, true};
    case model::JointType::kCylindrical:
      return {true, false, false};
  }
  return {};
}

bool takes(const TypeKeys& keys, std::string_view key) {
  if (key == "axis") return keys.axis;
  if (key == "axes") return keys.axes;
  if (key == "drive" || key == "spring") return keys.driven;
  return true;
}

/// Which types take `key` of axis, axes, drive and spring: "revolute, prismatic or cylindrical".
std::string types_taking(std::string_view key) {
  std::vector<std::string> words;
  for (const model::JointType type : kJointTypes) {
    if (takes(type_keys(type), key)) words.emplace_back(model::joint_type_name(type));
  }
  return join(words, "or");
}

std::optional<model::JointType> joint_type(const std::string& word) {
  for (const model::JointType type : kJointTypes) {
    if (word == model::joint_type_name(type)) return type;
  }
  return std::nullopt;
}

std::string number_text(double x) {
  std::ostringstream out;
  out.precision(6);
  out << x;
  return out.str();
}

std::string vector_text(const model::Vec3& v) {
  return "[" + number_text(v.x()) + ", " + number_text(v.y()) + ", " + number_text(v.z()) + "]";
}

/// A unit vector along `v`, or nullopt (and a diagnostic) when `v` is zero. stableNorm: no
/// overflow for entries such as 1e200.
std::optional<model::Vec3> unit(Diagnostics& diag, const model::Vec3& v, Where at,
                                const std::string& label) {
  const double length = v.stableNorm();
  if (length == 0.0) {
    diag.error(at, label + " has zero length; expected a nonzero joint axis");
    return std::nullopt;
  }
  return model::Vec3(v / length);
}

/// The two axes of a universal joint as unit vectors: a list of two nonzero, orthogonal
/// 3-vectors.
std::optional<std::array<model::Vec3, 2>> read_axes(Diagnostics& diag, const MapView& m) {
  const MapView::Entry* e = m.find("axes");
  if (!e) return std::nullopt;
  if (!e->value.IsSequence() || e->value.size() != 2) {
    diag.error(m.value_where("axes"), m.label("axes") + " is " + describe(e->value) +
                                          "; expected a list of 2 axes, each a list of 3 numbers");
    return std::nullopt;
  }
  std::array<model::Vec3, 2> axes;
  bool ok = true;
  for (std::size_t i = 0; i < 2; ++i) {
    const YAML::Node entry = e->value[i];
    const Where at = where_of(entry).line > 0 ? where_of(entry) : m.value_where("axes");
    const std::string label = "entry " + std::to_string(i + 1) + " of " + m.label("axes");
    const auto v = read_vector3(diag, entry, at, label, {});
    const auto u = v ? unit(diag, *v, at, label) : std::nullopt;
    if (u) {
      axes[i] = *u;
    } else {
      ok = false;
    }
  }
  if (!ok) return std::nullopt;
  const double cosine = std::abs(axes[0].dot(axes[1]));
  if (cosine > kOrthogonalAxes) {
    const double degrees = std::acos(std::min(cosine, 1.0)) * 180.0 / std::numbers::pi;
    diag.error(m.value_where("axes"),
               "the axes of " + m.context() + " are not orthogonal (" + number_text(degrees) +
                   " degrees apart, |a.b| = " + number_text(cosine) +
                   " |a| |b|); expected two orthogonal axes (|a.b| <= 1e-9 |a| |b|)");
    return std::nullopt;
  }
  return axes;
}

/// The spring of a revolute or prismatic joint: {stiffness, damping, rest}, each default 0.
std::optional<model::JointSpring> read_spring(Diagnostics& diag, const schema::Table& table,
                                              const MapView& m) {
  const auto value =
      m.map_with_value("spring", "{stiffness, damping, rest} (each optional, default 0)");
  if (!value) return std::nullopt;
  MapView s(diag, *value, table, "the spring of " + m.context());
  s.check_keys();
  model::JointSpring spring;
  bool ok = true;
  const auto read = [&](std::string_view key, double& out) {
    if (const auto v = s.number(key)) {
      out = *v;
    } else if (s.has(key)) {
      ok = false;
    }
  };
  read("stiffness", spring.stiffness);
  read("damping", spring.damping);
  read("rest", spring.rest);
  return ok ? std::optional<model::JointSpring>(spring) : std::nullopt;
}

/// Reports the keys of `m` that a joint of type `word` (taking `keys`) does not take, and its
/// missing axis or axes; true when there is none.
bool check_type_keys(Diagnostics& diag, const MapView& m, const TypeKeys& keys,
                     const std::string& word) {
  bool ok = true;
  for (const char* key : {"axis", "axes", "drive", "spring"}) {
    if (!m.has(key) || takes(keys, key)) continue;
    std::vector<std::string> names;
    for (const std::string& name : m.table().names()) {
      if (takes(keys, name)) names.push_back(name);
    }
    diag.error(m.key_where(key), "key '" + std::string(key) + "' in " + m.context() +
                                     " belongs to a " + types_taking(key) + " joint, not a " +
                                     word + " one; expected one of " + join(names));
    ok = false;
  }
  if (keys.axis && !m.has("axis")) {
    diag.error(m.where(), "missing required key 'axis' in " + m.context() +
                              "; expected axis: the joint axis of a " + word +
                              " joint, a list of 3 numbers (global, at t = 0)");
    ok = false;
  }
  if (keys.axes && !m.has("axes")) {
    diag.error(m.where(), "missing required key 'axes' in " + m.context() +
                              "; expected axes: the two orthogonal axes of a universal joint, a "
                              "list of 2 lists of 3 numbers (global, at t = 0)");
    ok = false;
  }
  return ok;
}

/// The joint frame at t = 0 from `axis` or `axes`, when the type takes them (the global axes
/// when absent); nullopt when a given axis is broken (reported).
std::optional<model::Mat3> read_frame(Diagnostics& diag, const MapView& m, const TypeKeys& keys) {
  model::Mat3 frame = model::Mat3::Identity();
  if (keys.axis && m.has("axis")) {
    const auto v = m.vector3("axis");
    const auto axis = v ? unit(diag, *v, m.value_where("axis"), m.label("axis")) : std::nullopt;
    if (!axis) return std::nullopt;
    frame = model::joint_frame_from_axis(*axis);
  }
  if (keys.axes && m.has("axes")) {
    const auto axes = read_axes(diag, m);
    if (!axes) return std::nullopt;
    // the second axis made exactly normal to the first (they may differ from 90 degrees by the
    // orthogonality tolerance): the universal joint's equation e1 . e2 = 0 then holds at t = 0
    const model::Vec3 e1 = axes->at(0);
    const model::Vec3 e2 = (axes->at(1) - axes->at(1).dot(e1) * e1).normalized();
    frame.col(0) = e1;
    frame.col(1) = e2;
    frame.col(2) = e1.cross(e2);
  }
  return frame;
}

}  // namespace

void ModelBuilder::read_joints(const MapView& top) {
  const MapView::Entry* e = top.find("joints");
  if (!e) return;
  const bool linearized =
      type_ && (*type_ == model::AnalysisType::kModal || *type_ == model::AnalysisType::kBuckling);
  if (linearized && e->value.IsSequence() && e->value.size() > 0) {
    diag_.error(top.key_where("joints"),
                "joints are supported by static and dynamic analyses; expected no joints in a " +
                    analysis_word() +
                    " analysis (the linearized analyses do not include joint constraints yet: "
                    "use supports)");
  }
  const std::vector<model::DofFlags> held = model::constrained_components(model_);
  for_each_entry(top, "joints", "joint", "id",
                 [&](const YAML::Node& n, const std::string& c) { read_joint(n, c, held); });
}

void ModelBuilder::read_joint(const YAML::Node& entry, const std::string& context,
                              const std::vector<model::DofFlags>& held) {
  MapView m(diag_, entry, schema_.joint, context);
  m.check_keys();
  bool ok = m.check_required();
  model::Joint joint;
  const auto id = m.id("id");
  const auto word = m.choice("type");
  std::optional<model::JointType> type;
  if (word) type = joint_type(*word);
  if (!type) ok = false;
  const std::array<std::optional<int>, 2> ends = read_node_pair(m, true, ok);
  for (const auto& end : ends) {
    ground_joint_ = ground_joint_ || (end && *end == model::kGround);
  }
  // The keys that only some types take; with a broken type each is read on its own terms.
  const TypeKeys keys = type ? type_keys(*type) : TypeKeys{true, true, true};
  if (type && !check_type_keys(diag_, m, keys, *word)) ok = false;
  if (const auto frame = read_frame(diag_, m, keys)) {
    joint.frame = *frame;
  } else {
    ok = false;
  }
  if (keys.driven) {
    joint.drive = read_expression(m, "drive");
    if (m.has("drive") && !joint.drive) ok = false;
    joint.spring = read_spring(diag_, schema_.joint_spring, m);
    if (m.has("spring") && !joint.spring) ok = false;
  }
  const auto at = m.vector3("at");
  if (m.has("at") && !at) ok = false;
  if (ends[0] && ends[1] && *ends[0] == *ends[1]) {
    diag_.error(m.value_where("nodes"),
                context + " joins " +
                    (*ends[0] == model::kGround ? std::string("the ground")
                                                : "node '" + model_.nodes[*ends[0]].id + "'") +
                    " to itself; expected two different nodes, or a node and ground");
    ok = false;
  }
  if (!id) return;
  const int index = ok ? static_cast<int>(model_.joints.size()) : -1;
  if (const IdTable::Info* first = joints_.add(*id, {index, m.where(), ""})) {
    diag_.error(m.value_where("id"), "duplicate joint id '" + *id +
                                         "'; expected unique joint ids (first defined at line " +
                                         std::to_string(first->where.line) + ")");
    return;
  }
  if (!ok || !ends[0] || !ends[1]) return;
  joint.id = *id;
  joint.type = *type;
  joint.node_a = *ends[0];
  joint.node_b = *ends[1];
  const int located = joint.node_a != model::kGround ? joint.node_a : joint.node_b;
  if (at) {
    joint.at = *at;
  } else if (!node_ok_[located]) {
    return;  // its broken position is reported at the node
  } else {
    joint.at = model_.nodes[located].position;
  }
  if (joint.drive) check_drive_is_free(m, joint, held);
  model_.joints.push_back(std::move(joint));
}

std::string ModelBuilder::holder_text(int node, int first,
                                      const std::vector<int>& components) const {
  if (node == model::kGround) return "the ground";
  bool support = false, prescribed = false;
  for (int c : components) {
    (supported_[node][first + c] ? support : prescribed) = true;
  }
  const std::string of = " of node '" + model_.nodes[node].id + "'";
  const std::string support_line =
      support ? " (line " + std::to_string(support_where_[node]->line) + ")" : "";
  const std::string prescribed_line =
      prescribed ? " (line " + std::to_string(prescribed_where_[node]->line) + ")" : "";
  if (support && prescribed) {
    return "the support" + support_line + " and the prescribed motion" + prescribed_line + of;
  }
  return support ? "the support" + of + support_line
                 : "the prescribed motion" + of + prescribed_line;
}

void ModelBuilder::check_drive_is_free(const MapView& m, const model::Joint& joint,
                                       const std::vector<model::DofFlags>& held) {
  // A revolute drive turns the two sides about the axis, a prismatic one moves them along it.
  // A side cannot follow when the axis lies in the span of its held components: rx ry rz about
  // the node's initial axes a1 a2 a3 (at t = 0 its current axes), or ux uy uz, global.
  const bool revolute = joint.type == model::JointType::kRevolute;
  const int first = revolute ? 3 : 0;
  const model::Vec3 axis = joint.frame.col(2);
  std::vector<std::string> holders;
  for (const int node : {joint.node_a, joint.node_b}) {
    std::vector<int> needed;  // the components along which the axis has a part
    if (node != model::kGround) {
      const model::Mat3 basis = revolute ? model_.nodes[node].orientation : model::Mat3::Identity();
      const model::Vec3 part = basis.transpose() * axis;
      for (int c = 0; c < 3; ++c) {
        if (std::abs(part(c)) <= kFreePart) continue;
        if (!held[node][first + c]) return;  // this side can follow the drive
        needed.push_back(c);
      }
    }
    holders.push_back(holder_text(node, first, needed));
  }
  const std::string motion = revolute ? "rotation about" : "translation along";
  diag_.error(m.value_where("drive"),
              m.label("drive") + " drives the " + motion + " the joint axis " + vector_text(axis) +
                  ", which is already held on both sides, by " + holders[0] + " and by " +
                  holders[1] +
                  "; expected a drive of a motion that supports and prescribed motion leave "
                  "free on at least one side (free those components, or remove the drive)");
}

}  // namespace flexdyn::io::detail
