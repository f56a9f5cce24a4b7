// Nodes, members (meshed into elements and interior nodes) and beams.

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>

#include "flexdyn/model/mesh.hpp"
#include "model_builder.hpp"
#include "suggest.hpp"

namespace flexdyn::io::detail {
namespace {

/// An orientation matrix is accepted when |R^T R - I| and |det R - 1| stay below this.
constexpr double kOrthonormalTolerance = 1.0e-9;

std::string number_text(double x) {
  std::ostringstream out;
  out.precision(6);
  out << x;
  return out.str();
}

std::string line_text(Where w) {
  return "line " + std::to_string(w.line);
}

/// The rotation nearest to an orthonormal-within-tolerance matrix (its polar factor U V^T),
/// so that node frames are orthonormal to machine precision.
model::Mat3 nearest_rotation(const model::Mat3& m) {
  const Eigen::JacobiSVD<model::Mat3> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

}  // namespace

void ModelBuilder::read_nodes(const MapView& top) {
  for_each_entry(top, "nodes", "node", "id",
                 [this](const YAML::Node& e, const std::string& c) { read_node(e, c); });
}

std::optional<model::Mat3> ModelBuilder::read_orientation(const MapView& node) {
  const auto value = node.map_with_value("orientation", "{axis, angle_deg} or {matrix}");
  if (!value) return std::nullopt;
  MapView m(diag_, *value, schema_.orientation, "the orientation of " + node.context());
  m.check_keys();
  const std::string expected =
      "; expected {axis: [x, y, z], angle_deg: a}, {axis, angle: "
      "radians} or {matrix: [[..], [..], [..]]}";
  if (m.has("matrix")) {
    if (m.has("axis") || m.has("angle") || m.has("angle_deg")) {
      diag_.error(m.where(), "the orientation of " + node.context() +
                                 " gives both a matrix and an axis or angle" + expected);
      return std::nullopt;
    }
    const auto r = m.matrix3("matrix");
    if (!r) return std::nullopt;
    const double error = (r->transpose() * *r - model::Mat3::Identity()).cwiseAbs().maxCoeff();
    if (!(error <= kOrthonormalTolerance)) {
      diag_.error(m.value_where("matrix"),
                  m.label("matrix") + " is not orthonormal (largest entry of R^T R - I is " +
                      number_text(error) +
                      "); expected a rotation matrix whose columns a1 a2 a3 are orthonormal "
                      "within 1e-9");
      return std::nullopt;
    }
    if (r->determinant() < 0.0) {
      diag_.error(m.value_where("matrix"),
                  m.label("matrix") +
                      " is left-handed (determinant -1); expected right-handed "
                      "axes, a3 = a1 x a2");
      return std::nullopt;
    }
    return nearest_rotation(*r);
  }
  const bool deg = m.has("angle_deg");
  const bool rad = m.has("angle");
  if (!m.has("axis") || deg == rad) {
    const std::string what = !m.has("axis") ? "no axis"
                             : deg          ? "both angle_deg and angle"
                                            : "no angle";
    diag_.error(m.where(), "the orientation of " + node.context() + " gives " + what + expected);
    return std::nullopt;
  }
  const auto axis = m.vector3("axis");
  const auto angle = m.number(deg ? "angle_deg" : "angle");
  if (!axis || !angle) return std::nullopt;
  if (axis->norm() == 0.0 || !std::isfinite(axis->norm())) {
    diag_.error(m.value_where("axis"),
                m.label("axis") + " has zero length; expected a nonzero rotation axis");
    return std::nullopt;
  }
  const double radians = deg ? *angle * std::numbers::pi / 180.0 : *angle;
  return Eigen::AngleAxisd(radians, axis->normalized()).toRotationMatrix();
}

void ModelBuilder::read_node(const YAML::Node& entry, const std::string& context) {
  MapView m(diag_, entry, schema_.node, context);
  m.check_keys();
  m.check_required();
  model::Node node;
  const auto position = m.vector3("position");
  if (position) node.position = *position;
  if (const auto r = read_orientation(m)) node.orientation = *r;
  if (const auto v = m.number("mass")) node.mass = *v;
  if (const auto v = m.vector3("inertia")) node.inertia = *v;
  for (const char* key : {"velocity", "angular_velocity"}) {
    if (m.has(key) && is_timeless()) {
      diag_.error(m.key_where(key),
                  m.label(key) + " is an initial condition of a dynamic analysis; expected no " +
                      key + " in a " + analysis_word() + " analysis");
    }
  }
  if (const auto v = m.vector3("velocity")) node.velocity = *v;
  if (const auto v = m.vector3("angular_velocity")) node.angular_velocity = *v;
  const auto id = m.id("id");
  if (!id) return;
  if (*id == kGroundId) {  // still registered below: references to it are not unknown
    diag_.error(m.value_where("id"), m.label("id") +
                                         " is 'ground', the reserved id of the fixed global "
                                         "frame in joints; expected another node id");
  }
  const int index = static_cast<int>(model_.nodes.size());
  if (const IdTable::Info* first = nodes_.add(*id, {index, m.where(), ""})) {
    diag_.error(m.value_where("id"), "duplicate node id '" + *id +
                                         "'; expected unique node ids (first defined at " +
                                         line_text(first->where) + ")");
    return;
  }
  node.id = *id;
  model_.nodes.push_back(node);
  node_ok_.push_back(position.has_value());
}

std::optional<int> ModelBuilder::resolve_section(const MapView& m) {
  if (!sections_given_) return std::nullopt;  // reported once by read_members / read_beams
  const auto id = m.id("section");
  if (!id) return std::nullopt;
  return sections_.resolve(diag_, *id, m.value_where("section"), m.label("section"));
}

namespace {

/// The node of key `key` of `m`, if it names an existing node.
std::optional<int> resolve_node(Diagnostics& diag, const IdTable& nodes, const MapView& m,
                                std::string_view key) {
  const auto id = m.id(key);
  if (!id) return std::nullopt;
  return nodes.resolve(diag, *id, m.value_where(key), m.label(key));
}

/// e2 of a member or beam: absent, or a nonzero direction.
std::optional<model::Vec3> read_e2(Diagnostics& diag, const MapView& m, bool& ok) {
  const auto e2 = m.vector3("e2");
  if (m.has("e2") && !e2) ok = false;
  if (e2 && e2->norm() == 0.0) {
    diag.error(m.value_where("e2"), m.label("e2") + " has zero length; expected a direction");
    ok = false;
    return std::nullopt;
  }
  return e2;
}

void report_missing_sections(Diagnostics& diag, const MapView& top, std::string_view key,
                             bool& reported) {
  const auto list = top.find(key);
  if (reported || !list || !list->value.IsSequence() || list->value.size() == 0) return;
  std::string message(1, '\'');
  message.append(key).append(
      "' needs sections but the model has none; expected a 'sections' list at the top level");
  diag.error(top.key_where(key), message);
  reported = true;
}

}  // namespace

void ModelBuilder::read_members(const MapView& top) {
  if (!sections_given_) {
    bool reported = false;  // one message for members and beams together
    report_missing_sections(diag_, top, "members", reported);
    report_missing_sections(diag_, top, "beams", reported);
  }
  for_each_entry(top, "members", "member", "id",
                 [this](const YAML::Node& e, const std::string& c) { read_member(e, c); });
}

void ModelBuilder::read_member(const YAML::Node& entry, const std::string& context) {
  MapView m(diag_, entry, schema_.member, context);
  m.check_keys();
  m.check_required();
  const auto id = m.id("id");
  const auto section = resolve_section(m);
  const auto from = resolve_node(diag_, nodes_, m, "from");
  const auto to = resolve_node(diag_, nodes_, m, "to");
  bool geometry = true;  // false once an input the mesh needs is missing or wrong
  int elements = 1;
  if (m.has("elements")) {
    const auto n = m.integer("elements");
    if (!n) return;  // reported; without the count there are no ids to register
    elements = *n;
  }
  std::optional<model::Vec3> center;
  if (const auto arc = m.map("arc")) {
    MapView a(diag_, *arc, schema_.arc, "the arc of " + context);
    a.check_keys();
    a.check_required();
    center = a.vector3("center");
    if (!center) geometry = false;
  } else if (m.has("arc")) {
    if (!m.has_value("arc")) {
      diag_.error(m.key_where("arc"), m.label("arc") +
                                          " has no value; expected {center: [x, y, "
                                          "z]}");
    }
    geometry = false;
  }
  const auto e2 = read_e2(diag_, m, geometry);
  if (!id) return;
  if (const IdTable::Info* first = members_.add(*id, {0, m.where(), ""})) {
    diag_.error(m.value_where("id"), "duplicate member id '" + *id +
                                         "'; expected unique member ids (first defined at " +
                                         line_text(first->where) + ")");
    return;
  }
  if (element_count_ + elements > kMaxElements) {  // before anything is allocated
    diag_.error(m.value_where("elements"), m.label("elements") + " is " + std::to_string(elements) +
                                               ", which makes the model exceed " +
                                               std::to_string(kMaxElements) +
                                               " elements; expected fewer elements");
    return;
  }
  element_count_ += elements;
  if (!from || !to || *from < 0 || *to < 0 || !node_ok_[*from] || !node_ok_[*to]) {
    geometry = false;
  }
  std::vector<model::Vec3> points;
  std::optional<model::Vec3> normal;
  if (geometry) {
    const model::Vec3& a = model_.nodes[*from].position;
    const model::Vec3& b = model_.nodes[*to].position;
    if (*from == *to || a == b) {
      diag_.error(m.value_where("to"),
                  context + " has zero length: " +
                      (*from == *to ? "it joins node '" + model_.nodes[*from].id + "' to itself"
                                    : "nodes '" + model_.nodes[*from].id + "' and '" +
                                          model_.nodes[*to].id + "' coincide") +
                      "; expected two nodes at distinct positions");
      geometry = false;
    } else if (center) {
      const model::ArcError error = model::check_arc(a, b, *center);
      const std::string arc = "the arc of " + context;
      const Where at = m.value_where("arc");
      switch (error) {
        case model::ArcError::kNone:
          break;
        case model::ArcError::kZeroRadius:
          diag_.error(at, arc +
                              " has its center on an end node; expected a center away from "
                              "both ends");
          break;
        case model::ArcError::kRadiiDiffer:
          diag_.error(at, arc + " has end radii " + number_text((a - *center).norm()) + " and " +
                              number_text((b - *center).norm()) +
                              " (|from - center| and |to - center|); expected equal radii "
                              "(within a relative 1e-9)");
          break;
        case model::ArcError::kCollinear:
          diag_.error(at, arc +
                              " has from, to and center on one line, so its plane is "
                              "undefined; expected a center off the line through from and "
                              "to (an arc below 180 degrees)");
          break;
      }
      if (error != model::ArcError::kNone) {
        geometry = false;
      } else {
        normal = model::arc_normal(a, b, *center);
        points = model::arc_points(a, b, *center, elements);
      }
    } else {
      points = model::line_points(a, b, elements);
    }
  }
  // Interior nodes "<id>/<k>" and elements "<id>:<k>"; ids are registered even when the
  // geometry failed so that later references to them do not cascade into more errors.
  const std::string origin = "member '" + *id + "'";
  std::vector<int> chain(static_cast<std::size_t>(elements) + 1, -1);
  chain.front() = from.value_or(-1);
  chain.back() = to.value_or(-1);
  for (int k = 1; k < elements; ++k) {
    const std::string node_id = *id + "/" + std::to_string(k);
    const int index = geometry ? static_cast<int>(model_.nodes.size()) : -1;
    if (const IdTable::Info* first = nodes_.add(node_id, {index, m.where(), origin})) {
      diag_.error(m.value_where("id"),
                  "interior node '" + node_id + "' of " + context + " clashes with node '" +
                      node_id + "' (" + line_text(first->where) +
                      "); expected node ids other than the generated '<member>/<k>'");
      geometry = false;
      continue;
    }
    if (index < 0) continue;
    model::Node node;
    node.id = node_id;
    node.position = points[static_cast<std::size_t>(k)];
    node.generated = true;
    model_.nodes.push_back(node);
    node_ok_.push_back(true);
    chain[static_cast<std::size_t>(k)] = index;
  }
  std::vector<int>& indices = member_elements_[*id];
  bool frame_reported = false;
  for (int k = 1; k <= elements; ++k) {
    const std::string element_id = *id + ":" + std::to_string(k);
    const int index = geometry ? static_cast<int>(model_.elements.size()) : -1;
    if (const IdTable::Info* first = elements_.add(element_id, {index, m.where(), origin})) {
      diag_.error(m.value_where("id"), "element '" + element_id + "' of " + context +
                                           " clashes with element '" + element_id + "' (" +
                                           line_text(first->where) +
                                           "); expected unique element ids");
      continue;
    }
    indices.push_back(index);
    if (index < 0) continue;
    const model::Vec3& xi = points[static_cast<std::size_t>(k) - 1];
    const model::Vec3& xj = points[static_cast<std::size_t>(k)];
    model::Element element;
    element.id = element_id;
    element.node_i = chain[static_cast<std::size_t>(k) - 1];
    element.node_j = chain[static_cast<std::size_t>(k)];
    element.section = section.value_or(-1);
    element.length = (xj - xi).norm();
    if (!(element.length > 0.0) || !std::isfinite(element.length)) {
      diag_.error(m.value_where("elements"),
                  "element '" + element_id + "' of " + context +
                      " has zero length; expected fewer elements or a longer member");
      geometry = false;
      continue;
    }
    const model::Vec3 e1 = (xj - xi) / element.length;
    const auto frame = model::section_frame(xi, xj, e2 ? *e2 : model::default_e2(e1, normal));
    if (!frame) {
      if (!frame_reported) {
        diag_.error(m.value_where("e2"), m.label("e2") + " is parallel to the axis of element '" +
                                             element_id +
                                             "'; expected a direction off the element axis");
      }
      frame_reported = true;
      continue;
    }
    element.frame = *frame;
    model_.elements.push_back(element);
  }
}

std::array<std::optional<int>, 2> ModelBuilder::read_node_pair(const MapView& m, bool ground,
                                                               bool& ok) {
  std::array<std::optional<int>, 2> ends;
  const MapView::Entry* e = m.find("nodes");
  if (!e) return ends;
  const std::string also = ground ? kGroundId : "";
  if (!e->value.IsSequence() || e->value.size() != 2) {
    diag_.error(m.value_where("nodes"), m.label("nodes") + " is " + describe(e->value) +
                                            "; expected a list of 2 node ids" +
                                            (ground ? " (or ground)" : ""));
    ok = false;
    return ends;
  }
  for (std::size_t i = 0; i < 2; ++i) {
    const YAML::Node n = e->value[i];
    const std::string label = "entry " + std::to_string(i + 1) + " of " + m.label("nodes");
    const auto node_id = read_id(diag_, n, where_of(n), label);
    if (!node_id) continue;
    if (ground && *node_id == kGroundId) {
      ends[i] = model::kGround;
      continue;
    }
    const auto index = nodes_.resolve(diag_, *node_id, where_of(n), label, also);
    if (index && *index >= 0) ends[i] = index;  // -1: a node of a broken member
  }
  return ends;
}

void ModelBuilder::read_beams(const MapView& top) {
  for_each_entry(top, "beams", "beam", "id",
                 [this](const YAML::Node& e, const std::string& c) { read_beam(e, c); });
}

void ModelBuilder::read_beam(const YAML::Node& entry, const std::string& context) {
  MapView m(diag_, entry, schema_.beam, context);
  m.check_keys();
  m.check_required();
  const auto id = m.id("id");
  const auto section = resolve_section(m);
  bool ok = true;
  const auto e2 = read_e2(diag_, m, ok);
  const std::array<std::optional<int>, 2> ends = read_node_pair(m, false, ok);
  if (!id) return;
  if (element_count_ + 1 > kMaxElements) {
    diag_.error(m.where(), context + " makes the model exceed " + std::to_string(kMaxElements) +
                               " elements; expected fewer elements");
    return;
  }
  ++element_count_;
  const int index = static_cast<int>(model_.elements.size());
  if (const IdTable::Info* first = elements_.add(*id, {index, m.where(), ""})) {
    diag_.error(m.value_where("id"),
                "duplicate element id '" + *id + "'; expected unique element ids (first " +
                    (first->origin.empty() ? "defined" : "generated by " + first->origin) + " at " +
                    line_text(first->where) + ")");
    return;
  }
  if (!ok || !ends[0] || !ends[1] || !node_ok_[*ends[0]] || !node_ok_[*ends[1]]) {
    return;
  }
  const model::Node& ni = model_.nodes[*ends[0]];
  const model::Node& nj = model_.nodes[*ends[1]];
  if (*ends[0] == *ends[1] || ni.position == nj.position) {
    diag_.error(m.value_where("nodes"),
                context + " has zero length: " +
                    (*ends[0] == *ends[1] ? "it joins node '" + ni.id + "' to itself"
                                          : "nodes '" + ni.id + "' and '" + nj.id + "' coincide") +
                    "; expected two nodes at distinct positions");
    return;
  }
  model::Element element;
  element.id = *id;
  element.node_i = *ends[0];
  element.node_j = *ends[1];
  element.section = section.value_or(-1);
  element.length = (nj.position - ni.position).norm();
  const model::Vec3 e1 = (nj.position - ni.position) / element.length;
  const auto frame = model::section_frame(ni.position, nj.position,
                                          e2 ? *e2 : model::default_e2(e1, std::nullopt));
  if (!frame) {
    diag_.error(m.value_where("e2"), m.label("e2") +
                                         " is parallel to the beam axis; expected a "
                                         "direction off the beam axis");
    return;
  }
  element.frame = *frame;
  model_.elements.push_back(element);
}

}  // namespace flexdyn::io::detail
