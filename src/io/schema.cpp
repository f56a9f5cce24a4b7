#include "schema.hpp"

#include <cmath>

#include "flexdyn/io/model_reader.hpp"
#include "flexdyn/model/model.hpp"

namespace flexdyn::io::schema {
namespace {

std::string number_text(double x) {
  std::string s = std::to_string(x);
  // Trim the zeros std::to_string leaves: 0.500000 -> 0.5, 1.000000 -> 1.
  s.erase(s.find_last_not_of('0') + 1);
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

Key req(std::string name, Kind kind, std::string description, Range range = {}) {
  return Key{std::move(name), kind, true, "", range, {}, std::move(description)};
}
Key opt(std::string name, Kind kind, std::string default_value, std::string description,
        Range range = {}) {
  return Key{std::move(name),       kind, false, std::move(default_value), range, {},
             std::move(description)};
}
Key choice(std::string name, std::vector<std::string> choices, bool required,
           std::string default_value, std::string description) {
  return Key{std::move(name),    Kind::kChoice,         required, std::move(default_value), {},
             std::move(choices), std::move(description)};
}

Schema build() {
  Schema s;
  s.top = {"the top level",
           {opt("title", Kind::kText, "", "free text"),
            req("analysis", Kind::kMap, "the analysis: static, dynamic, modal or buckling"),
            opt("rotations", Kind::kMap, "", "rotation parameters of the state"),
            opt("formulation", Kind::kMap, "", "element kinematics and inertia variants"),
            opt("gravity", Kind::kVector3, "[0, 0, 0]", "acceleration acting on every lumped mass"),
            opt("sections", Kind::kList, "", "beam cross-sections; required if members or beams"),
            req("nodes", Kind::kList, "the nodes"),
            opt("members", Kind::kList, "", "straight or arc members divided into elements"),
            opt("beams", Kind::kList, "", "single elements between two nodes"),
            opt("supports", Kind::kList, "", "fixed components of nodes"),
            opt("prescribed", Kind::kList, "", "prescribed motion (dynamic analysis only)"),
            opt("loads", Kind::kList, "", "nodal forces and moments"),
            opt("joints", Kind::kList, "", "ideal joints between two nodes, or a node and ground"),
            opt("output", Kind::kMap, "", "what to write")}};
  const Key type =
      choice("type", {"static", "dynamic", "modal", "buckling"}, true, "", "the analysis type");
  // The static solver's keys; modal and buckling analyses use them for their static solves.
  const std::vector<Key> static_keys{
      opt("steps", Kind::kInteger, "1", "load increments; load factor 1/steps ... 1", at_least(1)),
      choice("solver", {"newton", "levenberg-marquardt"}, false, "newton",
             "nonlinear solver of each load step"),
      opt("tolerance", Kind::kNumber, "1e-10", "convergence tolerance on the scaled residual",
          positive()),
      opt("max_iterations", Kind::kInteger, "100", "iterations per load step", at_least(1))};
  const auto with_static_keys = [&](std::vector<Key> keys) {
    keys.insert(keys.end(), static_keys.begin(), static_keys.end());
    return keys;
  };
  s.static_analysis = {"static analysis", with_static_keys({type})};
  // Modal and buckling: the type, how many modes (of `what`), their own keys, the static keys.
  const auto linearized = [&](std::string name, int modes, const std::string& what,
                              std::vector<Key> own) {
    std::vector<Key> keys{
        type, opt("modes", Kind::kInteger, std::to_string(modes),
                  "how many of the lowest " + what + " (at most the free dofs)", at_least(1))};
    keys.insert(keys.end(), own.begin(), own.end());
    return Table{std::move(name), with_static_keys(std::move(keys))};
  };
  s.modal_analysis = linearized(
      "modal analysis", model::kDefaultModalModes, "modes",
      {choice("about", {"reference", "static"}, false, "reference",
              "the state linearized about: the unloaded reference, or the static equilibrium "
              "under the loads"),
       opt("spin", Kind::kMap, "",
           "steady spin about a fixed axis {axis, center, rates}: one set of modes per rate")});
  s.buckling_analysis = linearized(
      "buckling analysis", model::kDefaultBucklingModes, "load factors",
      {choice("method", {"linear", "nonlinear"}, false, "linear",
              "linear: (K0 + lambda K1) phi = 0 about the reference; nonlinear: where the "
              "tangent along the static path turns singular")});
  s.spin = {"spin",
            {req("axis", Kind::kVector3, "the fixed spin axis, global (normalised; not zero)"),
             opt("center", Kind::kVector3, "[0, 0, 0]", "a point of the spin axis"),
             req("rates", Kind::kNumberList,
                 "spin rates in rad per time unit, one set of modes each", non_negative())}};
  s.dynamic_analysis = {
      "dynamic analysis",
      {type, req("t_end", Kind::kNumber, "end time", positive()),
       choice("integrator", {"verner", "esdirk", "auto"}, false, "verner",
              "verner: explicit Runge-Kutta-Verner 6(5); esdirk: L-stable implicit Runge-Kutta "
              "4(3) for stiff models; auto: chosen from the model (the implicit one with adaptive "
              "steps)"),
       opt("rtol", Kind::kNumber, "1e-6", "relative error tolerance", positive()),
       opt("atol", Kind::kNumber, "1e-9", "absolute error tolerance", positive()),
       opt("max_step", Kind::kNumber, "", "largest time step (unlimited if absent)", positive()),
       opt("step", Kind::kNumber, "",
           "fixed time step without error control (adaptive steps if absent)", positive()),
       opt("max_steps", Kind::kInteger, std::to_string(model::kDefaultMaxSteps),
           "integrator steps before the run stops as failed", at_least(1))}};
  s.rotations = {"rotations",
                 {choice("parameters", {"rodrigues", "euler", "switching"}, false, "rodrigues",
                         "rotation parameters of the state vector")}};
  s.formulation = {
      "formulation",
      {choice("kinematics", {"relative", "paper"}, false, "relative", "element kinematics"),
       choice("inertia", {"conserving", "paper"}, false, "conserving", "beam rotary inertia"),
       choice("rotary_inertia", {"paper", "section"}, false, "paper",
              "lumped beam rotary inertia: the section's plus rhoA l0^3/12 (eq 63), or the "
              "section's alone")}};
  s.section = {
      "section",
      {req("id", Kind::kId, "section id, unique among sections"),
       opt("EA", Kind::kNumber, "derived", "axial stiffness", positive()),
       opt("GA2", Kind::kNumber, "derived", "shear stiffness along section axis 2", positive()),
       opt("GA3", Kind::kNumber, "derived", "shear stiffness along section axis 3", positive()),
       opt("GJ", Kind::kNumber, "derived", "torsional stiffness", positive()),
       opt("EI2", Kind::kNumber, "derived", "bending stiffness about section axis 2", positive()),
       opt("EI3", Kind::kNumber, "derived", "bending stiffness about section axis 3", positive()),
       opt("rhoA", Kind::kNumber, "0 or derived", "mass per unit length", non_negative()),
       opt("rhoJ", Kind::kNumber, "0 or derived", "polar mass moment of inertia per length",
           non_negative()),
       opt("rhoI2", Kind::kNumber, "0 or derived", "rotary inertia per length about axis 2",
           non_negative()),
       opt("rhoI3", Kind::kNumber, "0 or derived", "rotary inertia per length about axis 3",
           non_negative()),
       opt("material", Kind::kMap, "", "isotropic material, together with shape"),
       opt("shape", Kind::kMap, "", "cross-section shape, together with material"),
       opt("shear_factor", Kind::kNumber, "Cowper", "shear correction factor k of GA = k G A",
           positive())}};
  s.material = {
      "material",
      {req("E", Kind::kNumber, "Young's modulus", positive()),
       opt("nu", Kind::kNumber, "", "Poisson's ratio (or give G)", open_interval(-1.0, 0.5)),
       opt("G", Kind::kNumber, "", "shear modulus (or give nu)", positive()),
       opt("rho", Kind::kNumber, "0", "density", non_negative())}};
  s.shape = {"shape",
             {opt("circle", Kind::kMap, "", "solid circle {radius}"),
              opt("rectangle", Kind::kMap, "", "solid rectangle {width, height}"),
              opt("tube", Kind::kMap, "", "circular tube {outer_radius, inner_radius}")}};
  s.circle = {"circle", {req("radius", Kind::kNumber, "radius", positive())}};
  s.rectangle = {"rectangle",
                 {req("width", Kind::kNumber, "side along section axis 2", positive()),
                  req("height", Kind::kNumber, "side along section axis 3", positive())}};
  s.tube = {
      "tube",
      {req("outer_radius", Kind::kNumber, "outer radius", positive()),
       req("inner_radius", Kind::kNumber, "inner radius, below outer_radius", non_negative())}};
  s.node = {"node",
            {req("id", Kind::kId, "node id, unique among nodes"),
             req("position", Kind::kVector3, "initial position, global components"),
             opt("orientation", Kind::kMap, "global axes", "initial node axes a1 a2 a3"),
             opt("mass", Kind::kNumber, "0", "point mass", non_negative()),
             opt("inertia", Kind::kVector3, "[0, 0, 0]", "principal moments about a1 a2 a3",
                 non_negative()),
             opt("velocity", Kind::kVector3, "[0, 0, 0]",
                 "initial velocity, global (dynamic analysis only)"),
             opt("angular_velocity", Kind::kVector3, "[0, 0, 0]",
                 "initial angular velocity, node axes (dynamic analysis only)")}};
  s.orientation = {
      "orientation",
      {opt("axis", Kind::kVector3, "", "rotation axis from the global axes (with an angle)"),
       opt("angle_deg", Kind::kNumber, "", "rotation angle in degrees (or angle)"),
       opt("angle", Kind::kNumber, "", "rotation angle in radians (or angle_deg)"),
       opt("matrix", Kind::kMatrix3, "", "rows of the matrix whose columns are a1 a2 a3")}};
  s.member = {"member",
              {req("id", Kind::kId, "member id, unique among members"),
               req("section", Kind::kId, "section id"), req("from", Kind::kId, "first end node id"),
               req("to", Kind::kId, "second end node id"),
               opt("elements", Kind::kInteger, "1", "number of equal elements", at_least(1)),
               opt("arc", Kind::kMap, "", "circular arc {center} instead of a straight line"),
               opt("e2", Kind::kVector3, "see docs", "approximate direction of section axis 2")}};
  s.arc = {"arc", {req("center", Kind::kVector3, "center of the circle")}};
  s.beam = {
      "beam",
      {req("id", Kind::kId, "beam id, unique among element ids"),
       req("nodes", Kind::kIdList, "the two node ids"), req("section", Kind::kId, "section id"),
       opt("e2", Kind::kVector3, "see docs", "approximate direction of section axis 2")}};
  Key fix = req("fix", Kind::kFix, "all | translations | rotations | list of ux uy uz rx ry rz");
  fix.choices = {"all", "translations", "rotations"};
  s.support = {"support", {req("node", Kind::kId, "node id"), fix}};
  s.prescribed = {"prescribed motion",
                  {req("node", Kind::kId, "node id"),
                   opt("rotation", Kind::kMap, "", "rotation {axis, angle} about a fixed axis"),
                   opt("displacement", Kind::kMap, "", "displacement {ux, uy, uz}")}};
  s.prescribed_rotation = {
      "prescribed rotation",
      {req("axis", Kind::kVector3, "fixed global axis (normalised)"),
       req("angle", Kind::kExpression, "angle in radians as a function of t")}};
  s.prescribed_displacement = {"prescribed displacement",
                               {opt("ux", Kind::kExpression, "", "global x displacement(t)"),
                                opt("uy", Kind::kExpression, "", "global y displacement(t)"),
                                opt("uz", Kind::kExpression, "", "global z displacement(t)")}};
  s.load = {"load",
            {req("node", Kind::kId, "node id"), opt("force", Kind::kVector3, "[0, 0, 0]", "force"),
             opt("moment", Kind::kVector3, "[0, 0, 0]", "moment"),
             choice("frame", {"global", "node"}, false, "global",
                    "components in fixed global axes or in the node's current axes"),
             opt("scale", Kind::kExpression, "1",
                 "time function multiplying the load (dynamic analysis only)")}};
  s.joint = {
      "joint",
      {req("id", Kind::kId, "joint id, unique among joints"),
       choice("type", {"rigid", "spherical", "universal", "revolute", "prismatic", "cylindrical"},
              true, "",
              "the relative motion it allows: rigid, spherical, universal, revolute, prismatic "
              "or cylindrical"),
       req("nodes", Kind::kIdList, "the two node ids; ground for the fixed global frame"),
       opt("at", Kind::kVector3, "the first node's position",
           "joint point at t = 0, global (the second node's when the first is ground)"),
       opt("axis", Kind::kVector3, "",
           "revolute, prismatic, cylindrical (required): the joint axis, global at t = 0"),
       opt("axes", Kind::kVector3Pair, "",
           "universal (required): two orthogonal axes at t = 0, turning with the first and the "
           "second node"),
       opt("drive", Kind::kExpression, "",
           "revolute, prismatic: the joint coordinate as a function of t (statics: of the load "
           "factor)"),
       opt("spring", Kind::kMap, "",
           "revolute, prismatic: spring-damper {stiffness, damping, rest} on the joint "
           "coordinate")}};
  s.joint_spring = {
      "joint spring",
      {opt("stiffness", Kind::kNumber, "0",
           "k of the generalized force -k (q - rest) - c dq/dt on the joint coordinate q",
           non_negative()),
       opt("damping", Kind::kNumber, "0", "c of that force", non_negative()),
       opt("rest", Kind::kNumber, "0", "the joint coordinate at which the spring is relaxed")}};
  Key nodes = opt("nodes", Kind::kChoiceOrIds, "all", "all | list of node ids");
  nodes.choices = {"all"};
  Key elements = opt("elements", Kind::kChoiceOrIds, "all", "all | none | list of element ids");
  elements.choices = {"all", "none"};
  s.output = {"output",
              {opt("dir", Kind::kText, "<model file stem>_out", "output directory"),
               opt("every", Kind::kNumber, "t_end/100", "output interval (dynamic analysis only)",
                   positive()),
               nodes, elements, opt("vtk", Kind::kBool, "true", "write ParaView files")}};
  return s;
}

}  // namespace

bool Range::contains(double x) const {
  if (lo && (lo_open ? !(x > *lo) : !(x >= *lo))) return false;
  if (hi && (hi_open ? !(x < *hi) : !(x <= *hi))) return false;
  return true;
}

std::string Range::text() const {
  if (lo && hi) {
    return "in " + std::string(lo_open ? "(" : "[") + number_text(*lo) + ", " + number_text(*hi) +
           (hi_open ? ")" : "]");
  }
  if (lo) return (lo_open ? "> " : ">= ") + number_text(*lo);
  if (hi) return (hi_open ? "< " : "<= ") + number_text(*hi);
  return "";
}

Range positive() {
  return Range{0.0, true, std::nullopt, false};
}
Range non_negative() {
  return Range{0.0, false, std::nullopt, false};
}
Range at_least(double lo) {
  return Range{lo, false, std::nullopt, false};
}
Range open_interval(double lo, double hi) {
  return Range{lo, true, hi, true};
}

const Key* Table::find(std::string_view key) const {
  for (const Key& k : keys) {
    if (k.name == key) return &k;
  }
  return nullptr;
}

std::vector<std::string> Table::names() const {
  std::vector<std::string> out;
  out.reserve(keys.size());
  for (const Key& k : keys) out.push_back(k.name);
  return out;
}

std::vector<const Table*> Schema::all() const {
  return {&top,
          &static_analysis,
          &dynamic_analysis,
          &modal_analysis,
          &buckling_analysis,
          &spin,
          &rotations,
          &formulation,
          &section,
          &material,
          &shape,
          &circle,
          &rectangle,
          &tube,
          &node,
          &orientation,
          &member,
          &arc,
          &beam,
          &support,
          &prescribed,
          &prescribed_rotation,
          &prescribed_displacement,
          &load,
          &joint,
          &joint_spring,
          &output};
}

std::vector<AnalysisTable> Schema::analyses() const {
  return {{"static", &static_analysis},
          {"dynamic", &dynamic_analysis},
          {"modal", &modal_analysis},
          {"buckling", &buckling_analysis}};
}

const Schema& model_schema_tables() {
  static const Schema schema = build();
  return schema;
}

std::string kind_text(const Key& key) {
  switch (key.kind) {
    case Kind::kText:
      return "text";
    case Kind::kId:
      return "a string or integer id";
    case Kind::kIdList:
      return "a list of ids";
    case Kind::kNumber:
      return "a number";
    case Kind::kInteger:
      return "an integer";
    case Kind::kBool:
      return "true or false";
    case Kind::kVector3:
      return "a list of 3 numbers";
    case Kind::kMatrix3:
      return "a list of 3 rows of 3 numbers";
    case Kind::kChoice:
      return "one of a set of words";
    case Kind::kExpression:
      return "an expression in t or a number";
    case Kind::kMap:
      return "a map";
    case Kind::kList:
      return "a list";
    case Kind::kChoiceOrIds:
      return "a word or a list of ids";
    case Kind::kFix:
      return "a word or a list of components";
    case Kind::kNumberList:
      return "a list of numbers";
    case Kind::kVector3Pair:
      return "a list of 2 lists of 3 numbers";
  }
  return "";
}

}  // namespace flexdyn::io::schema

namespace flexdyn::io {

std::vector<SchemaKey> model_schema() {
  std::vector<SchemaKey> out;
  for (const schema::Table* t : schema::model_schema_tables().all()) {
    for (const schema::Key& k : t->keys) {
      std::string type = schema::kind_text(k);
      if (!k.choices.empty()) {
        std::string list;
        for (std::size_t i = 0; i < k.choices.size(); ++i) {
          const bool last = i + 1 == k.choices.size();
          if (i > 0) list += last && k.kind == schema::Kind::kChoice ? " or " : ", ";
          list += k.choices[i];
        }
        type = k.kind == schema::Kind::kChoice ? list : list + " or " + type;
      }
      out.push_back(SchemaKey{t->name, k.name, type, k.default_value, k.range.text(), k.required,
                              k.description});
    }
  }
  return out;
}

}  // namespace flexdyn::io
