#pragma once
// Helpers of the dynamic verification tests (tests/verification/dynamics_*_test.cpp): models
// written as YAML text and integrated through the library (read_model_string -> Structure ->
// DynamicSystem -> solve_dynamic, an observer keeping one results Frame per output time), the
// command-line program run on a model file with its CSV results read back, and small pieces of
// arithmetic (least-squares slopes, zero crossings, rotation comparisons).
//
// Everything lives in flexdyn::dynamics_verification, apart from the static helpers of
// verification_helpers.hpp, so that both headers can join one test program; what both need
// (model text, result files) is in tests/support. Every tolerance lives in the test that uses
// it, as a named constant with its reason.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "flexdyn/model/model.hpp"
#include "flexdyn/model/results.hpp"
#include "flexdyn/solvers/dynamic_solver.hpp"
#include "flexdyn/system/dynamics.hpp"
#include "flexdyn/system/structure.hpp"
#include "support/model_text.hpp"
#include "support/result_files.hpp"

namespace flexdyn::dynamics_verification {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vector = Eigen::VectorXd;
using testing::num;
using testing::read_text;
using testing::vec;

// ---------------------------------------------------------------------------------------------
// Integrating through the library

/// Rotation matrix of Euler parameters q0 (scalar) q1 q2 q3 (normalised here).
inline Mat3 rotation_of_q(const Eigen::Vector4d& q) {
  return Eigen::Quaterniond(q(0), q(1), q(2), q(3)).normalized().toRotationMatrix();
}

/// Rotation angle between two rotation matrices, |log(A^T B)| (radians), accurate near 0.
inline double rotation_distance(const Mat3& a, const Mat3& b) {
  return Eigen::AngleAxisd(Mat3(a.transpose() * b)).angle();
}

/// A dynamic solution: the model, structure and system (kept alive together: each refers to
/// the one before), the solver's report, one results Frame per output time, the wall time.
struct DynamicRun {
  std::unique_ptr<model::Model> model;
  std::unique_ptr<system::Structure> structure;
  std::unique_ptr<system::DynamicSystem> system;
  solvers::DynamicSettings settings;
  solvers::DynamicReport report;
  std::vector<model::Frame> frames;  // frames[k].time: output times 0, every, 2 every, ...
  double seconds = 0.0;

