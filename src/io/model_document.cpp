#include "flexdyn/io/model_document.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <fstream>
#include <sstream>

#include "suggest.hpp"
#include "yaml_access.hpp"

namespace flexdyn::io {

namespace {

std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& line : lines) {
    if (!out.empty()) out += '\n';
    out += line;
  }
  return out;
}

// --- where the emitted text came from -------------------------------------------------------

/// The origin of one piece of emitted text: a position in the model file, or a key path (of a
/// model given as a dictionary, or of an override).
struct Origin {
  std::string path;           // the key path of the node ("" for the top level)
  int line = 0, column = 0;   // 1-based position in the model file; 0 when none
  bool scalar = false;        // a scalar value: a column offset into it carries over
  bool container = false;     // a map or list (its position is that of its first entry)
  std::string override_path;  // the override that wrote the node, "" when none
};

/// Emitted text starting at `column` (1-based) of its line comes from origins[origin].
struct Span {
  int column = 0;
  std::size_t origin = 0;
};

/// A key path segment: dots separate segments, so a segment is written as it is.
std::string child_path(const std::string& path, const std::string& segment) {
  return path.empty() ? segment : path + "." + segment;
}

/// The segment that names entry `index` of a list: its id when it has one, else the index.
std::string entry_segment(const YAML::Node& entry, std::size_t index) {
  if (entry.IsMap()) {
    const YAML::Node id = entry["id"];
    if (id && id.IsScalar() && !id.Scalar().empty()) {
      if (id.Tag() == "?") {
        if (const auto i = detail::parse_integer(id.Scalar())) return std::to_string(*i);
      }
      return id.Scalar();
    }
  }
  return std::to_string(index);
}

bool is_plain(const YAML::Node& scalar) {
  return scalar.Tag() == "?" || scalar.Tag().empty();
}

/// A plain scalar of the source may be re-emitted plain in a flow list when it has none of
/// the flow indicators (in block context it is safe as it is: it was plain in the source).
bool flow_safe(const YAML::Node& node) {
  if (!node.IsScalar()) return node.IsNull();
  if (!is_plain(node)) return true;
  return node.Scalar().find_first_of(",[]{}") == std::string::npos;
}

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20)
          out += fmt::format("\\x{:02x}", static_cast<unsigned>(c));
        else
          out += c;
    }
  }
  return out + '"';
}

/// A scalar as YAML text that reads back as the same scalar: plain stays plain (a plain
/// integer id is canonicalised by the reader, a quoted one is not), anything else quoted.
std::string scalar_text(const YAML::Node& node) {
  if (node.IsNull()) return "null";
  if (!node.IsScalar()) {
    YAML::Emitter e;
    e << YAML::Flow << node;
    return quoted(e.c_str());
  }
  if (is_plain(node) && !node.Scalar().empty()) return node.Scalar();
  return quoted(node.Scalar());
}

/// A scalar (or key) inside flow collections: plain when it has no flow indicator, else quoted
/// (a plain scalar with one of ",[]{}" is never a number or an integer id, so quoting keeps its
/// meaning).
std::string flow_scalar_text(const YAML::Node& node) {
  if (node.IsScalar() && is_plain(node) && !flow_safe(node)) return quoted(node.Scalar());
  return scalar_text(node);
}

/// YAML of a node tree, recording for every emitted piece where it came from. Block style for
/// people (to_yaml); for validation, flow style with every map entry and list entry on a line
/// of its own, so that no two things the reader may point at share a position (in block style
/// a map's position is its first key's) and a "line N" in a message names one entry.
class Emitter {
 public:
  Emitter(bool file_marks, std::vector<std::string> overrides, bool flow = false)
      : file_marks_(file_marks), overrides_(std::move(overrides)), flow_(flow) {}

  void document(const YAML::Node& root) {
    if (flow_) {
      flow_value(root, 0, "");
      end_line();
    } else if (root.IsMap() && root.size() > 0) {
      map(root, 0, "");
    } else if (root.IsSequence() && root.size() > 0) {
      sequence(root, 0, "");
    } else {
      span(1, origin(root, "", true));
      line_ += scalar_text(root);
      end_line();
    }
  }

  std::string text() const { return out_; }
  const std::vector<std::vector<Span>>& spans() const { return spans_; }
  const std::vector<Origin>& origins() const { return origins_; }

