#include "flexdyn/io/model_reader.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "model_builder.hpp"
#include "suggest.hpp"

namespace flexdyn::io {
namespace detail {
namespace {

/// An unknown id without a close match lists the existing ids when there are at most this many.
constexpr std::size_t kListIdsUpTo = 8;

/// Gravity and a spin axis count as parallel when |g x axis| <= this times |g| (axis unit): the
/// round-off of axes and gravities written with a few digits, not a physical tolerance.
constexpr double kSpinGravityParallel = 1.0e-9;

std::string top_keys_text() {
  return join(schema::model_schema_tables().top.names());
}

}  // namespace

const IdTable::Info* IdTable::add(const std::string& id, Info info) {
  const auto [it, inserted] = map_.emplace(id, std::move(info));
  if (!inserted) return &it->second;
  order_.push_back(id);
  return nullptr;
}

const IdTable::Info* IdTable::find(const std::string& id) const {
  const auto it = map_.find(id);
  return it == map_.end() ? nullptr : &it->second;
}

std::optional<int> IdTable::resolve(Diagnostics& diag, const std::string& id, Where at,
                                    const std::string& label, const std::string& also) const {
  if (const Info* info = find(id)) return info->index;
  std::vector<std::string> candidates = order_;
  if (!also.empty()) candidates.push_back(also);
  std::string hint = did_you_mean(id, candidates);
  if (hint.empty() && candidates.empty()) hint = " (there are none)";
  if (hint.empty() && candidates.size() <= kListIdsUpTo) {
    hint = " (one of " + join(candidates) + ")";
  }
  diag.error(at, label + " names the unknown " + kind_ + " '" + id + "'; expected an existing " +
                     kind_ + " id" + (also.empty() ? "" : " or " + also) + hint);
  return std::nullopt;
}

ModelBuilder::ModelBuilder(Diagnostics& diag, std::string source_path)
    : diag_(diag), schema_(schema::model_schema_tables()) {
  model_.source_path = std::move(source_path);
}

std::optional<model::Model> ModelBuilder::build(const YAML::Node& root) {
  if (!root.IsMap()) {
    diag_.error(where_of(root), "the top level is " + describe(root) +
                                    "; expected a map with the keys " + top_keys_text());
    return std::nullopt;
  }
  MapView top(diag_, root, schema_.top, "the top level");
  top.check_keys();
  top.check_required();
  read_analysis(top);
  read_options(top);
  read_sections(top);
  read_nodes(top);
  read_members(top);
  read_beams(top);
  read_supports(top);
  read_prescribed(top);
  read_loads(top);
  read_joints(top);
  read_output(top);
  check_analysis_needs(top);
  if (diag_.count() > 0) return std::nullopt;
  return std::move(model_);
}

namespace {

/// Reports every key of the analysis map `node` that the table of its type lacks. A key of
/// other analysis types names them ("key 't_end' belongs to a dynamic analysis, not a modal
/// one"); any other key is unknown, with a suggestion. Like MapView::check_keys, but with the
/// owners of a misplaced key among all four types.
void check_analysis_keys(Diagnostics& diag, const schema::Schema& schema, const YAML::Node& node,
                         const schema::AnalysisTable& analysis) {
  const std::vector<std::string> names = analysis.table->names();
  const std::string expected = "; expected one of " + join(names);
  std::set<std::string> seen;  // a repeated key is reported once (and as a duplicate)
  for (auto it = node.begin(); it != node.end(); ++it) {
    const YAML::Node key = it->first;
    const std::string name = key.IsScalar() ? key.Scalar() : describe(key);
    if (analysis.table->find(name) || !seen.insert(name).second) continue;
    std::vector<std::string> owners;
    for (const schema::AnalysisTable& other : schema.analyses()) {
      if (other.table->find(name)) owners.push_back(other.type);
    }
    if (owners.empty()) {
      diag.error(where_of(key), "unknown key '" + name + "' in " + analysis.table->name + expected +
                                    did_you_mean(name, names));
    } else {
      diag.error(where_of(key), "key '" + name + "' belongs to a " + join(owners, "or") +
                                    " analysis, not a " + analysis.type + " one" + expected);
    }
  }
}

}  // namespace

void ModelBuilder::read_analysis(const MapView& top) {
  const auto node = top.map("analysis");
  if (!node) return;
  // The type decides the table; read it first with the keys of every analysis type.
  schema::Table every{"analysis", {}};
  for (const schema::AnalysisTable& t : schema_.analyses()) {
    for (const schema::Key& k : t.table->keys) {
      if (!every.find(k.name)) every.keys.push_back(k);
    }
  }
  MapView any(diag_, *node, every, "analysis");
  const auto type = any.choice("type");
  if (!any.has("type")) {
    diag_.error(any.where(), "missing required key 'type' in analysis; expected type: " +
                                 join(every.find("type")->choices, "or"));
  }
  if (!type) {
    any.check_keys();  // unknown type: only keys of no analysis type can be reported
    return;
  }
  const std::vector<schema::AnalysisTable> analyses = schema_.analyses();
  const auto analysis =
      std::find_if(analyses.begin(), analyses.end(),
                   [&](const schema::AnalysisTable& t) { return t.type == *type; });
  check_analysis_keys(diag_, schema_, *node, *analysis);
  const MapView m(diag_, *node, *analysis->table, analysis->table->name, false);
  if (*type == "static") {
    type_ = model::AnalysisType::kStatic;
    read_static_keys(m);
  } else if (*type == "dynamic") {
    type_ = model::AnalysisType::kDynamic;
    read_dynamic_analysis(m);
  } else if (*type == "modal") {
    type_ = model::AnalysisType::kModal;
    read_modal_analysis(m);
  } else {
    type_ = model::AnalysisType::kBuckling;
    read_buckling_analysis(m);
  }
  model_.analysis.type = *type_;
}

/// steps, solver, tolerance, max_iterations: a static analysis, and the static solves of modal
/// and buckling analyses.
void ModelBuilder::read_static_keys(const MapView& m) {
  model::Analysis& a = model_.analysis;
  if (const auto v = m.integer("steps")) a.steps = *v;
  if (const auto v = m.choice("solver")) {
    a.solver =
        *v == "newton" ? model::StaticSolver::kNewton : model::StaticSolver::kLevenbergMarquardt;
  }
  if (const auto v = m.number("tolerance")) a.tolerance = *v;
  if (const auto v = m.integer("max_iterations")) a.max_iterations = *v;
}

void ModelBuilder::read_dynamic_analysis(const MapView& m) {
  model::Analysis& a = model_.analysis;
  if (!m.has("t_end")) {
    diag_.error(m.where(),
                "missing required key 't_end' in dynamic analysis; expected t_end: "
                "the end time, a number > 0");
  }
  if (const auto v = m.number("t_end")) a.t_end = *v;
  if (const auto v = m.choice("integrator")) a.integrator = *v;
  if (const auto v = m.number("rtol")) a.rtol = *v;
  if (const auto v = m.number("atol")) a.atol = *v;
  if (const auto v = m.number("max_step")) a.max_step = *v;
  if (const auto v = m.number("step")) a.step = *v;
  if (const auto v = m.integer("max_steps")) a.max_steps = *v;
  if (m.has("step") && m.has("max_step")) {
    diag_.error(m.key_where("max_step"),
                "'max_step' and 'step' exclude each other in dynamic analysis; expected "
                "step: a fixed step, or max_step: a bound on adaptive steps");
  }
}

void ModelBuilder::read_linearized_keys(const MapView& m, int default_modes) {
  read_static_keys(m);  // for the static solves
  model_.analysis.modes = default_modes;
  if (const auto v = m.integer("modes")) {
    model_.analysis.modes = *v;
    modes_where_ = m.value_where("modes");
  }
}

void ModelBuilder::read_modal_analysis(const MapView& m) {
  read_linearized_keys(m, model::kDefaultModalModes);
  model::Analysis& a = model_.analysis;
  if (const auto v = m.choice("about")) {
    a.about = *v == "reference" ? model::LinearizationState::kReference
                                : model::LinearizationState::kStatic;
  }
  if (const auto spin = m.map("spin")) {
    a.spin = read_spin(*spin);
  } else if (m.has("spin") && !m.has_value("spin")) {
    diag_.error(m.key_where("spin"), m.label("spin") +
                                         " has no value; expected {axis: [x, y, z], rates: [..]} "
                                         "(center optional)");
  }
}

void ModelBuilder::read_buckling_analysis(const MapView& m) {
  read_linearized_keys(m, model::kDefaultBucklingModes);
  if (const auto v = m.choice("method")) {
    model_.analysis.buckling_method =
        *v == "linear" ? model::BucklingMethod::kLinear : model::BucklingMethod::kNonlinear;
  }
}

std::optional<model::Spin> ModelBuilder::read_spin(const YAML::Node& node) {
  MapView s(diag_, node, schema_.spin, "spin");
  s.check_keys();
  bool ok = s.check_required();
  model::Spin spin;
  if (const auto axis = s.vector3("axis")) {
    const double length = axis->stableNorm();  // no overflow for huge entries
    if (length == 0.0) {
      diag_.error(s.value_where("axis"),
                  s.label("axis") + " has zero length; expected a nonzero spin axis");
      ok = false;
    } else {
      spin.axis = *axis / length;
    }
  } else {
    ok = false;
  }
  if (const auto center = s.vector3("center")) {
    spin.center = *center;
  } else if (s.has("center")) {
    ok = false;
  }
  if (const MapView::Entry* e = s.find("rates")) {
    const schema::Range& range = schema_.spin.find("rates")->range;
    if (!e->value.IsSequence() || e->value.size() == 0) {
      diag_.error(s.value_where("rates"), s.label("rates") + " is " + describe(e->value) +
                                              "; expected a non-empty list of numbers " +
                                              range.text() + " (rad per time unit)");
      ok = false;
    } else {
      std::size_t i = 0;
      for (const YAML::Node& entry : e->value) {
        ++i;
        const Where at = where_of(entry).line > 0 ? where_of(entry) : s.value_where("rates");
        const auto rate = read_number(
            diag_, entry, at, "entry " + std::to_string(i) + " of " + s.label("rates"), range);
        if (rate) {
          spin.rates.push_back(*rate);
        } else {
          ok = false;
        }
      }
    }
  }
  return ok ? std::optional<model::Spin>(std::move(spin)) : std::nullopt;
}

void ModelBuilder::read_options(const MapView& top) {
  if (const auto v = top.text("title")) model_.title = *v;
  if (const auto v = top.vector3("gravity")) model_.gravity = *v;
  if (const auto node = top.map("rotations")) {
    MapView m(diag_, *node, schema_.rotations, "rotations");
    m.check_keys();
    if (const auto v = m.choice("parameters")) {
      model_.rotation_parameters = *v == "rodrigues" ? model::RotationParameters::kRodrigues
                                   : *v == "euler"   ? model::RotationParameters::kEuler
                                                     : model::RotationParameters::kSwitching;
    }
  }
  if (const auto node = top.map("formulation")) {
    MapView m(diag_, *node, schema_.formulation, "formulation");
    m.check_keys();
    if (const auto v = m.choice("kinematics")) {
      model_.kinematics =
          *v == "relative" ? model::Kinematics::kRelative : model::Kinematics::kPaper;
    }
    if (const auto v = m.choice("inertia")) {
      model_.inertia =
          *v == "conserving" ? model::InertiaModel::kConserving : model::InertiaModel::kPaper;
    }
    if (const auto v = m.choice("rotary_inertia")) {
      model_.rotary_inertia =
          *v == "paper" ? model::RotaryInertia::kPaper : model::RotaryInertia::kSection;
    }
  }
}

namespace {

/// Reads a list of ids, reporting repeats; nullopt when any entry is broken.
template <class Resolve>
std::optional<std::vector<int>> read_id_list(Diagnostics& diag, const YAML::Node& list,
                                             const std::string& label, Resolve resolve) {
  std::vector<int> out;
  std::set<std::string> seen;
  bool ok = true;
  std::size_t i = 0;
  for (const YAML::Node& entry : list) {
    ++i;
    const std::string entry_label = "entry " + std::to_string(i) + " of " + label;
    const auto id = read_id(diag, entry, where_of(entry), entry_label);
    if (!id) {
      ok = false;
      continue;
    }
    if (!seen.insert(*id).second) {
      diag.error(where_of(entry), entry_label + " repeats '" + *id + "'; expected each id once");
      ok = false;
      continue;
    }
    const auto indices = resolve(*id, where_of(entry), entry_label);
    if (!indices) {
      ok = false;
      continue;
    }
    out.insert(out.end(), indices->begin(), indices->end());
  }
  return ok ? std::optional<std::vector<int>>(std::move(out)) : std::nullopt;
}

}  // namespace

std::optional<std::vector<int>> ModelBuilder::read_output_nodes(const MapView& m) {
  const MapView::Entry* e = m.find("nodes");
  if (e->value.IsScalar() && e->value.Scalar() == "all") return std::nullopt;
  if (!e->value.IsSequence()) {
    const std::string suggestion =
        e->value.IsScalar() ? did_you_mean(e->value.Scalar(), {"all"}) : "";
    diag_.error(m.value_where("nodes"), m.label("nodes") + " is " + describe(e->value) +
                                            "; expected all or a list of node ids" + suggestion);
    return std::nullopt;
  }
  return read_id_list(diag_, e->value, m.label("nodes"),
                      [&](const std::string& id, Where at, const std::string& label) {
                        const auto i = nodes_.resolve(diag_, id, at, label);
                        return i ? std::optional<std::vector<int>>(std::vector<int>{*i})
                                 : std::nullopt;
                      });
}

std::optional<std::vector<int>> ModelBuilder::read_output_elements(const MapView& m) {
  const MapView::Entry* e = m.find("elements");
  if (e->value.IsScalar() && e->value.Scalar() == "all") return std::nullopt;
  if (e->value.IsScalar() && e->value.Scalar() == "none") return std::vector<int>{};
  if (!e->value.IsSequence()) {
    const std::string suggestion =
        e->value.IsScalar() ? did_you_mean(e->value.Scalar(), {"all", "none"}) : "";
    diag_.error(m.value_where("elements"), m.label("elements") + " is " + describe(e->value) +
                                               "; expected all, none or a list of element ids" +
                                               suggestion);
    return std::nullopt;
  }
  return read_id_list(diag_, e->value, m.label("elements"),
                      [&](const std::string& id, Where at, const std::string& label) {
                        // An element id; failing that, a member id selects all its elements.
                        if (!elements_.find(id)) {
                          const auto member = member_elements_.find(id);
                          if (member != member_elements_.end()) {
                            return std::optional<std::vector<int>>(member->second);
                          }
                        }
                        const auto i = elements_.resolve(diag_, id, at, label);
                        return i ? std::optional<std::vector<int>>(std::vector<int>{*i})
                                 : std::nullopt;
                      });
}

void ModelBuilder::read_output(const MapView& top) {
  if (is_dynamic() && model_.analysis.t_end > 0.0) {
    model_.output.every = model_.analysis.t_end / 100.0;
  }
  const auto node = top.map("output");
  if (!node) return;
  MapView m(diag_, *node, schema_.output, "output");
  m.check_keys();
  if (const auto v = m.text("dir")) {
    if (v->empty()) {
      diag_.error(m.value_where("dir"), m.label("dir") + " is empty; expected a directory name");
    } else {
      model_.output.dir = *v;
    }
  }
  // MODEL_FORMAT.md: "every: dynamic: output interval; static: every step" -- a static
  // analysis accepts the key (validated) and writes every load step regardless.
  if (const auto v = m.number("every")) model_.output.every = *v;
  if (m.has("nodes")) model_.output.nodes = read_output_nodes(m);
  if (m.has("elements")) model_.output.elements = read_output_elements(m);
  if (const auto v = m.boolean("vtk")) model_.output.vtk = *v;
}

void ModelBuilder::check_analysis_needs(const MapView& top) {
  if (!type_) return;
  check_supports(top);
  check_buckling_loads(top);
  check_spin_gravity(top);
  check_modes(top);  // last: it counts the free dofs only when all else read without errors
}

void ModelBuilder::check_supports(const MapView& top) {
  if (support_entries_ > 0 || ground_joint_) return;
  const model::Analysis& a = model_.analysis;
  std::string problem;
  switch (*type_) {
    case model::AnalysisType::kStatic:
      problem = "a static analysis without supports: a free structure has no static solution";
      break;
    case model::AnalysisType::kBuckling:
      problem =
          "a buckling analysis without supports: a free structure has no static solution to "
          "buckle from";
      break;
    case model::AnalysisType::kModal: {
      const bool spinning = a.spin && std::any_of(a.spin->rates.begin(), a.spin->rates.end(),
                                                  [](double rate) { return rate > 0.0; });
      if (a.about == model::LinearizationState::kStatic) {
        problem =
            "a modal analysis about: static without supports: a free structure has no static "
            "state to linearize about";
      } else if (spinning) {
        problem =
            "a modal analysis with a spin rate above 0 without supports: a free structure has "
            "no steady spinning state to linearize about";
      } else {
        return;  // about the reference without spin: free-free modes, rigid-body modes included
      }
      break;
    }
    case model::AnalysisType::kDynamic:
      return;
  }
  const Where at = top.has("supports") ? top.key_where("supports") : top.key_where("analysis");
  std::string expected = "; expected a 'supports' list with at least one entry";
  if (*type_ == model::AnalysisType::kModal) {
    expected += ", or about: reference without spin rates above 0 for free-free modes";
  } else if (*type_ == model::AnalysisType::kStatic) {
    expected += ", or a joint to ground";  // modal and buckling analyses take no joints
  }
  diag_.error(at, problem + expected);
}

void ModelBuilder::check_buckling_loads(const MapView& top) {
  if (*type_ != model::AnalysisType::kBuckling) return;
  const MapView::Entry* loads = top.find("loads");
  const std::size_t entries = loads && loads->value.IsSequence() ? loads->value.size() : 0;
  if (entries > model_.loads.size()) return;  // a broken load entry, already reported
  for (const model::Load& load : model_.loads) {
    if (!load.force.isZero(0.0) || !load.moment.isZero(0.0)) return;
  }
  // Gravity loads the lumped masses; without mass (or with a broken section) it is no load.
  if (!model_.gravity.isZero(0.0) && (model::summarize(model_).mass > 0.0 || diag_.count() > 0)) {
    return;
  }
  const Where at = loads                ? top.key_where("loads")
                   : top.has("gravity") ? top.key_where("gravity")
                                        : top.key_where("analysis");
  diag_.error(at,
              "a buckling analysis without loads or gravity: there is no load for the load "
              "factor to scale; expected loads (a nonzero force or moment) or gravity on a "
              "model with mass");
}

void ModelBuilder::check_spin_gravity(const MapView& top) {
  const std::optional<model::Spin>& spin = model_.analysis.spin;
  if (*type_ != model::AnalysisType::kModal || !spin) return;
  const model::Vec3& g = model_.gravity;
  // Gravity across the axis turns in the rotating frame: no state of it is steady.
  if (g.cross(spin->axis).norm() <= kSpinGravityParallel * g.norm()) return;
  diag_.error(top.value_where("gravity"),
              top.label("gravity") +
                  " is not parallel to the spin axis, so the state in the rotating frame is not "
                  "steady; expected no gravity or gravity along the spin axis (within a "
                  "relative 1e-9)");
}

void ModelBuilder::check_modes(const MapView& top) {
  if (*type_ != model::AnalysisType::kModal && *type_ != model::AnalysisType::kBuckling) return;
  if (diag_.count() > 0) return;  // broken nodes, members or supports would miscount the dofs
  const int dofs = model::summarize(model_).dofs;
  model::Analysis& a = model_.analysis;
  if (dofs == 0) {
    diag_.error(top.key_where("analysis"),
                "a " + analysis_word() +
                    " analysis of a model without free dofs: the supports fix every component; "
                    "expected at least one free component");
  } else if (modes_where_ && a.modes > dofs) {
    diag_.error(*modes_where_, "modes: " + std::to_string(a.modes) + " is more than the model's " +
                                   std::to_string(dofs) +
                                   " free dofs (6 per node less the fixed components); expected "
                                   "modes at most " +
                                   std::to_string(dofs));
  } else if (!modes_where_) {
    a.modes = std::min(a.modes, dofs);  // the default, capped to what the model has
  }
}

}  // namespace detail

namespace {

/// Finds where the documents of a YAML stream start, without building nodes: at most two, and
/// it stops when the parser no longer advances. yaml-cpp 0.7 returns the same empty document
/// forever after a stray token such as a leading ',' (yaml-cpp issue #1040, fixed upstream
/// after 0.7), so YAML::LoadAll would never return; YAML::Load would silently give an empty
/// model.
class DocumentStarts : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override { starts_.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}

