#pragma once
// Checked access to yaml-cpp nodes: every read either returns a valid value or records a
// Diagnostic at the offending key or value, and never throws.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "flexdyn/io/model_reader.hpp"
#include "schema.hpp"

namespace flexdyn::io::detail {

/// A 1-based position in the file; 0 when unknown.
struct Where {
  int line = 0;
  int column = 0;
};
Where where_of(const YAML::Mark& mark);
Where where_of(const YAML::Node& node);  // the node's own mark; {} for an invalid node

/// Collects the diagnostics of one file.
class Diagnostics {
 public:
  explicit Diagnostics(std::string file) : file_(std::move(file)) {}
  void error(Where at, std::string message);
  std::size_t count() const { return errors_.size(); }
  const std::string& file() const { return file_; }
  /// The diagnostics sorted by position (stable: same position keeps discovery order).
  std::vector<Diagnostic> take();

 private:
  std::string file_;
  std::vector<Diagnostic> errors_;
};

/// How a value reads in a message: "'abc'", "a list", "a map", "empty".
std::string describe(const YAML::Node& value);

/// A plain number: decimal, optional sign and exponent. nullopt if the text is none;
/// non-finite texts (.inf, nan, 1e999) parse and are left to the caller to reject.
std::optional<double> parse_number(std::string_view text);
std::optional<long long> parse_integer(std::string_view text);

/// A scalar id: integer ids are canonical ("007", "+7" and 7 are the id "7"); quoted text is
/// taken as it is. nullopt (and a diagnostic) for null, empty, lists and maps.
std::optional<std::string> read_id(Diagnostics& diag, const YAML::Node& value, Where at,
                                   const std::string& label);

std::optional<double> read_number(Diagnostics& diag, const YAML::Node& value, Where at,
                                  const std::string& label, const schema::Range& range);
std::optional<Eigen::Vector3d> read_vector3(Diagnostics& diag, const YAML::Node& value, Where at,
                                            const std::string& label, const schema::Range& range);

/// One map of the model file read against one schema table.
class MapView {
 public:
  struct Entry {
    std::string name;
    YAML::Node key;
    YAML::Node value;
  };

  /// `map` must be a map. Duplicate keys are reported here (unless a second view of the same map
  /// is made); unknown keys by check_keys.
  MapView(Diagnostics& diag, const YAML::Node& map, const schema::Table& table, std::string context,
          bool report_duplicates = true);

  /// Reports every key not in the table. A key of `alternative` (the other analysis type)
  /// is reported with `alternative_note` instead of a suggestion.
  void check_keys(const schema::Table* alternative = nullptr,
                  std::string_view alternative_note = {});

  const Entry* find(std::string_view key) const;
  bool has(std::string_view key) const { return find(key) != nullptr; }
  /// Present and not null.
  bool has_value(std::string_view key) const;
  Where where() const { return where_; }
  Where key_where(std::string_view key) const;
  /// The value's position, or the key's when the value is null (its mark is misleading).
  Where value_where(std::string_view key) const;
  const std::string& context() const { return context_; }
  Diagnostics& diag() const { return diag_; }
  const schema::Table& table() const { return table_; }
  /// "'key' in <context>"
  std::string label(std::string_view key) const;

  /// Reports a missing or null required key of the table; true when all are present.
  bool check_required();

  // Typed reads of one key, with the range and choices of its schema entry. nullopt when the
  // key is absent (no error) or its value is wrong (error recorded).
  std::optional<std::string> text(std::string_view key) const;
  std::optional<std::string> id(std::string_view key) const;
  std::optional<double> number(std::string_view key) const;
  std::optional<int> integer(std::string_view key) const;
  std::optional<bool> boolean(std::string_view key) const;
  std::optional<Eigen::Vector3d> vector3(std::string_view key) const;
  std::optional<Eigen::Matrix3d> matrix3(std::string_view key) const;
  std::optional<std::string> choice(std::string_view key) const;
  /// A nested map (null counts as absent); error if the value is not a map.
  std::optional<YAML::Node> map(std::string_view key) const;
  /// A nested map that must have a value when its key is given: like map(), but a null value
  /// is an error, "'key' in <context> has no value; expected <expected>".
  std::optional<YAML::Node> map_with_value(std::string_view key, std::string_view expected) const;
  /// A list (null counts as an empty list); error if the value is not a list.
  std::optional<YAML::Node> list(std::string_view key) const;

 private:
  const schema::Key& key_spec(std::string_view key) const;

  Diagnostics& diag_;
  const schema::Table& table_;
  std::string context_;
  Where where_;
  std::vector<Entry> entries_;
};

}  // namespace flexdyn::io::detail
