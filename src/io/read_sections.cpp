// Sections: explicit stiffness and inertia, or derived from material and shape.

#include <cmath>

#include "flexdyn/model/section_properties.hpp"
#include "model_builder.hpp"
#include "suggest.hpp"

namespace flexdyn::io::detail {
namespace {

struct SectionField {
  const char* key;
  double model::Section::*member;
  bool stiffness;  // must be > 0; otherwise an inertia, >= 0
};

constexpr SectionField kSectionFields[] = {
    {"EA", &model::Section::EA, true},        {"GA2", &model::Section::GA2, true},
    {"GA3", &model::Section::GA3, true},      {"GJ", &model::Section::GJ, true},
    {"EI2", &model::Section::EI2, true},      {"EI3", &model::Section::EI3, true},
    {"rhoA", &model::Section::rhoA, false},   {"rhoJ", &model::Section::rhoJ, false},
    {"rhoI2", &model::Section::rhoI2, false}, {"rhoI3", &model::Section::rhoI3, false},
};

std::optional<model::Material> read_material(Diagnostics& diag, const schema::Schema& schema,
                                             const YAML::Node& node, const std::string& owner) {
  MapView m(diag, node, schema.material, "the material of " + owner);
  m.check_keys();
  m.check_required();
  model::Material material;
  bool ok = true;
  if (const auto v = m.number("E")) {
    material.E = *v;
  } else {
    ok = false;  // missing (reported by check_required) or wrong (reported by number)
  }
  if (const auto v = m.number("rho")) {
    material.rho = *v;
  } else if (m.has("rho")) {
    ok = false;
  }
  if (m.has("nu") && m.has("G")) {
    diag.error(m.key_where("G"), "the material of " + owner +
                                     " gives both nu and G; expected one of them (G = E / (2 (1 "
                                     "+ nu)) follows from the other)");
    return std::nullopt;
  }
  if (!m.has("nu") && !m.has("G")) {
    diag.error(m.where(),
               "the material of " + owner + " gives neither nu nor G; expected one of them");
    return std::nullopt;
  }
  material.nu = m.number("nu");
  material.G = m.number("G");
  if (!material.nu && !material.G) ok = false;
  return ok ? std::optional<model::Material>(material) : std::nullopt;
}

std::optional<model::Shape> read_shape(Diagnostics& diag, const schema::Schema& schema,
                                       const YAML::Node& node, const std::string& owner) {
  MapView m(diag, node, schema.shape, "the shape of " + owner);
  m.check_keys();
  std::vector<std::string> given;
  for (const std::string& k : schema.shape.names()) {
    if (m.has(k)) given.push_back(k);
  }
  if (given.size() != 1) {
    diag.error(m.where(), "the shape of " + owner + " gives " +
                              (given.empty() ? std::string("no shape") : join(given, "and")) +
                              "; expected exactly one of circle, rectangle, tube");
    return std::nullopt;
  }
  const std::string& kind = given.front();
  const auto sub = m.map(kind);
  if (!sub) {
    if (!m.has_value(kind)) {
      diag.error(m.key_where(kind), m.label(kind) + " has no value; expected a map");
    }
    return std::nullopt;
  }
  const schema::Table& table = kind == "circle"      ? schema.circle
                               : kind == "rectangle" ? schema.rectangle
                                                     : schema.tube;
  MapView s(diag, *sub, table, "the " + kind + " of " + owner);
  s.check_keys();
  if (!s.check_required()) return std::nullopt;
  if (kind == "circle") {
    const auto r = s.number("radius");
    return r ? std::optional<model::Shape>(model::Circle{*r}) : std::nullopt;
  }
  if (kind == "rectangle") {
    const auto b = s.number("width");
    const auto h = s.number("height");
    return b && h ? std::optional<model::Shape>(model::Rectangle{*b, *h}) : std::nullopt;
  }
  const auto ro = s.number("outer_radius");
  const auto ri = s.number("inner_radius");
  if (!ro || !ri) return std::nullopt;
  if (*ri >= *ro) {
    diag.error(s.value_where("inner_radius"),
               s.label("inner_radius") + " is " + s.find("inner_radius")->value.Scalar() +
                   ", not below outer_radius " + s.find("outer_radius")->value.Scalar() +
                   "; expected 0 <= inner_radius < outer_radius");
    return std::nullopt;
  }
  return model::Tube{*ro, *ri};
}

}  // namespace

void ModelBuilder::read_sections(const MapView& top) {
  sections_given_ = top.has("sections");
  for_each_entry(top, "sections", "section", "id",
                 [this](const YAML::Node& e, const std::string& c) { read_section(e, c); });
}

std::optional<model::Section> ModelBuilder::read_derived_section(const MapView& m) {
  const bool material_given = m.has_value("material");
  const bool shape_given = m.has_value("shape");
  if (material_given != shape_given) {
    const char* given = material_given ? "material" : "shape";
    const char* missing = material_given ? "shape" : "material";
    diag_.error(m.key_where(given), m.context() + " gives a " + given + " but no " + missing +
                                        "; expected both material and shape, or the stiffnesses "
                                        "EA GA2 GA3 GJ EI2 EI3 without them");
    return std::nullopt;
  }
  const auto material_node = m.map("material");
  const auto shape_node = m.map("shape");
  if (!material_node || !shape_node) return std::nullopt;
  const auto material = read_material(diag_, schema_, *material_node, m.context());
  const auto shape = read_shape(diag_, schema_, *shape_node, m.context());
  const auto shear_factor = m.number("shear_factor");
  if (!material || !shape || (m.has("shear_factor") && !shear_factor)) return std::nullopt;
  model::Section s = model::derive_section(*material, *shape, shear_factor);
  // Tiny or huge dimensions can underflow or overflow the derived values.
  bool ok = true;
  for (const SectionField& f : kSectionFields) {
    const double value = s.*f.member;
    if (m.has(f.key)) continue;  // overridden below
    if (!std::isfinite(value) || (f.stiffness && !(value > 0.0))) {
      diag_.error(m.where(), "the derived " + std::string(f.key) + " of " + m.context() + " is " +
                                 std::to_string(value) + "; expected a finite value" +
                                 (f.stiffness ? " > 0" : "") + " (check the material and shape)");
      ok = false;
    }
  }
  return ok ? std::optional<model::Section>(s) : std::nullopt;
}

void ModelBuilder::read_section(const YAML::Node& entry, const std::string& context) {
  MapView m(diag_, entry, schema_.section, context);
  m.check_keys();
  m.check_required();
  const auto id = m.id("id");
  bool added = false;
  if (id) {
    const int index = static_cast<int>(model_.sections.size());
    if (const IdTable::Info* first = sections_.add(*id, {index, m.where(), ""})) {
      diag_.error(m.value_where("id"), "duplicate section id '" + *id +
                                           "'; expected unique section ids (first defined at "
                                           "line " +
                                           std::to_string(first->where.line) + ")");
    } else {
      added = true;
    }
  }
  const bool derived = m.has("material") || m.has("shape");
  if (m.has("shear_factor") && !derived) {
    diag_.error(m.key_where("shear_factor"),
                m.label("shear_factor") +
                    " applies to a section derived from material and shape; expected material "
                    "and shape beside it, or GA2 and GA3 without it");
  }
  model::Section section;
  if (derived) {
    if (const auto s = read_derived_section(m)) section = *s;
  } else {
    std::vector<std::string> missing;
    for (const SectionField& f : kSectionFields) {
      if (f.stiffness && !m.has(f.key)) missing.push_back(f.key);
    }
    if (!missing.empty()) {
      diag_.error(m.where(), context + " lacks " + join(missing, "and") +
                                 "; expected all of EA, GA2, GA3, GJ, EI2, EI3, or a material "
                                 "and a shape to derive them from");
    }
  }
  for (const SectionField& f : kSectionFields) {
    if (const auto v = m.number(f.key)) section.*f.member = *v;
  }
  if (added) {
    section.id = *id;
    model_.sections.push_back(section);
  }
}

}  // namespace flexdyn::io::detail
