#pragma once
// The YAML model reader (MODEL_FORMAT.md): parses a model file, validates every key against the
// schema, meshes members into elements and resolves ids to indices. It never throws: every
// problem, a YAML syntax error included, becomes a Diagnostic, and all of them are reported,
// not only the first. docs/model_reader.md documents the decisions where MODEL_FORMAT.md is
// silent.

#include <optional>
#include <string>
#include <vector>

#include "flexdyn/model/model.hpp"

namespace flexdyn::io {

/// One problem found in a model file. line and column are 1-based, 0 if unknown.
struct Diagnostic {
  std::string file;
  int line = 0;
  int column = 0;
  std::string message;  // "what is wrong; what was expected"
};

/// The model when the file is valid (errors empty), else nullopt and at least one error.
struct ReadResult {
  std::optional<model::Model> model;
  std::vector<Diagnostic> errors;  // sorted by line, then column
};

/// Largest model file accepted (bytes); a larger file is a Diagnostic, not a parse.
inline constexpr std::size_t kMaxModelFileBytes = 64u << 20;

/// Reads, validates and meshes the model file at `path`; Model::source_path = path.
ReadResult read_model_file(const std::string& path);

/// The same for a model given as text; `file_name` names it in diagnostics and source_path.
ReadResult read_model_string(const std::string& yaml, const std::string& file_name);

/// "FILE:LINE:COL: message", or "FILE: message" when the line is unknown.
std::string format_diagnostic(const Diagnostic& diagnostic);

/// One key of the model schema, for documentation and tooling (the reader uses the same
/// table for its checks and messages).
struct SchemaKey {
  std::string table;          // where the key lives, e.g. "section", "static analysis"
  std::string key;            // the key itself
  std::string type;           // "number", "integer", "list of 3 numbers", ...
  std::string default_value;  // empty when the key is required or has no default
  std::string range;          // e.g. "> 0", empty when unrestricted
  bool required = false;
  std::string description;
};

/// Every key of every table of the model file, in schema order.
std::vector<SchemaKey> model_schema();

}  // namespace flexdyn::io
