#pragma once
// Helpers of the reader tests: read a model from text, valid or with a diagnostic to look for.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "flexdyn/io/model_document.hpp"
#include "flexdyn/io/model_reader.hpp"

namespace flexdyn::io::testing {

inline constexpr const char* kFile = "test.yaml";

inline ReadResult read(const std::string& yaml) {
  return read_model_string(yaml, kFile);
}

inline std::string all_errors(const ReadResult& r) {
  std::string out;
  for (const Diagnostic& d : r.errors) out += "  " + format_diagnostic(d) + "\n";
  return out.empty() ? "  (no errors)\n" : out;
}

/// Some error at `line` contains every fragment.
inline ::testing::AssertionResult has_error(const ReadResult& r, int line,
                                            const std::vector<std::string>& fragments) {
  for (const Diagnostic& d : r.errors) {
    if (d.line != line) continue;
    bool all = true;
    for (const std::string& f : fragments) all = all && d.message.find(f) != std::string::npos;
    if (all) return ::testing::AssertionSuccess();
  }
  std::string wanted;
  for (const std::string& f : fragments) wanted += " [" + f + "]";
  return ::testing::AssertionFailure()
         << "no error at line " << line << " with" << wanted << "; errors:\n"
         << all_errors(r);
}

/// The only error is at `line` and contains every fragment; the model is not returned.
inline ::testing::AssertionResult only_error(const ReadResult& r, int line,
                                             const std::vector<std::string>& fragments) {
  if (r.model) return ::testing::AssertionFailure() << "a model was returned despite errors";
  if (r.errors.size() != 1) {
    return ::testing::AssertionFailure() << r.errors.size() << " errors, expected 1:\n"
                                         << all_errors(r);
  }
  return has_error(r, line, fragments);
}

/// The diagnostics of `yaml` read as a file and through a model document that re-emits it
/// (an override of its title) are the same, FILE:LINE:COL included: the document traces every
/// diagnostic of its emitted text back to the file. Files whose errors concern the title or
/// the top level itself (which the override changes) are left out.
inline ::testing::AssertionResult same_through_document(const std::string& yaml) {
  static int counter = 0;
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("flexdyn_trace_" + std::to_string(getpid()) + "_" + std::to_string(++counter) + ".yaml");
  std::ofstream(path) << yaml;
  std::vector<std::string> direct, traced;
  for (const Diagnostic& d : read_model_file(path.string()).errors)
    direct.push_back(format_diagnostic(d));
  try {
    ModelDocument::load(path.string(), {{"title", "\"traced\""}});
  } catch (const ModelError& e) {
    traced = e.messages();
  }
  std::filesystem::remove(path);
  for (const std::string& m : direct) {
    if (m.find("title") != std::string::npos || m.find("top level") != std::string::npos ||
        m.find("YAML") != std::string::npos || m.find("empty") != std::string::npos)
      return ::testing::AssertionSuccess();
  }
  std::sort(direct.begin(), direct.end());
  std::sort(traced.begin(), traced.end());
  if (direct == traced) return ::testing::AssertionSuccess();
  std::string text = "read directly:\n";
  for (const std::string& m : direct) text += "  " + m + "\n";
  text += "through the document:\n";
  for (const std::string& m : traced) text += "  " + m + "\n";
  return ::testing::AssertionFailure() << text;
}

/// A file with one error, at `line`, whose message holds every fragment: the parameter of the
/// tables of error cases.
struct ErrorCase {
  std::string name;
  std::string yaml;
  int line;
  std::vector<std::string> fragments;
};

inline std::ostream& operator<<(std::ostream& os, const ErrorCase& c) {
  return os << c.name;
}

/// The model read from `yaml`, which must be valid: errors, or no model, are test failures
/// (and give an empty model).
inline model::Model read_valid(const std::string& yaml) {
  ReadResult r = read(yaml);
  EXPECT_TRUE(r.errors.empty()) << all_errors(r);
  EXPECT_TRUE(r.model.has_value());
  return r.model ? std::move(*r.model) : model::Model{};
}

/// A valid static model of 8 lines: one beam section, nodes a [0,0,0] and b [1,0,0], a clamped.
/// Text appended to it starts at line 9.
inline constexpr const char* kBase = R"(analysis: {type: static}
sections:
  - {id: s, EA: 1, GA2: 1, GA3: 1, GJ: 1, EI2: 1, EI3: 1}
nodes:
  - {id: a, position: [0, 0, 0]}
  - {id: b, position: [1, 0, 0]}
supports:
  - {node: a, fix: all}
)";

/// The same with a dynamic analysis (t_end 2).
inline std::string dynamic_base() {
  std::string s = kBase;
  s.replace(0, s.find('\n'), "analysis: {type: dynamic, t_end: 2}");
  return s;
}

}  // namespace flexdyn::io::testing
