#include "flexdyn/io/model_reader.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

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
                                    const std::string& label) const {
  if (const Info* info = find(id)) return info->index;
  std::string hint = did_you_mean(id, order_);
  if (hint.empty() && order_.empty()) hint = " (there are none)";
  if (hint.empty() && order_.size() <= kListIdsUpTo) hint = " (one of " + join(order_) + ")";
  diag.error(at, label + " names the unknown " + kind_ + " '" + id + "'; expected an existing " +
                     kind_ + " id" + hint);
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
  read_output(top);
  check_static_supports(top);
  if (diag_.count() > 0) return std::nullopt;
  return std::move(model_);
}

void ModelBuilder::read_analysis(const MapView& top) {
  const auto node = top.map("analysis");
  if (!node) return;
  // The type decides the table; read it first with the keys of both analysis types.
  schema::Table both{"analysis", schema_.static_analysis.keys};
  for (const schema::Key& k : schema_.dynamic_analysis.keys) {
    if (!both.find(k.name)) both.keys.push_back(k);
  }
  MapView any(diag_, *node, both, "analysis");
  const auto type = any.choice("type");
  if (!any.has("type")) {
    diag_.error(any.where(),
                "missing required key 'type' in analysis; expected type: static or "
                "dynamic");
  }
  if (!type) {
    any.check_keys();  // unknown type: only keys of neither analysis type can be reported
    return;
  }
  model::Analysis& a = model_.analysis;
  if (*type == "static") {
    type_ = model::AnalysisType::kStatic;
    a.type = *type_;
    MapView m(diag_, *node, schema_.static_analysis, "static analysis", false);
    m.check_keys(&schema_.dynamic_analysis, "belongs to a dynamic analysis, not a static one");
    if (const auto v = m.integer("steps")) a.steps = *v;
    if (const auto v = m.choice("solver")) {
      a.solver =
          *v == "newton" ? model::StaticSolver::kNewton : model::StaticSolver::kLevenbergMarquardt;
    }
    if (const auto v = m.number("tolerance")) a.tolerance = *v;
    if (const auto v = m.integer("max_iterations")) a.max_iterations = *v;
  } else {
    type_ = model::AnalysisType::kDynamic;
    a.type = *type_;
    MapView m(diag_, *node, schema_.dynamic_analysis, "dynamic analysis", false);
    m.check_keys(&schema_.static_analysis, "belongs to a static analysis, not a dynamic one");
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

void ModelBuilder::check_static_supports(const MapView& top) {
  if (!is_static() || support_entries_ > 0) return;
  const Where at = top.has("supports") ? top.key_where("supports") : top.key_where("analysis");
  diag_.error(at,
              "a static analysis without supports: a free structure has no static solution; "
              "expected a 'supports' list with at least one entry");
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
