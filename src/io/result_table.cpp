#include "flexdyn/io/result_table.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "output_files.hpp"

namespace flexdyn::io {
namespace {

namespace fs = std::filesystem;

/// The id columns of the result files (MODEL_FORMAT.md, Results); every other one holds numbers.
bool is_text_column(std::string_view name) {
  return name == "node" || name == "element" || name == "joint";
}

std::string read_whole_file(const fs::path& path) {
  errno = 0;
  const detail::FileHandle file(std::fopen(path.c_str(), "rb"));
  if (!file) throw detail::file_error("open for reading", path, errno);
  std::string text;
  char chunk[1 << 16];
  std::size_t count = 0;
  while ((count = std::fread(chunk, 1, sizeof chunk, file.get())) > 0) text.append(chunk, count);
  if (std::ferror(file.get()) != 0) throw detail::file_error("read", path, errno);
  return text;
}

/// The records of CSV text as result_writer.cpp writes it: fields separated by commas, records
/// by '\n' (a '\r' before it is dropped), a field quoted RFC 4180 style when it holds a comma,
/// a double quote or a line break ("a,b" -> "\"a,b\"", a"b -> "\"a\"\"b\"").
class CsvRecords {
 public:
  CsvRecords(std::string_view text, const fs::path& path) : text_(text), path_(path) {}

  /// The next record's fields into `fields`; false at the end of the text.
  bool next(std::vector<std::string>& fields) {
    if (pos_ >= text_.size()) return false;
    record_line_ = line_;
    fields.assign(1, std::string());
    bool at_field_start = true;
    while (pos_ < text_.size()) {
      const char c = text_[pos_++];
      if (c == '\n') {
        ++line_;
        break;
      }
      if (c == ',') {
        fields.emplace_back();
        at_field_start = true;
        continue;
      }
      if (c == '"') {
        if (!at_field_start) fail("a '\"' inside an unquoted field", "the whole field quoted");
        read_quoted(fields.back());
      } else if (c == '\r' && pos_ < text_.size() && text_[pos_] == '\n') {
        continue;  // a CRLF line end
      } else {
        fields.back() += c;
      }
      at_field_start = false;
    }
    return true;
  }

  /// The line the last record began on, from 1.
  std::size_t line() const { return record_line_; }

  [[noreturn]] void fail(std::string_view what, std::string_view expected) const {
    throw std::runtime_error(
        fmt::format("{}:{}: {}; expected {}", path_.string(), record_line_, what, expected));
  }

 private:
  /// After an opening quote: the field's text up to its closing quote, "" read as one '"';
  /// the closing quote must end the field.
  void read_quoted(std::string& field) {
    while (true) {
      if (pos_ >= text_.size()) fail("a quoted field without its closing '\"'", "'\"'");
      const char c = text_[pos_++];
      if (c == '"') {
        if (pos_ < text_.size() && text_[pos_] == '"') {
          field += '"';
          ++pos_;
          continue;
        }
        const std::string_view rest = text_.substr(pos_);
        if (!rest.empty() && rest[0] != ',' && rest[0] != '\n' && !rest.starts_with("\r\n")) {
          fail("text after a quoted field's closing '\"'", "',' or the end of the line");
        }
        return;
      }
      if (c == '\n') ++line_;
      field += c;
    }
  }

  std::string_view text_;
  const fs::path& path_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
  std::size_t record_line_ = 1;
};

/// The whole field as the double it was written from: std::from_chars rounds correctly, so
/// shortest round-trip text gives back the same bits ("nan", "inf" and "-inf" included).
double parse_number(const std::string& field, const std::string& column,
                    const CsvRecords& records) {
  double value = 0.0;
  const char* const end = field.data() + field.size();
  const auto [stop, error] = std::from_chars(field.data(), end, value);
  if (field.empty() || error == std::errc::invalid_argument || stop != end) {
    records.fail(fmt::format("'{}' in column '{}' is not a number", field, column),
                 "a decimal number such as -1.5e-3, or nan, inf, -inf");
  }
  if (error == std::errc::result_out_of_range) {
    records.fail(fmt::format("'{}' in column '{}' is out of the range of a double", field, column),
                 "a magnitude between 5e-324 and 1.7976931348623157e308");
  }
  return value;
}

}  // namespace

int ResultTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  return -1;
}

ResultTable read_result_table(const std::filesystem::path& path) {
  const std::string text = read_whole_file(path);
  CsvRecords records(text, path);
  ResultTable table;
  if (!records.next(table.columns)) {
    records.fail("an empty file", "a header row of column names");
  }
  const std::size_t width = table.columns.size();
  for (std::size_t i = 0; i < width; ++i) {
    const std::string& name = table.columns[i];
    if (name.empty()) {
      records.fail(fmt::format("column {} of the header has no name", i + 1), "a column name");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (table.columns[j] == name) {
        records.fail(fmt::format("column '{}' appears twice in the header", name),
                     "each column once");
      }
    }
    table.is_text.push_back(is_text_column(name));
  }
  table.text.resize(width);
  table.numbers.resize(width);

  std::vector<std::string> fields;
  while (records.next(fields)) {
    if (fields.size() != width) {
      records.fail(fmt::format("{} field{}", fields.size(), fields.size() == 1 ? "" : "s"),
                   fmt::format("{}, one per column of the header", width));
    }
    for (std::size_t i = 0; i < width; ++i) {
      if (table.is_text[i]) {
        table.text[i].push_back(std::move(fields[i]));
      } else {
        table.numbers[i].push_back(parse_number(fields[i], table.columns[i], records));
      }
    }
    ++table.rows;
  }
  return table;
}

}  // namespace flexdyn::io