 private:
  std::size_t origin(const YAML::Node& node, const std::string& path, bool scalar,
                     bool container = false) {
    Origin o;
    o.path = path;
    o.scalar = scalar;
    o.container = container;
    if (file_marks_) {
      const detail::Where at = detail::where_of(node);
      o.line = at.line;
      o.column = at.column;
    }
    for (const std::string& p : overrides_) {  // the longest override that covers the path
      if ((path == p || path.rfind(p + ".", 0) == 0) && p.size() >= o.override_path.size())
        o.override_path = p;
    }
    origins_.push_back(std::move(o));
    return origins_.size() - 1;
  }

  void span(int column, std::size_t origin_index) {
    current_.push_back(Span{column, origin_index});
  }
  int column() const { return static_cast<int>(line_.size()) + 1; }
  void end_line() {
    out_ += line_;
    out_ += '\n';
    line_.clear();
    spans_.push_back(std::move(current_));
    current_.clear();
  }

  /// The value after "key:" (or "- "), on this line when it fits there.
  void value(const YAML::Node& node, int indent, const std::string& path) {
    if (node.IsMap() && node.size() > 0) {
      end_line();
      map(node, indent, path);
    } else if (node.IsSequence() && node.size() > 0 &&
               std::all_of(node.begin(), node.end(),
                           [](const YAML::Node& n) { return flow_safe(n); })) {
      line_ += ' ';
      span(column(), origin(node, path, false, true));
      line_ += '[';
      std::size_t i = 0;
      for (const YAML::Node& item : node) {
        if (i > 0) line_ += ", ";
        span(column(), origin(item, child_path(path, std::to_string(i)), true));
        line_ += scalar_text(item);
        ++i;
      }
      line_ += ']';
      end_line();
    } else if (node.IsSequence() && node.size() > 0) {
      end_line();
      sequence(node, indent, path);
    } else {
      line_ += ' ';
      span(column(), origin(node, path, node.IsScalar()));
      line_ += node.IsMap() ? "{}" : node.IsSequence() ? "[]" : scalar_text(node);
      end_line();
    }
  }

  /// The entries of a map at `indent`; the first on the current line when it is not empty
  /// (after "- ").
  void map(const YAML::Node& node, int indent, const std::string& path) {
    bool first = true;
    const std::size_t container = origin(node, path, false, true);
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (!first || line_.empty()) line_.append(static_cast<std::size_t>(indent), ' ');
      if (first) span(column(), container);  // the map's own position: its first key
      first = false;
      const std::string key = it->first.IsScalar() ? it->first.Scalar() : scalar_text(it->first);
      const std::string path_of_key = child_path(path, key);
      span(column(), origin(it->first, path_of_key, false));
      line_ += scalar_text(it->first) + ":";
      value(it->second, indent + 2, path_of_key);
    }
  }

  void sequence(const YAML::Node& node, int indent, const std::string& path) {
    const std::size_t container = origin(node, path, false, true);
    std::size_t i = 0;
    for (const YAML::Node& item : node) {
      line_.append(static_cast<std::size_t>(indent), ' ');
      if (i == 0) span(column(), container);
      const std::string item_path = child_path(path, entry_segment(item, i));
      span(column(), origin(item, item_path, item.IsScalar()));
      line_ += "-";
      if (item.IsMap() && item.size() > 0) {
        line_ += ' ';
        map(item, indent + 2, item_path);
      } else {
        value(item, indent + 2, item_path);
      }
      ++i;
    }
  }

  /// A value in flow style at `indent`: scalars and lists of scalars on the current line, maps
  /// and other lists one entry per line.
  void flow_value(const YAML::Node& node, int indent, const std::string& path) {
    const auto pad = [&](int n) { line_.append(static_cast<std::size_t>(n), ' '); };
    if (node.IsMap() && node.size() > 0) {
      span(column(), origin(node, path, false, true));
      line_ += '{';
      end_line();
      std::size_t i = 0;
      for (auto it = node.begin(); it != node.end(); ++it, ++i) {
        pad(indent + 2);
        const std::string key = it->first.IsScalar() ? it->first.Scalar() : scalar_text(it->first);
        const std::string path_of_key = child_path(path, key);
        span(column(), origin(it->first, path_of_key, false));
        line_ += flow_scalar_text(it->first) + ": ";
        flow_value(it->second, indent + 2, path_of_key);
        if (i + 1 < node.size()) line_ += ',';
        end_line();
      }
      pad(indent);
      line_ += '}';
    } else if (node.IsSequence() && node.size() > 0) {
      span(column(), origin(node, path, false, true));
      line_ += '[';
      const bool scalars = std::all_of(
          node.begin(), node.end(), [](const YAML::Node& n) { return n.IsScalar() || n.IsNull(); });
      if (!scalars) end_line();
      std::size_t i = 0;
      for (const YAML::Node& item : node) {
        if (!scalars) pad(indent + 2);
        const std::string item_path = child_path(path, entry_segment(item, i));
        if (item.IsScalar() || item.IsNull()) span(column(), origin(item, item_path, true));
        if (item.IsScalar() || item.IsNull())
          line_ += flow_scalar_text(item);
        else
          flow_value(item, indent + 2, item_path);
        if (++i < node.size()) line_ += scalars ? ", " : ",";
        if (!scalars) end_line();
      }
      if (!scalars) pad(indent);
      line_ += ']';
    } else {
      span(column(), origin(node, path, node.IsScalar()));
      line_ += node.IsMap() ? "{}" : node.IsSequence() ? "[]" : flow_scalar_text(node);
    }
  }

  bool file_marks_;
  std::vector<std::string> overrides_;
  bool flow_;
  std::string out_, line_;
  std::vector<Span> current_;
  std::vector<std::vector<Span>> spans_;
  std::vector<Origin> origins_;
};

