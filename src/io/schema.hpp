#pragma once
// The model-file schema as data (STYLE.md habit 10): every key of every table with its kind,
// default, valid range and description. The reader takes key sets, ranges and allowed values
// from here, the error messages quote it, and model_schema() hands it to docs and tests.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace flexdyn::io::schema {

enum class Kind {
  kText,         // a scalar taken as text
  kId,           // a string or integer id
  kIdList,       // a list of ids
  kNumber,       // a finite number
  kInteger,      // a whole number
  kBool,         // true or false
  kVector3,      // a list of 3 numbers
  kMatrix3,      // a list of 3 rows of 3 numbers
  kChoice,       // one of `choices`
  kExpression,   // a time function of t, or a plain number
  kMap,          // a nested table
  kList,         // a list of entries (tables)
  kChoiceOrIds,  // one of `choices` or a list of ids (output nodes, elements)
  kFix,          // all | translations | rotations | a list of components
  kNumberList,   // a non-empty list of numbers, each within `range`
  kVector3Pair,  // a list of 2 lists of 3 numbers (the axes of a universal joint)
};

/// A range of numbers; open or closed at either end. Unbounded by default.
struct Range {
  std::optional<double> lo;
  bool lo_open = false;
  std::optional<double> hi;
  bool hi_open = false;

  bool contains(double x) const;
  std::string text() const;  // "> 0", ">= 1", "in (-1, 0.5)", or "" when unbounded
  bool bounded() const { return lo || hi; }
};

Range positive();      // > 0
Range non_negative();  // >= 0
Range at_least(double lo);
Range open_interval(double lo, double hi);

struct Key {
  std::string name;
  Kind kind = Kind::kText;
  bool required = false;
  std::string default_value;  // as written in docs; empty: none
  Range range;                // for numbers, integers and every entry of a vector
  std::vector<std::string> choices;
  std::string description;
};

struct Table {
  std::string name;  // "section", "static analysis", ...
  std::vector<Key> keys;

  const Key* find(std::string_view key) const;
  std::vector<std::string> names() const;
};

/// One analysis type: the word of `type` and the table of its keys.
struct AnalysisTable {
  std::string type;  // "static", "dynamic", "modal", "buckling"
  const Table* table = nullptr;
};

/// The tables of the model file, one per YAML map that the format has.
struct Schema {
  Table top, static_analysis, dynamic_analysis, modal_analysis, buckling_analysis, spin, rotations,
      formulation, section, material, shape, circle, rectangle, tube, node, orientation, member,
      arc, beam, support, prescribed, prescribed_rotation, prescribed_displacement, load, joint,
      joint_spring, output;

  std::vector<const Table*> all() const;
  /// The analysis types in the order of `type`'s choices.
  std::vector<AnalysisTable> analyses() const;
};

const Schema& model_schema_tables();

/// Components of a support's fix list and of flags in model::DofFlags order.
inline const std::vector<std::string>& component_names() {
  static const std::vector<std::string> names{"ux", "uy", "uz", "rx", "ry", "rz"};
  return names;
}

/// Human-readable name of a kind, "list of 3 numbers".
std::string kind_text(const Key& key);

}  // namespace flexdyn::io::schema
