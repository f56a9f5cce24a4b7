// Supports, prescribed motion and loads: what holds and what drives the structure.

#include <algorithm>

#include "flexdyn/io/time_function.hpp"
#include "model_builder.hpp"
#include "suggest.hpp"

namespace flexdyn::io::detail {
namespace {

std::string line_text(Where w) {
  return "line " + std::to_string(w.line);
}

const std::string kFixExpected =
    "; expected all, translations, rotations or a list of ux uy uz rx ry rz";

const std::string kExpressionExpected =
    "; expected an expression in t (constants pi and e; + - * / ^ and comparisons; c ? a : b; "
    "sin cos tan asin acos atan exp log sqrt abs min max) or a number";

std::optional<int> component_index(const std::string& name) {
  const auto& names = schema::component_names();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) return std::nullopt;
  return static_cast<int>(it - names.begin());
}

std::optional<int> resolve_node(Diagnostics& diag, const IdTable& nodes, const MapView& m) {
  const auto id = m.id("node");
  if (!id) return std::nullopt;
  const auto index = nodes.resolve(diag, *id, m.value_where("node"), m.label("node"));
  if (!index || *index < 0) return std::nullopt;  // -1: a node of a broken member
  return index;
}

}  // namespace

void ModelBuilder::read_supports(const MapView& top) {
  support_where_.assign(model_.nodes.size(), std::nullopt);
  supported_.assign(model_.nodes.size(), model::DofFlags{});
  for_each_entry(top, "supports", "support", "node",
                 [this](const YAML::Node& e, const std::string& c) { read_support(e, c); });
}

std::optional<model::DofFlags> ModelBuilder::read_fix(const MapView& m) {
  const MapView::Entry* e = m.find("fix");
  if (!e) return std::nullopt;
  model::DofFlags flags{};
  const YAML::Node& v = e->value;
  if (v.IsScalar()) {
    const std::string& word = v.Scalar();
    if (word == "all" || word == "translations" || word == "rotations") {
      for (int c = 0; c < 6; ++c) {
        flags[c] = word == "all" || (word == "translations") == (c < 3);
      }
      return flags;
    }
    if (const auto c = component_index(word)) {  // a single component without brackets
      flags[*c] = true;
      return flags;
    }
    std::vector<std::string> words{"all", "translations", "rotations"};
    for (const std::string& c : schema::component_names()) words.push_back(c);
    diag_.error(m.value_where("fix"),
                m.label("fix") + " is " + describe(v) + kFixExpected + did_you_mean(word, words));
    return std::nullopt;
  }
  if (!v.IsSequence() || v.size() == 0) {
    diag_.error(m.value_where("fix"), m.label("fix") + " is " + describe(v) + kFixExpected);
    return std::nullopt;
  }
  bool ok = true;
  for (const YAML::Node& entry : v) {
    const std::optional<int> c = entry.IsScalar() ? component_index(entry.Scalar()) : std::nullopt;
    if (!c) {
      const std::string suggestion =
          entry.IsScalar() ? did_you_mean(entry.Scalar(), schema::component_names()) : "";
      diag_.error(where_of(entry), "component " + describe(entry) + " in " + m.label("fix") +
                                       " is unknown; expected one of ux, uy, uz, rx, ry, rz" +
                                       suggestion);
      ok = false;
    } else if (flags[*c]) {
      diag_.error(where_of(entry), "component '" + entry.Scalar() + "' in " + m.label("fix") +
                                       " is listed twice; expected each component once");
      ok = false;
    } else {
      flags[*c] = true;
    }
  }
  return ok ? std::optional<model::DofFlags>(flags) : std::nullopt;
}

void ModelBuilder::read_support(const YAML::Node& entry, const std::string& context) {
  ++support_entries_;
  MapView m(diag_, entry, schema_.support, context);
  m.check_keys();
  m.check_required();
  const auto node = resolve_node(diag_, nodes_, m);
  const auto fix = read_fix(m);
  if (!node) return;
  if (const auto& first = support_where_[*node]) {
    diag_.error(m.value_where("node"), "node '" + model_.nodes[*node].id +
                                           "' already has a support at " + line_text(*first) +
                                           "; expected one support entry per node (list all "
                                           "its components in one fix)");
    return;
  }
  support_where_[*node] = m.where();
  if (!fix) return;
  supported_[*node] = *fix;
  model_.supports.push_back(model::Support{*node, *fix});
}

std::optional<model::TimeFunction> ModelBuilder::read_expression(const MapView& m,
                                                                 std::string_view key) {
  const MapView::Entry* e = m.find(key);
  if (!e) return std::nullopt;
  if (!e->value.IsScalar()) {
    diag_.error(m.value_where(key),
                m.label(key) + " is " + describe(e->value) + kExpressionExpected);
    return std::nullopt;
  }
  TimeFunctionParse parsed = parse_time_function(e->value.Scalar());
  if (!parsed.function) {
    diag_.error(m.value_where(key), m.label(key) + " is " + describe(e->value) +
                                        ", not a valid expression (" + parsed.error + ")" +
                                        kExpressionExpected);
    return std::nullopt;
  }
  return std::move(parsed.function);
}

