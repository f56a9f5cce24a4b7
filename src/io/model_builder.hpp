#pragma once
// The builder behind read_model_string: reads the parts of the model file in dependency order
// (analysis, options, sections, nodes, members, beams, supports, prescribed, loads, joints,
// output, then the checks of the analysis against the whole model) into a model::Model,
// recording every problem in Diagnostics and skipping only the checks that an earlier error
// would make meaningless.

#include <yaml-cpp/yaml.h>

#include <array>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "flexdyn/model/model.hpp"
#include "schema.hpp"
#include "yaml_access.hpp"

namespace flexdyn::io::detail {

/// Most elements a model may have (members and beams together): a guard against a typo such
/// as `elements: 1000000000` exhausting memory. Fuzz builds use a smaller cap so that every
/// input stays fast and within libFuzzer's memory limit under AddressSanitizer.
#ifdef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
inline constexpr long long kMaxElements = 10'000;
#else
inline constexpr long long kMaxElements = 1'000'000;
#endif

/// The reserved node id of MODEL_FORMAT.md `joints:` that stands for the fixed global frame
/// (model::kGround); no node may have it.
inline constexpr const char* kGroundId = "ground";

/// The ids of one kind (nodes, sections, members, elements, joints) with where each was defined.
class IdTable {
 public:
  struct Info {
    int index = -1;      // into the model's vector; -1 for a placeholder of a broken entry
    Where where;         // where the id was defined
    std::string origin;  // "" for ids written in the file, else e.g. "member 'bend'"
  };

  explicit IdTable(std::string kind) : kind_(std::move(kind)) {}
  /// Adds the id; returns the earlier definition (and adds nothing) when it exists.
  const Info* add(const std::string& id, Info info);
  const Info* find(const std::string& id) const;
  /// The index of an existing id; otherwise a diagnostic with a suggestion and nullopt.
  /// `also` names a word accepted beside the ids (the caller resolves it), offered in the
  /// suggestions and the message: "expected an existing node id or ground".
  std::optional<int> resolve(Diagnostics& diag, const std::string& id, Where at,
                             const std::string& label, const std::string& also = "") const;
  const std::string& kind() const { return kind_; }
  std::size_t size() const { return order_.size(); }

 private:
  std::string kind_;
  std::unordered_map<std::string, Info> map_;
  std::vector<std::string> order_;
};

class ModelBuilder {
 public:
  ModelBuilder(Diagnostics& diag, std::string source_path);
  /// The model when no error was found.
  std::optional<model::Model> build(const YAML::Node& root);

 private:
  // model_reader.cpp
  void read_analysis(const MapView& top);
  void read_static_keys(const MapView& m);
  void read_dynamic_analysis(const MapView& m);
  void read_modal_analysis(const MapView& m);
  void read_buckling_analysis(const MapView& m);
  /// The static keys and `modes` (default `default_modes`) of a modal or buckling analysis.
  void read_linearized_keys(const MapView& m, int default_modes);
  std::optional<model::Spin> read_spin(const YAML::Node& node);
  void read_options(const MapView& top);
  void read_output(const MapView& top);
  std::optional<std::vector<int>> read_output_nodes(const MapView& m);
  std::optional<std::vector<int>> read_output_elements(const MapView& m);
  // What the analysis type needs of the whole model, once everything is read.
  void check_analysis_needs(const MapView& top);
  void check_supports(const MapView& top);
  void check_buckling_loads(const MapView& top);
  void check_spin_gravity(const MapView& top);
  void check_modes(const MapView& top);
  // read_sections.cpp
  void read_sections(const MapView& top);
  void read_section(const YAML::Node& entry, const std::string& context);
  std::optional<model::Section> read_derived_section(const MapView& m);
  // read_geometry.cpp
  void read_nodes(const MapView& top);
  void read_node(const YAML::Node& entry, const std::string& context);
  std::optional<model::Mat3> read_orientation(const MapView& node);
  void read_members(const MapView& top);
  void read_member(const YAML::Node& entry, const std::string& context);
  void read_beams(const MapView& top);
  void read_beam(const YAML::Node& entry, const std::string& context);
  std::optional<int> resolve_section(const MapView& m);
  /// The two node ids of `nodes` (a beam's or a joint's): each the node index, model::kGround
  /// for `ground` when `ground` is true, or nullopt when missing, unknown (reported) or a node of
  /// a broken member (reported there). `ok` turns false when the list itself is broken.
  std::array<std::optional<int>, 2> read_node_pair(const MapView& m, bool ground, bool& ok);
  // read_conditions.cpp
  void read_supports(const MapView& top);
  void read_support(const YAML::Node& entry, const std::string& context);
  std::optional<model::DofFlags> read_fix(const MapView& m);
  void read_prescribed(const MapView& top);
  void read_prescribed_entry(const YAML::Node& entry, const std::string& context);
  void read_loads(const MapView& top);
  void read_load(const YAML::Node& entry, const std::string& context);
  std::optional<model::TimeFunction> read_expression(const MapView& m, std::string_view key);
  // read_joints.cpp
  void read_joints(const MapView& top);
  /// `held`: per node, the components held by supports and prescribed motion.
  void read_joint(const YAML::Node& entry, const std::string& context,
                  const std::vector<model::DofFlags>& held);
  /// Reports a drive whose motion supports or prescribed motion already hold on both sides.
  void check_drive_is_free(const MapView& m, const model::Joint& joint,
                           const std::vector<model::DofFlags>& held);
  /// "the ground", "the support of node 'a' (line 8)", ...: what holds the joint's motion at
  /// one of its sides.
  std::string holder_text(int node, int first, const std::vector<int>& components) const;

