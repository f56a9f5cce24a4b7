#pragma once
// A model as an editable document: the YAML tree of a model file (or of a dictionary from
// Python), overrides by key path, and validation by the model reader with every diagnostic
// traced back to where the offending text came from: FILE:LINE:COL for text of the file, the
// key path for a dictionary's entries and for overrides (docs/python.md, "Key paths").

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "flexdyn/io/model_reader.hpp"
#include "flexdyn/model/model.hpp"

namespace flexdyn::io {

/// Bad input: every diagnostic of the model, formatted (what() joins them with newlines).
class ModelError : public std::runtime_error {
 public:
  explicit ModelError(std::vector<std::string> messages);
  const std::vector<std::string>& messages() const { return messages_; }

 private:
  std::vector<std::string> messages_;
};

/// One line of `flexdyn check`: the key and its value (an integer, a number or a text).
struct SummaryEntry {
  std::string key;
  std::variant<long long, double, std::string> value;
};

/// What `flexdyn check` prints about a valid model, in its order.
std::vector<SummaryEntry> model_summary(const model::Model& model);

/// One override: a key path ("sections.rod.material.E") and a value written in YAML
/// ("7.0e10", "[0, 0, -9.81]", "{type: dynamic, t_end: 1}").
struct Override {
  std::string key_path;
  std::string value;
};

/// "KEY=VALUE" (the command line's --set) split at the first '='; ModelError if there is none.
Override parse_override(const std::string& assignment);

class ModelDocument {
 public:
  /// Reads and validates a model file: ModelError with the command line's diagnostics.
  static ModelDocument load(const std::string& path);
  /// Reads a model file and applies overrides before the one validation, so that they may
  /// also repair the file (a template with placeholder values).
  static ModelDocument load(const std::string& path, const std::vector<Override>& overrides);
  /// A model given as YAML or JSON text whose diagnostics name key paths, not lines (a Python
  /// dictionary arrives as JSON); `name` prefixes the messages and is the model's source_path.
  static ModelDocument from_text(const std::string& text, const std::string& name);

  ModelDocument(ModelDocument&&) noexcept;
  ModelDocument& operator=(ModelDocument&&) noexcept;
  ModelDocument(const ModelDocument&);
  ModelDocument& operator=(const ModelDocument&);
  ~ModelDocument();

  /// Applies the overrides in order and validates the result once: on any error (a key path
  /// that selects nothing, a value that is not YAML, a model the reader rejects) ModelError
  /// with all the diagnostics, and the document is left as it was.
  void update(const std::vector<Override>& overrides);
  void set(const std::string& key_path, const std::string& value) { update({{key_path, value}}); }

  /// The document as a YAML model file (comments of the original file are not kept).
  std::string to_yaml() const;
  /// The validated model of the current document.
  const model::Model& model() const;
  /// The file the document came from, or the name given to from_text.
  const std::string& source() const;

 private:
  struct State;
  explicit ModelDocument(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace flexdyn::io
