#pragma once
// Reading a result CSV file back (MODEL_FORMAT.md, Results): the header's column names, the
// text columns (ids) and the numbers, exactly as written (full double precision round trip).

#include <filesystem>
#include <string>
#include <vector>

namespace flexdyn::io {

struct ResultTable {
  std::vector<std::string> columns;  // the header, in order
  std::vector<bool> is_text;         // per column: ids (node, element, joint) rather than numbers
  std::vector<std::vector<std::string>> text;  // per column, one entry per row (text columns)
  std::vector<std::vector<double>> numbers;    // per column, one entry per row (number columns)
  std::size_t rows = 0;

  /// The index of a column by name; -1 if absent.
  int column(const std::string& name) const;
};

/// Reads one result CSV file; std::runtime_error naming the file and line on malformed text.
ResultTable read_result_table(const std::filesystem::path& path);

}  // namespace flexdyn::io