  /// Calls read(entry, context) for every map entry of the list `key`; reports other entries.
  /// `id_key` names the key whose value names the entry in messages ("id" or "node").
  template <class Read>
  void for_each_entry(const MapView& top, std::string_view key, std::string_view kind,
                      std::string_view id_key, Read read);

  bool is_dynamic() const { return type_ == model::AnalysisType::kDynamic; }
  /// A static, modal or buckling analysis: one without time, so without initial conditions and
  /// prescribed motion. False while the type is broken (those checks depend on it).
  bool is_timeless() const { return type_ && *type_ != model::AnalysisType::kDynamic; }
  /// "static", "dynamic", "modal", "buckling"; call only when type_ is known.
  std::string analysis_word() const { return model::analysis_name(*type_); }

  Diagnostics& diag_;
  const schema::Schema& schema_;
  model::Model model_;
  std::optional<model::AnalysisType> type_;  // nullopt when the analysis type is broken
  std::optional<Where> modes_where_;         // the value of a valid `modes`, when given
  IdTable nodes_{"node"};
  IdTable sections_{"section"};
  IdTable members_{"member"};
  IdTable elements_{"element"};
  IdTable joints_{"joint"};
  bool sections_given_ = false;
  std::vector<bool> node_ok_;  // the node's position was read (geometry may use it)
  std::unordered_map<std::string, std::vector<int>> member_elements_;
  long long element_count_ = 0;                         // elements created or requested so far
  std::vector<std::optional<Where>> support_where_;     // per node: its support entry
  std::vector<std::optional<Where>> prescribed_where_;  // per node: its prescribed entry
  std::vector<model::DofFlags> supported_;              // per node: components fixed
  int support_entries_ = 0;    // entries of the supports list, valid or not
  bool ground_joint_ = false;  // a joint entry names ground: the model is held without supports
};

template <class Read>
void ModelBuilder::for_each_entry(const MapView& top, std::string_view key, std::string_view kind,
                                  std::string_view id_key, Read read) {
  const auto list = top.list(key);
  if (!list) return;
  std::size_t i = 0;
  for (const YAML::Node& entry : *list) {
    ++i;
    if (!entry.IsMap()) {
      diag_.error(where_of(entry).line > 0 ? where_of(entry) : top.value_where(key),
                  "entry " + std::to_string(i) + " of '" + std::string(key) + "' is " +
                      describe(entry) + "; expected a map (a " + std::string(kind) + ")");
      continue;
    }
    std::string context = std::string(kind) + " #" + std::to_string(i);
    const YAML::Node name = entry[std::string(id_key)];
    if (name.IsDefined() && name.IsScalar() && !name.Scalar().empty()) {
      std::string id = name.Scalar();
      if (name.Tag() == "?") {
        if (const auto n = parse_integer(id)) id = std::to_string(*n);
      }
      context = std::string(kind) + (id_key == "id" ? " '" : " of node '") + id + "'";
    }
    read(entry, context);
  }
}

}  // namespace flexdyn::io::detail