  /// Parses `text` (throwing yaml-cpp's exceptions on syntax errors) up to its second document.
  static std::vector<YAML::Mark> scan(const std::string& text) {
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentStarts handler;
    while (handler.starts_.size() < 2 && parser.HandleNextDocument(handler)) {
    }
    return std::move(handler.starts_);
  }

 private:
  std::vector<YAML::Mark> starts_;
};

ReadResult read_yaml(const std::string& yaml, const std::string& file_name) {
  detail::Diagnostics diag(file_name);
  ReadResult result;
  try {
    const std::vector<YAML::Mark> starts = DocumentStarts::scan(yaml);
    if (starts.empty()) {
      diag.error({},
                 "the file is empty; expected a map with at least the keys analysis and "
                 "nodes");
    } else if (starts.size() > 1 && starts[1].pos == starts[0].pos) {
      const auto pos = static_cast<std::size_t>(std::max(0, starts[0].pos));
      const std::string token = pos < yaml.size() ? yaml.substr(pos, 1) : "";
      diag.error(detail::where_of(starts[0]),
                 "YAML syntax error: unexpected '" + token + "'; expected well-formed YAML");
    } else if (starts.size() > 1) {
      diag.error(detail::where_of(starts[1]),
                 "a second YAML document begins here; expected one model per file");
    } else {
      detail::ModelBuilder builder(diag, file_name);
      result.model = builder.build(YAML::Load(yaml));
    }
  } catch (const YAML::DeepRecursion& e) {  // yaml-cpp's guard against stack overflow
    diag.error(detail::where_of(e.mark),
               "YAML nesting too deep (more than " + std::to_string(e.depth() - 1) +
                   " levels); expected a model file, which nests a few levels only");
  } catch (const YAML::Exception& e) {
    diag.error(detail::where_of(e.mark),
               "YAML syntax error: " + e.msg + "; expected well-formed YAML");
  } catch (const std::exception& e) {
    diag.error({}, std::string("cannot read the model: ") + e.what());
  }
  result.errors = diag.take();
  if (!result.errors.empty()) result.model.reset();
  return result;
}

}  // namespace

