#include "yaml_access.hpp"

#include <algorithm>
#include <cassert>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "suggest.hpp"

namespace flexdyn::io::detail {
namespace {

constexpr std::size_t kQuoteLimit = 40;  // longest value quoted in a message

std::string expected_number(const schema::Range& range) {
  return range.bounded() ? "a number " + range.text() : "a number";
}

std::string_view strip_plus(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  return text;
}

/// YAML's spellings of infinity and not-a-number (core schema).
std::optional<double> yaml_special(std::string_view text) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (std::string_view s : {".inf", ".Inf", ".INF", "+.inf", "+.Inf", "+.INF"}) {
    if (text == s) return kInf;
  }
  for (std::string_view s : {"-.inf", "-.Inf", "-.INF"}) {
    if (text == s) return -kInf;
  }
  for (std::string_view s : {".nan", ".NaN", ".NAN"}) {
    if (text == s) return std::numeric_limits<double>::quiet_NaN();
  }
  return std::nullopt;
}

}  // namespace

Where where_of(const YAML::Mark& mark) {
  if (mark.is_null() || mark.line < 0) return {};
  return Where{mark.line + 1, mark.column + 1};
}

Where where_of(const YAML::Node& node) {
  if (!node.IsDefined()) return {};
  return where_of(node.Mark());
}

void Diagnostics::error(Where at, std::string message) {
  errors_.push_back(Diagnostic{file_, at.line, at.column, std::move(message)});
}

std::vector<Diagnostic> Diagnostics::take() {
  std::stable_sort(errors_.begin(), errors_.end(), [](const Diagnostic& a, const Diagnostic& b) {
    return a.line != b.line ? a.line < b.line : a.column < b.column;
  });
  return std::move(errors_);
}

std::string describe(const YAML::Node& value) {
  if (!value.IsDefined()) return "missing";
  switch (value.Type()) {
    case YAML::NodeType::Null:
      return "empty";
    case YAML::NodeType::Scalar: {
      const std::string& s = value.Scalar();
      return "'" + (s.size() > kQuoteLimit ? s.substr(0, kQuoteLimit) + "..." : s) + "'";
    }
    case YAML::NodeType::Sequence: {
      const std::size_t n = value.size();
      return "a list of " + std::to_string(n) + (n == 1 ? " entry" : " entries");
    }
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Undefined:
      return "missing";
  }
  return "a value";
}

std::optional<double> parse_number(std::string_view text) {
  if (auto special = yaml_special(text)) return special;
  const std::string_view digits = strip_plus(text);
  if (digits.empty() || digits.front() == '+') return std::nullopt;
  double value = 0.0;
  const char* end = digits.data() + digits.size();
  const auto [ptr, ec] = std::from_chars(digits.data(), end, value, std::chars_format::general);
  if (ptr != end) return std::nullopt;
  if (ec == std::errc::result_out_of_range) {
    // Overflow or underflow: strtod gives +-HUGE_VAL or the nearest tiny value.
    return std::strtod(std::string(digits).c_str(), nullptr);
  }
  if (ec != std::errc()) return std::nullopt;
  return value;
}

