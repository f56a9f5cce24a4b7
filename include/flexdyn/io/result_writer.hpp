#pragma once
// Result files of a run (MODEL_FORMAT.md, section "Results"): nodes.csv, elements.csv,
// reactions.csv, energy.csv, joints.csv (a model with joints) and summary.json in one output
// directory.
//
// CSV conventions (all four files):
// - one header row, comma separated, '\n' line ends, no trailing comma;
// - numbers in the shortest text that parses back to the bit-identical double ("0.1",
//   "-0", "5e-324", "1.7976931348623157e+308"); non-finite values as "nan", "inf", "-inf"
//   (the sign of a NaN is dropped), which strtod, numpy and pandas read back;
// - node and element ids are written as given; an id holding a comma, a double quote, CR or
//   LF is quoted RFC 4180 style ("a,b" -> "\"a,b\"", a"b -> "\"a\"\"b\"");
// - every write() appends one row set and flushes every file, so a run that fails or is
//   killed keeps all rows written so far.
// All four CSV files are created by the constructor, even when the output selects no node or
// element (`elements: none`): such a file holds the header row only. reactions.csv holds the
// header row only for a model without supports or prescribed motion.

#include <filesystem>
#include <memory>

#include "flexdyn/model/model.hpp"
#include "flexdyn/model/results.hpp"

namespace flexdyn::io {

class ResultWriter {
 public:
  /// Creates `dir` (and its parents), creates or truncates nodes.csv, elements.csv,
  /// reactions.csv and energy.csv, writes their header rows, and removes a summary.json left
  /// by an earlier run into the same directory (a summary always belongs to this run).
  /// The selections model.output.nodes / .elements (nullopt: all, in model order; else the
  /// listed indices in the listed order) and the ids are copied: `model` need not outlive
  /// the writer.
  /// Throws std::runtime_error naming the path and the system's reason if the directory
  /// cannot be created or a file cannot be opened; std::invalid_argument if a selected index
  /// is out of range.
  ResultWriter(const model::Model& model, const std::filesystem::path& dir);
  ~ResultWriter();
  ResultWriter(ResultWriter&&) noexcept;
  ResultWriter& operator=(ResultWriter&&) noexcept;
  ResultWriter(const ResultWriter&) = delete;
  ResultWriter& operator=(const ResultWriter&) = delete;

  /// Appends the rows of one output time (nodes and elements selected, every reaction, the
  /// energy) and flushes every file.
  /// Throws std::invalid_argument, before anything is written, if the frame does not match the
  /// model: frame.nodes must hold one result per model node and frame.elements one per model
  /// element (either may be empty when the output selects none), and every reaction must name
  /// a model node;
  /// std::runtime_error naming the file if writing fails (e.g. disk full).
  void write(const model::Frame& frame);

  /// (Re)writes summary.json: writes summary.json.tmp, then renames it over summary.json, so a
  /// reader sees either the previous summary or the new one, never half a file.
  /// Keys in order: "status" ("ok" | "failed"), "message", "analysis", "nodes", "elements",
  /// "dofs", each of summary.texts (JSON strings), each of summary.statistics (integral values
  /// without a decimal point), and "wall_seconds". Non-finite numbers are written as null (JSON has
  /// no NaN); bytes that are not valid UTF-8 become U+FFFD. Throws std::invalid_argument if a
  /// statistic repeats a key; std::runtime_error naming the file if writing or renaming fails.
  void write_summary(const model::RunSummary& summary);

  const std::filesystem::path& dir() const { return dir_; }

 private:
  struct Impl;
  std::filesystem::path dir_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace flexdyn::io