// --- key paths ------------------------------------------------------------------------------

std::vector<std::string> split_path(const std::string& key_path) {
  std::vector<std::string> segments;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key_path.find('.', start);
    segments.push_back(key_path.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return segments;
}

/// The ids (or indices) of a list's entries, for messages.
std::string entry_names(const YAML::Node& list) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) names.push_back(entry_segment(list[i], i));
  if (names.empty()) return "the list is empty";
  if (names.size() > 8) {
    names.resize(8);
    names.emplace_back("...");
  }
  return "entries: " + detail::join(names);
}

/// The entry of a list that a segment selects: by id first, else by 0-based index.
std::optional<std::size_t> select_entry(const YAML::Node& list, const std::string& segment) {
  std::string wanted = segment;
  if (const auto i = detail::parse_integer(segment)) wanted = std::to_string(*i);
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (list[i].IsMap() && entry_segment(list[i], i) == wanted && list[i]["id"]) return i;
  }
  if (const auto i = detail::parse_integer(segment);
      i && *i >= 0 && static_cast<std::size_t>(*i) < list.size())
    return static_cast<std::size_t>(*i);
  return std::nullopt;
}

/// Writes `value` at `key_path` into the tree; the canonical path (list entries by id, else
/// index) on success, else the reason.
struct Applied {
  std::string canonical;
  std::string error;
};

Applied apply(YAML::Node root, const std::string& key_path, const YAML::Node& value) {
  const std::vector<std::string> segments = split_path(key_path);
  if (std::any_of(segments.begin(), segments.end(), [](const auto& s) { return s.empty(); }))
    return {"", "an empty segment in the key path; expected keys separated by single dots"};
  if (!root.IsMap()) return {"", "the model's top level is not a map"};
  YAML::Node node = root;
  std::string canonical;
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const std::string& segment = segments[k];
    const bool last = k + 1 == segments.size();
    if (node.IsNull()) node = YAML::Node(YAML::NodeType::Map);
    if (node.IsMap()) {
      canonical = child_path(canonical, segment);
      if (last) {
        node[segment] = value;
        return {canonical, ""};
      }
      if (!node[segment] || node[segment].IsNull()) node[segment] = YAML::Node(YAML::NodeType::Map);
      const YAML::Node child = node[segment];
      node.reset(child);
    } else if (node.IsSequence()) {
      const std::optional<std::size_t> index = select_entry(node, segment);
      if (!index)
        return {"", fmt::format("'{}' selects no entry of {} ({}); expected an entry's id or a "
                                "0-based index",
                                segment, canonical.empty() ? "the top level" : canonical,
                                entry_names(node))};
      canonical = child_path(canonical, entry_segment(node[*index], *index));
      if (last) {
        node[*index] = value;
        return {canonical, ""};
      }
      const YAML::Node child = node[*index];
      node.reset(child);
    } else {
      return {"", fmt::format("{} is {}, which has no entry '{}'; expected a key path through "
                              "maps and lists",
                              canonical, detail::describe(node), segment)};
    }
  }
  return {canonical, ""};
}

}  // namespace

// --- public ---------------------------------------------------------------------------------

ModelError::ModelError(std::vector<std::string> messages)
    : std::runtime_error(join_lines(messages)), messages_(std::move(messages)) {}

Override parse_override(const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ModelError(
        {fmt::format("--set {}: expected KEY=VALUE, e.g. analysis.t_end=2.0", assignment)});
  return Override{assignment.substr(0, eq), assignment.substr(eq + 1)};
}