  int node(const std::string& id) const { return testing::node_index(*model, id); }
  std::size_t size() const { return frames.size(); }
  double time(std::size_t k) const { return frames[k].time; }
  const model::NodeResult& at(std::size_t k, int n) const { return frames[k].nodes[n]; }
  Vec3 position(std::size_t k, int n) const { return frames[k].nodes[n].position; }
  Vec3 velocity(std::size_t k, int n) const { return frames[k].nodes[n].velocity; }
  Vec3 omega(std::size_t k, int n) const { return frames[k].nodes[n].angular_velocity; }
  Mat3 rotation(std::size_t k, int n) const { return rotation_of_q(frames[k].nodes[n].q); }
  const model::Energy& energy(std::size_t k) const { return frames[k].energy; }
};

/// Integrates a dynamic model with the settings it declares (dynamic_settings(model)), changed
/// by `adjust` if given; keeps the results frame of every output time.
inline DynamicRun integrate(
    std::unique_ptr<model::Model> m,
    const std::function<void(solvers::DynamicSettings&)>& adjust = nullptr) {
  DynamicRun run;
  if (!m) return run;
  run.model = std::move(m);
  const auto start = std::chrono::steady_clock::now();
  run.structure = std::make_unique<system::Structure>(*run.model);
  run.settings = solvers::dynamic_settings(*run.model);
  if (adjust) adjust(run.settings);
  run.system = std::make_unique<system::DynamicSystem>(
      *run.structure, run.model->rotation_parameters, run.model->inertia,
      solvers::state_order(run.settings));
  system::DynamicWorkspace workspace = run.system->make_workspace();
  system::DynamicSystem& sys = *run.system;
  const auto observer = [&](double t, const system::Vector& y) {
    // the frame now: the Rodrigues base of y is the one in force at this output time
    run.frames.push_back(sys.make_frame(t, y.data(), workspace));
  };
  run.report = solvers::solve_dynamic(sys, run.settings, observer, nullptr);
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

inline DynamicRun integrate_yaml(
    const std::string& yaml, const std::string& name,
    const std::function<void(solvers::DynamicSettings&)>& adjust = nullptr) {
  return integrate(testing::read_model(yaml, name), adjust);
}

/// Lumped translational mass per node, computed from the model data alone (MODEL_FORMAT.md,
/// Mechanics conventions; paper eqs 33, 62, 73): node mass plus half rhoA l0 of each element.
inline std::vector<double> lumped_masses(const model::Model& m) {
  std::vector<double> mass(m.nodes.size());
  for (std::size_t n = 0; n < m.nodes.size(); ++n) mass[n] = m.nodes[n].mass;
  for (const model::Element& e : m.elements) {
    const double half = 0.5 * m.sections[e.section].rhoA * e.length;
    mass[e.node_i] += half;
    mass[e.node_j] += half;
  }
  return mass;
}

// ---------------------------------------------------------------------------------------------
// Arithmetic

/// Least-squares slope of y against x.
inline double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sx += x[k];
    sy += y[k];
    sxx += x[k] * x[k];
    sxy += x[k] * y[k];
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

/// One step h of the classical Runge-Kutta method (RK4) for y' = rate(y), for the independent
/// reference solutions of the tests.
template <class State, class Rate>
State rk4_step(const Rate& rate, const State& y, double h) {
  const State k1 = rate(y);
  const State k2 = rate(State(y + 0.5 * h * k1));
  const State k3 = rate(State(y + 0.5 * h * k2));
  const State k4 = rate(State(y + h * k3));
  return y + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

/// Times where a sampled signal crosses zero (either direction): the root of the cubic through
/// the four samples around each sign change, refined by bisection. Samples at equal spacing
/// dt with omega dt = 2 pi / 200 leave an interpolation error near (omega dt)^4 / 100 ~ 1e-8
/// of a period.
inline std::vector<double> zero_crossings(const std::vector<double>& t,
                                          const std::vector<double>& y) {
  std::vector<double> out;
  for (std::size_t k = 1; k + 2 < y.size(); ++k) {
    if (!((y[k] < 0.0) != (y[k + 1] < 0.0)) || y[k] == 0.0) continue;
    const std::size_t i0 = k - 1;
    const auto lagrange = [&](double s) {
      double sum = 0.0;
      for (std::size_t i = i0; i < i0 + 4; ++i) {
        double l = 1.0;
        for (std::size_t j = i0; j < i0 + 4; ++j)
          if (j != i) l *= (s - t[j]) / (t[i] - t[j]);
        sum += l * y[i];
      }
      return sum;
    };
    double a = t[k], b = t[k + 1];
    const bool rising = y[k] < 0.0;
    for (int it = 0; it < 100; ++it) {
      const double mid = 0.5 * (a + b);
      if ((lagrange(mid) < 0.0) == rising)
        a = mid;
      else
        b = mid;
    }
    out.push_back(0.5 * (a + b));
  }
  return out;
}

/// The first peak of a sampled signal in direction `sign` (+1 maximum, -1 minimum): the first
/// sample that is the extreme of all samples within +-`window` of it and beyond `threshold` in
/// that direction (so that small early wiggles do not count), refined by the parabola through
/// it and its two neighbours. {time, value}; {nan, nan} if there is none.
inline std::pair<double, double> first_peak(const std::vector<double>& t,
                                            const std::vector<double>& y, double sign,
                                            double window, double threshold) {
  for (std::size_t k = 1; k + 1 < y.size(); ++k) {
    if (!(sign * y[k] > threshold)) continue;
    bool extreme = true;
    for (std::size_t j = 0; j < y.size() && extreme; ++j)
      if (std::abs(t[j] - t[k]) <= window && sign * y[j] > sign * y[k]) extreme = false;
    if (!extreme) continue;
    const double a = sign * y[k - 1], b = sign * y[k], c = sign * y[k + 1];
    const double denom = a - 2 * b + c;
    const double s = denom != 0.0 ? 0.5 * (a - c) / denom : 0.0;  // offset in samples
    return {t[k] + s * (t[k + 1] - t[k]), sign * (b - 0.25 * (a - c) * s)};
  }
  return {std::nan(""), std::nan("")};
}

// ---------------------------------------------------------------------------------------------
// The command-line program and its result files (MODEL_FORMAT.md)

/// A source-tree model of tests/verification/models_dynamic.
inline std::filesystem::path dynamic_model_path(const std::string& file) {
  return std::filesystem::path(FLEXDYN_SOURCE_DIR) / "tests" / "verification" / "models_dynamic" /
         file;
}

/// An empty directory of its own for one test: <tmp>/flexdyn_dynamics_<pid>/<name>.
inline std::filesystem::path fresh_directory(const std::string& name) {
  return testing::empty_directory(std::filesystem::temp_directory_path() /
                                  ("flexdyn_dynamics_" + std::to_string(::getpid())) / name);
}

struct ProgramRun {
  int exit_code = -1;
  std::string stderr_text;
  std::filesystem::path out;
  double seconds = 0.0;
};

/// Runs `flexdyn run MODEL --out DIR --quiet`, stderr kept in DIR/../<name>.stderr.
inline ProgramRun run_program(const std::filesystem::path& model_file, const std::string& name) {
  ProgramRun r;
  const auto base = fresh_directory(name);
  r.out = base / "out";
  const auto err = base / "stderr.txt";
  const std::string command = std::string("'") + FLEXDYN_BINARY + "' run '" + model_file.string() +
                              "' --out '" + r.out.string() + "' --quiet 2> '" + err.string() + "'";
  const auto start = std::chrono::steady_clock::now();
  const int status = std::system(command.c_str());
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.stderr_text = read_text(err);
  return r;
}

/// A CSV result file: column names and numeric rows; the `node` / `element` column kept as text.
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  std::vector<std::string> ids;  // the second column (node / element / joint id); energy.csv none

  int column(const std::string& name) const {
    for (std::size_t c = 0; c < columns.size(); ++c)
      if (columns[c] == name) return static_cast<int>(c);
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  /// The values of one column, for the rows of one id (all rows if id is empty).
  std::vector<double> values(const std::string& name, const std::string& id = "") const {
    const int c = column(name);
    std::vector<double> out;
    for (std::size_t r = 0; r < rows.size(); ++r)
      if (id.empty() || ids[r] == id) out.push_back(rows[r][c]);
    return out;
  }
};

/// Reads nodes.csv, elements.csv, reactions.csv, energy.csv or joints.csv (ids without commas or
/// quotes).
inline Table read_table(const std::filesystem::path& path) {
  Table t;
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot open " << path;
  std::string line;
  std::getline(in, line);
  t.columns = testing::split_commas(line);
  const bool has_id =
      t.columns.size() > 1 &&
      (t.columns[1] == "node" || t.columns[1] == "element" || t.columns[1] == "joint");
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto cells = testing::split_commas(line);
    std::vector<double> row(cells.size(), 0.0);
    for (std::size_t c = 0; c < cells.size(); ++c)
      if (!(has_id && c == 1)) row[c] = std::strtod(cells[c].c_str(), nullptr);
    if (has_id) t.ids.push_back(cells.at(1));
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace flexdyn::dynamics_verification