std::optional<long long> parse_integer(std::string_view text) {
  const std::string_view digits = strip_plus(text);
  if (digits.empty() || digits.front() == '+') return std::nullopt;
  long long value = 0;
  const char* end = digits.data() + digits.size();
  const auto [ptr, ec] = std::from_chars(digits.data(), end, value);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

std::optional<std::string> read_id(Diagnostics& diag, const YAML::Node& value, Where at,
                                   const std::string& label) {
  if (!value.IsScalar() || value.Scalar().empty()) {
    diag.error(at, label + " is " + describe(value) + "; expected a string or integer id");
    return std::nullopt;
  }
  if (value.Tag() == "?") {  // plain scalar: an integer id has one canonical spelling
    if (const auto i = parse_integer(value.Scalar())) return std::to_string(*i);
  }
  return value.Scalar();
}

std::optional<double> read_number(Diagnostics& diag, const YAML::Node& value, Where at,
                                  const std::string& label, const schema::Range& range) {
  const std::optional<double> x =
      value.IsScalar() ? parse_number(value.Scalar()) : std::optional<double>{};
  if (!x) {
    diag.error(at, label + " is " + describe(value) + "; expected " + expected_number(range));
    return std::nullopt;
  }
  if (!std::isfinite(*x)) {
    diag.error(at, label + " is " + describe(value) + "; expected a finite number");
    return std::nullopt;
  }
  if (!range.contains(*x)) {
    diag.error(at, label + " is " + value.Scalar() + "; expected " + expected_number(range));
    return std::nullopt;
  }
  return x;
}

std::optional<Eigen::Vector3d> read_vector3(Diagnostics& diag, const YAML::Node& value, Where at,
                                            const std::string& label, const schema::Range& range) {
  if (!value.IsSequence() || value.size() != 3) {
    diag.error(at, label + " is " + describe(value) + "; expected a list of 3 numbers");
    return std::nullopt;
  }
  Eigen::Vector3d v;
  bool ok = true;
  for (std::size_t i = 0; i < 3; ++i) {
    const YAML::Node entry = value[i];
    const auto x = read_number(diag, entry, where_of(entry).line > 0 ? where_of(entry) : at,
                               "entry " + std::to_string(i + 1) + " of " + label, range);
    if (x) {
      v[static_cast<Eigen::Index>(i)] = *x;
    } else {
      ok = false;
    }
  }
  return ok ? std::optional<Eigen::Vector3d>(v) : std::nullopt;
}

MapView::MapView(Diagnostics& diag, const YAML::Node& map, const schema::Table& table,
                 std::string context, bool report_duplicates)
    : diag_(diag), table_(table), context_(std::move(context)), where_(where_of(map)) {
  for (auto it = map.begin(); it != map.end(); ++it) {
    const YAML::Node key = it->first;
    Entry entry{key.IsScalar() ? key.Scalar() : describe(key), key, it->second};
    if (const Entry* first = find(entry.name)) {
      if (!report_duplicates) continue;
      diag_.error(where_of(key), "duplicate key '" + entry.name + "' in " + context_ +
                                     "; expected each key once (first at line " +
                                     std::to_string(where_of(first->key).line) + ")");
      continue;
    }
    entries_.push_back(std::move(entry));
  }
}

void MapView::check_keys(const schema::Table* alternative, std::string_view alternative_note) {
  const std::vector<std::string> names = table_.names();
  for (const Entry& e : entries_) {
    if (table_.find(e.name)) continue;
    const std::string expected = "; expected one of " + join(names);
    if (alternative && alternative->find(e.name)) {
      diag_.error(where_of(e.key),
                  "key '" + e.name + "' " + std::string(alternative_note) + expected);
    } else {
      diag_.error(where_of(e.key), "unknown key '" + e.name + "' in " + context_ + expected +
                                       did_you_mean(e.name, names));
    }
  }
}

const MapView::Entry* MapView::find(std::string_view key) const {
  for (const Entry& e : entries_) {
    if (e.name == key) return &e;
  }
  return nullptr;
}

bool MapView::has_value(std::string_view key) const {
  const Entry* e = find(key);
  return e && !e->value.IsNull();
}

Where MapView::key_where(std::string_view key) const {
  const Entry* e = find(key);
  return e ? where_of(e->key) : where_;
}

Where MapView::value_where(std::string_view key) const {
  const Entry* e = find(key);
  if (!e) return where_;
  return e->value.IsNull() ? where_of(e->key) : where_of(e->value);
}

std::string MapView::label(std::string_view key) const {
  std::string out(1, '\'');
  out.append(key).append("' in ").append(context_);
  return out;
}

bool MapView::check_required() {
  bool ok = true;
  for (const schema::Key& k : table_.keys) {
    if (!k.required) continue;
    const Entry* e = find(k.name);
    if (!e) {
      diag_.error(where_, "missing required key '" + k.name + "' in " + context_ + "; expected " +
                              k.name + ": " + k.description);
      ok = false;
    } else if (e->value.IsNull() &&
               (k.kind == schema::Kind::kMap || k.kind == schema::Kind::kList)) {
      // Null scalars are reported by the typed read of the key; null maps and lists here.
      diag_.error(where_of(e->key), label(k.name) + " has no value; expected " +
                                        schema::kind_text(k) + " (" + k.description + ")");
      ok = false;
    }
  }
  return ok;
}

const schema::Key& MapView::key_spec(std::string_view key) const {
  const schema::Key* k = table_.find(key);
  assert(k && "the reader asks for a key that its schema table lacks");
  static const schema::Key kNone{};  // release builds: no range, no choices
  return k ? *k : kNone;
}

std::optional<std::string> MapView::text(std::string_view key) const {
  const Entry* e = find(key);
  if (!e) return std::nullopt;
  if (!e->value.IsScalar()) {
    diag_.error(value_where(key), label(key) + " is " + describe(e->value) + "; expected text");
    return std::nullopt;
  }
  return e->value.Scalar();
}

std::optional<std::string> MapView::id(std::string_view key) const {
  const Entry* e = find(key);
  if (!e) return std::nullopt;
  return read_id(diag_, e->value, value_where(key), label(key));
}

std::optional<double> MapView::number(std::string_view key) const {
  const Entry* e = find(key);
  if (!e) return std::nullopt;
  return read_number(diag_, e->value, value_where(key), label(key), key_spec(key).range);
}

std::optional<int> MapView::integer(std::string_view key) const {
  const Entry* e = find(key);
  if (!e) return std::nullopt;
  const schema::Range& range = key_spec(key).range;
  const std::string expected =
      range.bounded() ? "an integer " + range.text() : std::string("an integer");
  const auto i = e->value.IsScalar() ? parse_integer(e->value.Scalar()) : std::nullopt;
  if (!i || *i > std::numeric_limits<int>::max() || *i < std::numeric_limits<int>::min()) {
    diag_.error(value_where(key),
                label(key) + " is " + describe(e->value) + "; expected " + expected);
    return std::nullopt;
  }
  if (!range.contains(static_cast<double>(*i))) {
    diag_.error(value_where(key),
                label(key) + " is " + e->value.Scalar() + "; expected " + expected);
    return std::nullopt;
  }
  return static_cast<int>(*i);
}

std::optional<bool> MapView::boolean(std::string_view key) const {
  const Entry* e = find(key);
  if (!e) return std::nullopt;
  bool b = false;
  if (!e->value.IsScalar() || !YAML::convert<bool>::decode(e->value, b)) {
    diag_.error(value_where(key),
                label(key) + " is " + describe(e->value) + "; expected true or false");
    return std::nullopt;
  }
  return b;
}

std::optional<Eigen::Vector3d> MapView::vector3(std::string_view key) const {
  const Entry* e = find(key);
  if (!e) return std::nullopt;
  return read_vector3(diag_, e->value, value_where(key), label(key), key_spec(key).range);
}

std::optional<Eigen::Matrix3d> MapView::matrix3(std::string_view key) const {
  const Entry* e = find(key);
  if (!e) return std::nullopt;
  if (!e->value.IsSequence() || e->value.size() != 3) {
    diag_.error(value_where(key), label(key) + " is " + describe(e->value) +
                                      "; expected a list of 3 rows of 3 numbers");
    return std::nullopt;
  }
  Eigen::Matrix3d m;
  bool ok = true;
  for (std::size_t r = 0; r < 3; ++r) {
    const YAML::Node row = e->value[r];
    const auto v = read_vector3(diag_, row, where_of(row),
                                "row " + std::to_string(r + 1) + " of " + label(key), {});
    if (v) {
      m.row(static_cast<Eigen::Index>(r)) = v->transpose();
    } else {
      ok = false;
    }
  }
  return ok ? std::optional<Eigen::Matrix3d>(m) : std::nullopt;
}

std::optional<std::string> MapView::choice(std::string_view key) const {
  const Entry* e = find(key);
  if (!e) return std::nullopt;
  const std::vector<std::string>& choices = key_spec(key).choices;
  const bool known = e->value.IsScalar() &&
                     std::find(choices.begin(), choices.end(), e->value.Scalar()) != choices.end();
  if (!known) {
    const std::string suggestion =
        e->value.IsScalar() ? did_you_mean(e->value.Scalar(), choices) : "";
    diag_.error(value_where(key), label(key) + " is " + describe(e->value) + "; expected " +
                                      join(choices, "or") + suggestion);
    return std::nullopt;
  }
  return e->value.Scalar();
}

std::optional<YAML::Node> MapView::map(std::string_view key) const {
  const Entry* e = find(key);
  if (!e || e->value.IsNull()) return std::nullopt;
  if (!e->value.IsMap()) {
    diag_.error(value_where(key), label(key) + " is " + describe(e->value) + "; expected a map");
    return std::nullopt;
  }
  return e->value;
}

std::optional<YAML::Node> MapView::map_with_value(std::string_view key,
                                                  std::string_view expected) const {
  if (has(key) && !has_value(key)) {
    diag_.error(key_where(key), label(key) + " has no value; expected " + std::string(expected));
    return std::nullopt;
  }
  return map(key);
}

std::optional<YAML::Node> MapView::list(std::string_view key) const {
  const Entry* e = find(key);
  if (!e) return std::nullopt;
  if (e->value.IsNull()) return YAML::Node(YAML::NodeType::Sequence);
  if (!e->value.IsSequence()) {
    diag_.error(value_where(key), label(key) + " is " + describe(e->value) + "; expected a list");
    return std::nullopt;
  }
  return e->value;
}

}  // namespace flexdyn::io::detail