std::vector<SummaryEntry> model_summary(const model::Model& m) {
  const model::ModelSummary s = model::summarize(m);
  std::vector<SummaryEntry> out;
  if (!m.title.empty()) out.push_back({"title", m.title});
  const model::Analysis& a = m.analysis;
  out.push_back({"analysis", std::string(model::analysis_name(a.type))});
  out.push_back({"nodes", static_cast<long long>(s.nodes)});
  out.push_back({"elements", static_cast<long long>(s.elements)});
  out.push_back({"joints", static_cast<long long>(s.joints)});
  out.push_back({"dofs", static_cast<long long>(s.dofs)});
  out.push_back({"mass", s.mass});
  out.push_back({"length", s.length});
  if (a.type == model::AnalysisType::kModal) {
    out.push_back({"modes", static_cast<long long>(a.modes)});
    out.push_back(
        {"about",
         std::string(a.about == model::LinearizationState::kReference ? "reference" : "static")});
    if (a.spin) out.push_back({"spin rates", static_cast<long long>(a.spin->rates.size())});
  } else if (a.type == model::AnalysisType::kBuckling) {
    out.push_back({"modes", static_cast<long long>(a.modes)});
    out.push_back(
        {"method", std::string(a.buckling_method == model::BucklingMethod::kLinear ? "linear"
                                                                                   : "nonlinear")});
  }
  return out;
}

namespace {

/// A document's text and the overrides applied to it.
struct Source {
  std::string name;  // the file, or the name of a model given as text
  bool from_file = false;
  std::string text;                 // the file's or the given text
  std::vector<Override> overrides;  // applied, in order, with canonical key paths
};

/// Where emitted text at (line, column) came from: the span that starts last at or before the
/// column (in the flow-style emission no two spans start at the same place).
const Span* span_at(const Emitter& e, int line, int column) {
  if (line <= 0 || static_cast<std::size_t>(line) > e.spans().size()) return nullptr;
  const std::vector<Span>& spans = e.spans()[static_cast<std::size_t>(line) - 1];
  if (spans.empty()) return nullptr;
  const Span* best = &spans.front();
  for (const Span& s : spans) {
    if (s.column > column) break;
    if (s.column > best->column) best = &s;
  }
  return best;
}

/// The reader's messages cite other places by "line N" of the emitted text: the file's line
/// instead (of the first key or entry on that emitted line), or its key path.
std::string trace_line_references(const std::string& message, const Emitter& e, bool from_file) {
  std::string out;
  std::size_t at = 0;
  while (true) {
    const std::size_t found = message.find("line ", at);
    if (found == std::string::npos) break;
    std::size_t end = found + 5;
    while (end < message.size() && message[end] >= '0' && message[end] <= '9') ++end;
    const auto n = detail::parse_integer(message.substr(found + 5, end - found - 5));
    const Origin* origin = nullptr;
    if (n && *n > 0 && static_cast<std::size_t>(*n) <= e.spans().size()) {
      // the first key or entry on the line, else the map or list that opens there
      for (const Span& s : e.spans()[static_cast<std::size_t>(*n) - 1]) {
        if (!origin || (origin->container && !e.origins()[s.origin].container))
          origin = &e.origins()[s.origin];
      }
    }
    out += message.substr(at, found - at);
    if (!origin) {
      out += message.substr(found, end - found);
    } else if (!origin->override_path.empty()) {
      out += "set " + origin->path;
    } else if (from_file && origin->line > 0) {
      out += "line " + std::to_string(origin->line);
    } else {
      out += origin->path.empty() ? "the top level" : origin->path;
    }
    at = end;
  }
  return out + message.substr(at);
}

/// Maps a diagnostic of the emitted text back to where its text came from.
Diagnostic trace_back(const Diagnostic& d, const Emitter& e, const std::string& source,
                      bool from_file) {
  const std::string message = trace_line_references(d.message, e, from_file);
  const Span* best = span_at(e, d.line, d.column);
  if (!best) return Diagnostic{source, 0, 0, message};
  const Origin& o = e.origins()[best->origin];
  if (!o.override_path.empty()) return Diagnostic{source, 0, 0, "set " + o.path + ": " + message};
  if (from_file && o.line > 0) {
    const int offset = o.scalar ? std::max(0, d.column - best->column) : 0;
    return Diagnostic{source, o.line, o.column + offset, message};
  }
  return Diagnostic{source, 0, 0, (o.path.empty() ? "" : o.path + ": ") + message};
}

YAML::Node parse_tree(const std::string& text) {
  return YAML::Load(text);
}

/// The read model, or every diagnostic formatted.
model::Model validate(const Source& s, const std::vector<Override>& extra,
                      std::vector<Override>* canonical) {
  std::vector<std::string> errors;
  YAML::Node root = parse_tree(s.text);
  std::vector<std::string> paths;
  std::vector<Override> all = s.overrides;
  all.insert(all.end(), extra.begin(), extra.end());
  for (Override& o : all) {
    YAML::Node value;
    try {
      value = YAML::Load(o.value);
    } catch (const YAML::Exception& ex) {
      errors.push_back(
          fmt::format("{}: set {}: the value '{}' is not YAML ({}); expected a "
                      "YAML value such as 2.5, [0, 0, 1] or {{type: dynamic}}",
                      s.name, o.key_path, o.value, ex.msg));
      continue;
    }
    const Applied a = apply(root, o.key_path, value);
    if (!a.error.empty()) {
      errors.push_back(fmt::format("{}: set {}: {}", s.name, o.key_path, a.error));
      continue;
    }
    o.key_path = a.canonical;
    paths.push_back(a.canonical);
  }
  if (canonical) *canonical = all;

  ReadResult result;
  if (all.empty() && s.from_file) {
    result = read_model_string(s.text, s.name);  // the file's own positions
  } else {
    Emitter e(s.from_file, paths, true);
    e.document(root);
    result = read_model_string(e.text(), s.name);
    for (Diagnostic& d : result.errors) d = trace_back(d, e, s.name, s.from_file);
  }
  for (const Diagnostic& d : result.errors) errors.push_back(format_diagnostic(d));
  if (!errors.empty()) throw ModelError(std::move(errors));
  return std::move(*result.model);
}

}  // namespace