void ModelBuilder::read_prescribed(const MapView& top) {
  prescribed_where_.assign(model_.nodes.size(), std::nullopt);
  const MapView::Entry* e = top.find("prescribed");
  if (e && is_timeless() && e->value.IsSequence() && e->value.size() > 0) {
    diag_.error(top.key_where("prescribed"),
                "prescribed motion needs a dynamic analysis; expected supports (fixed "
                "components) in a " +
                    analysis_word() + " analysis");
  }
  for_each_entry(
      top, "prescribed", "prescribed motion", "node",
      [this](const YAML::Node& n, const std::string& c) { read_prescribed_entry(n, c); });
}

void ModelBuilder::read_prescribed_entry(const YAML::Node& entry, const std::string& context) {
  MapView m(diag_, entry, schema_.prescribed, context);
  m.check_keys();
  m.check_required();
  const auto node = resolve_node(diag_, nodes_, m);
  model::Prescribed p;
  bool ok = true;
  if (!m.has("rotation") && !m.has("displacement")) {
    diag_.error(m.where(), context +
                               " gives neither rotation nor displacement; expected at "
                               "least one of them");
    ok = false;
  }
  if (const auto value = m.map("rotation")) {
    MapView r(diag_, *value, schema_.prescribed_rotation, "the rotation of " + context);
    r.check_keys();
    ok = r.check_required() && ok;
    const auto axis = r.vector3("axis");
    auto angle = read_expression(r, "angle");
    if (axis && axis->norm() == 0.0) {
      diag_.error(r.value_where("axis"),
                  r.label("axis") + " has zero length; expected a nonzero rotation axis");
      ok = false;
    } else if (axis && angle) {
      p.rotation = model::PrescribedRotation{axis->normalized(), std::move(*angle)};
    } else {
      ok = false;
    }
  } else if (m.has("rotation")) {
    diag_.error(m.key_where("rotation"), m.label("rotation") +
                                             " has no value; expected {axis, "
                                             "angle}");
    ok = false;
  }
  if (const auto value = m.map("displacement")) {
    MapView d(diag_, *value, schema_.prescribed_displacement, "the displacement of " + context);
    d.check_keys();
    const auto& names = schema::component_names();
    bool any = false;
    for (int c = 0; c < 3; ++c) {
      if (!d.has(names[c])) continue;
      any = true;
      if (auto f = read_expression(d, names[c])) {
        p.displacement[c] = std::move(*f);
      } else {
        ok = false;
      }
    }
    if (!any) {
      diag_.error(d.where(), "the displacement of " + context +
                                 " gives no component; expected at least one of ux, uy, uz");
      ok = false;
    }
  } else if (m.has("displacement")) {
    diag_.error(m.key_where("displacement"),
                m.label("displacement") + " has no value; expected {ux, uy, uz} (any of them)");
    ok = false;
  }
  if (!node) return;
  if (const auto& first = prescribed_where_[*node]) {
    diag_.error(m.value_where("node"),
                "node '" + model_.nodes[*node].id + "' already has prescribed motion at " +
                    line_text(*first) + "; expected one prescribed entry per node");
    return;
  }
  prescribed_where_[*node] = m.where();
  if (!ok) return;
  p.node = *node;
  const auto& names = schema::component_names();
  for (int c = 0; c < 6; ++c) {
    const bool prescribed = c < 3 ? p.displacement[c].has_value() : p.rotation.has_value();
    if (prescribed && supported_[*node][c]) {
      diag_.error(m.where(), "component " + names[c] + " of node '" + model_.nodes[*node].id +
                                 "' is both supported (" + line_text(*support_where_[*node]) +
                                 ") and prescribed; expected each component either supported "
                                 "or prescribed");
      ok = false;
    }
  }
  if (ok) model_.prescribed.push_back(std::move(p));
}

void ModelBuilder::read_loads(const MapView& top) {
  for_each_entry(top, "loads", "load", "node",
                 [this](const YAML::Node& e, const std::string& c) { read_load(e, c); });
}

void ModelBuilder::read_load(const YAML::Node& entry, const std::string& context) {
  MapView m(diag_, entry, schema_.load, context);
  m.check_keys();
  m.check_required();
  const auto node = resolve_node(diag_, nodes_, m);
  model::Load load;
  if (const auto v = m.vector3("force")) load.force = *v;
  if (const auto v = m.vector3("moment")) load.moment = *v;
  if (const auto v = m.choice("frame")) {
    load.frame = *v == "global" ? model::LoadFrame::kGlobal : model::LoadFrame::kNode;
  }
  // MODEL_FORMAT.md: "scale: dynamic: time function multiplying the load; static: the load
  // factor of the load step multiplies it" -- a static analysis accepts (and validates) the
  // expression, and scales the load by the load factor alone.
  if (auto f = read_expression(m, "scale")) load.scale = std::move(*f);
  if (!node) return;
  load.node = *node;
  model_.loads.push_back(std::move(load));
}

}  // namespace flexdyn::io::detail