ReadResult read_model_string(const std::string& yaml, const std::string& file_name) {
  try {
    if (yaml.size() > kMaxModelFileBytes) {
      return ReadResult{
          std::nullopt,
          {Diagnostic{file_name, 0, 0,
                      "the model is " + std::to_string(yaml.size()) + " bytes; expected at most " +
                          std::to_string(kMaxModelFileBytes)}}};
    }
    return read_yaml(yaml, file_name);
  } catch (...) {  // out of memory while building a message: still never throw
    return ReadResult{std::nullopt, {Diagnostic{file_name, 0, 0, "cannot read the model"}}};
  }
}

ReadResult read_model_file(const std::string& path) {
  const auto failure = [&](const std::string& message) {
    return ReadResult{std::nullopt, {Diagnostic{path, 0, 0, message}}};
  };
  try {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(status)) {
      return failure("no such model file; expected the path of a YAML model file");
    }
    if (!std::filesystem::is_regular_file(status)) {
      return failure("not a regular file; expected the path of a YAML model file");
    }
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec && size > kMaxModelFileBytes) {
      return failure("the model file is " + std::to_string(size) + " bytes; expected at most " +
                     std::to_string(kMaxModelFileBytes));
    }
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    if (!in || !(text << in.rdbuf()) || in.bad()) {
      return failure("cannot read the model file; expected a readable YAML file");
    }
    return read_model_string(text.str(), path);
  } catch (...) {
    return failure("cannot read the model file; expected a readable YAML file");
  }
}

std::string format_diagnostic(const Diagnostic& d) {
  if (d.line <= 0) return d.file + ": " + d.message;
  return d.file + ":" + std::to_string(d.line) + ":" + std::to_string(d.column) + ": " + d.message;
}

}  // namespace flexdyn::io