struct ModelDocument::State {
  Source source;
  model::Model model;
};

ModelDocument::ModelDocument(std::unique_ptr<State> state) : state_(std::move(state)) {}
ModelDocument::ModelDocument(ModelDocument&&) noexcept = default;
ModelDocument& ModelDocument::operator=(ModelDocument&&) noexcept = default;
ModelDocument::ModelDocument(const ModelDocument& other)
    : state_(std::make_unique<State>(*other.state_)) {}
ModelDocument& ModelDocument::operator=(const ModelDocument& other) {
  if (this != &other) state_ = std::make_unique<State>(*other.state_);
  return *this;
}
ModelDocument::~ModelDocument() = default;

ModelDocument ModelDocument::load(const std::string& path) {
  return load(path, {});
}

ModelDocument ModelDocument::load(const std::string& path, const std::vector<Override>& overrides) {
  ReadResult result = read_model_file(path);
  const auto file_errors = [&] {
    std::vector<std::string> errors;
    for (const Diagnostic& d : result.errors) errors.push_back(format_diagnostic(d));
    return ModelError(std::move(errors));
  };
  if (!result.errors.empty() && overrides.empty()) throw file_errors();
  auto state = std::make_unique<State>();
  state->source.name = path;
  state->source.from_file = true;
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  if (!in || !(text << in.rdbuf())) throw file_errors();  // read_model_file said why
  state->source.text = text.str();
  if (overrides.empty()) {
    state->model = std::move(*result.model);
    return ModelDocument(std::move(state));
  }
  try {
    std::vector<Override> canonical;
    state->model = validate(state->source, overrides, &canonical);
    state->source.overrides = std::move(canonical);
  } catch (const YAML::Exception&) {
    throw file_errors();  // not YAML: no override can help, the file's own diagnostics
  }
  return ModelDocument(std::move(state));
}

ModelDocument ModelDocument::from_text(const std::string& text, const std::string& name) {
  auto state = std::make_unique<State>();
  state->source.name = name;
  state->source.text = text;
  try {
    state->model = validate(state->source, {}, nullptr);
  } catch (const YAML::Exception& ex) {
    throw ModelError({fmt::format("{}:{}:{}: YAML syntax error: {}; expected well-formed YAML",
                                  name, ex.mark.line + 1, ex.mark.column + 1, ex.msg)});
  }
  return ModelDocument(std::move(state));
}

void ModelDocument::update(const std::vector<Override>& overrides) {
  std::vector<Override> canonical;
  model::Model m = validate(state_->source, overrides, &canonical);
  state_->source.overrides = std::move(canonical);
  state_->model = std::move(m);
}

std::string ModelDocument::to_yaml() const {
  YAML::Node root = parse_tree(state_->source.text);
  for (const Override& o : state_->source.overrides) apply(root, o.key_path, YAML::Load(o.value));
  Emitter e(false, {});
  e.document(root);
  return e.text();
}

const model::Model& ModelDocument::model() const {
  return state_->model;
}
const std::string& ModelDocument::source() const {
  return state_->source.name;
}

}  // namespace flexdyn::io
