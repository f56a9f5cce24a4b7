#pragma once
// Helpers of the joint verification tests (tests/verification/joints_*_test.cpp): a model
// written as YAML text into a scratch directory of its own and run through the command-line
// program (`flexdyn run MODEL --out DIR --quiet`), the numbers of summary.json, and the
// largest differences between two histories. The CSV files are read by dynamics_helpers.hpp
// (joints.csv keeps its `joint` column as text like the `node` column of nodes.csv).
//
// Every tolerance lives in the test that uses it, as a named constant with its reason.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "dynamics_helpers.hpp"

namespace flexdyn::joints_verification {

using dynamics_verification::ProgramRun;
using dynamics_verification::read_table;
using dynamics_verification::Table;
using Vec3 = Eigen::Vector3d;
using testing::num;
using testing::vec;

/// Writes `yaml` as <scratch>/<name>_model/<name>.yaml and runs the program on it.
inline ProgramRun run_yaml(const std::string& yaml, const std::string& name) {
  const auto model = dynamics_verification::fresh_directory(name + "_model") / (name + ".yaml");
  std::ofstream(model) << yaml;
  return dynamics_verification::run_program(model, name);
}

/// A run with its nodes.csv and joints.csv (read when it exits with 0).
struct JointRun {
  ProgramRun run;
  Table nodes, joints;
};

inline JointRun run_and_read(const std::string& yaml, const std::string& name) {
  JointRun r;
  r.run = run_yaml(yaml, name);
  if (r.run.exit_code != 0) return r;
  r.nodes = read_table(r.run.out / "nodes.csv");
  r.joints = read_table(r.run.out / "joints.csv");
  return r;
}

/// The number after `"key": ` in the run's summary.json (a test failure, and NaN, if absent).
inline double summary_number(const ProgramRun& run, const std::string& key) {
  const std::string text = testing::read_text(run.out / "summary.json");
  const std::string quoted = "\"" + key + "\": ";
  const auto at = text.find(quoted);
  if (at == std::string::npos) {
    ADD_FAILURE() << "no " << key << " in summary.json:\n" << text;
    return std::nan("");
  }
  return std::strtod(text.c_str() + at + quoted.size(), nullptr);
}

/// The larger of summary.json's constraint_position and constraint_velocity: the largest joint
/// violations in the output states.
inline double largest_violation(const ProgramRun& run) {
  return std::max(summary_number(run, "constraint_position"),
                  summary_number(run, "constraint_velocity"));
}

/// max_k |a_k - b_k| over two equally long histories (a test failure, and NaN, if they are not).
inline double largest_difference(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size() || a.empty()) {
    ADD_FAILURE() << "histories of " << a.size() << " and " << b.size() << " rows";
    return std::nan("");
  }
  double d = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) d = std::max(d, std::abs(a[k] - b[k]));
  return d;
}

}  // namespace flexdyn::joints_verification
