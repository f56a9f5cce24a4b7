#pragma once
// Models written as YAML text in tests and read through the library (read_model_string), with
// the numbers printed so that they read back to the same doubles.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <memory>
#include <sstream>
#include <string>
#include <utility>

#include "flexdyn/io/model_reader.hpp"
#include "flexdyn/model/model.hpp"

namespace flexdyn::testing {

/// A double with all 17 significant digits (round trip), for YAML text.
inline std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

/// "[x, y, z]" with full precision.
inline std::string vec(const Eigen::Vector3d& v) {
  return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]";
}

/// Reads and validates a model given as text (read errors are test failures, with the
/// diagnostics and the text); null if it does not read.
inline std::unique_ptr<model::Model> read_model(const std::string& yaml, const std::string& name) {
  io::ReadResult read = io::read_model_string(yaml, name);
  for (const auto& d : read.errors) ADD_FAILURE() << io::format_diagnostic(d) << "\n" << yaml;
  if (!read.model) return nullptr;
  return std::make_unique<model::Model>(std::move(*read.model));
}

/// Index of the node with id `id` in `model` (a test failure, and 0, if there is none).
inline int node_index(const model::Model& model, const std::string& id) {
  for (std::size_t n = 0; n < model.nodes.size(); ++n)
    if (model.nodes[n].id == id) return static_cast<int>(n);
  ADD_FAILURE() << "no node " << id;
  return 0;
}

}  // namespace flexdyn::testing
