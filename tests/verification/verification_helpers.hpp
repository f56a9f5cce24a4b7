#pragma once
// Shared helpers of the verification tests (tests/verification, tests/app): models written as
// YAML text and solved through the library (read_model_string -> Structure -> solve_static),
// the published and analytic reference solutions of ../shared/reference/REFERENCE.md as
// small functions, the arithmetic of a convergence study (observed order, Richardson
// extrapolation), and reading the result files of MODEL_FORMAT.md.
//
// Every tolerance lives in the test that uses it, as a named constant with its reason.

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "flexdyn/model/model.hpp"
#include "flexdyn/solvers/static_solver.hpp"
#include "flexdyn/system/structure.hpp"
#include "support/model_text.hpp"
#include "support/result_files.hpp"

namespace flexdyn::verification {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using testing::num;
using testing::read_model;
using testing::read_text;
using testing::vec;

// ---------------------------------------------------------------------------------------------
// Text of models

/// "[[..], [..], [..]]": the rows of a matrix (MODEL_FORMAT.md `orientation: {matrix: ...}`).
inline std::string mat(const Mat3& m) {
  return "[" + vec(m.row(0).transpose()) + ", " + vec(m.row(1).transpose()) + ", " +
         vec(m.row(2).transpose()) + "]";
}

// ---------------------------------------------------------------------------------------------
// Solving through the library

/// A static solution: the model (kept alive: the Structure refers to it), the final poses,
/// the solver's report, the poses at every output load factor and the wall time.
struct StaticRun {
  std::unique_ptr<model::Model> model;
  system::Poses poses;
  solvers::StaticReport report;
  std::map<double, system::Poses> steps;  // load factor -> converged poses (0 included)
  double seconds = 0.0;
  bool read_ok = false;

  int node(const std::string& id) const { return testing::node_index(*model, id); }
  Vec3 position(const std::string& id) const { return poses.x[node(id)]; }
  Mat3 rotation(const std::string& id) const { return poses.r[node(id)]; }
  /// Position at the output load factor closest to `factor`.
  Vec3 position_at(double factor, const std::string& id) const {
    auto best = steps.begin();
    for (auto it = steps.begin(); it != steps.end(); ++it)
      if (std::abs(it->first - factor) < std::abs(best->first - factor)) best = it;
    EXPECT_NEAR(best->first, factor, 1e-12) << "no output at load factor " << factor;
    return best->second.x[node(id)];
  }
  /// The settings the solver used (from the model), for reports.
  int iterations() const { return report.iterations; }
};

/// Solves a static model with the settings it declares (static_settings(model)).
inline StaticRun solve(std::unique_ptr<model::Model> m) {
  StaticRun run;
  if (!m) return run;
  run.read_ok = true;
  run.model = std::move(m);
  const auto start = std::chrono::steady_clock::now();
  const system::Structure structure(*run.model);
  run.poses = structure.initial_poses();
  const auto observer = [&run](double factor, const system::Poses& p, const system::Vector&) {
    run.steps[factor] = p;
  };
  run.report =
      solvers::solve_static(structure, solvers::static_settings(*run.model), run.poses, observer);
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(run.report.ok) << run.model->source_path << ": " << run.report.message;
  return run;
}

inline StaticRun solve_yaml(const std::string& yaml, const std::string& name) {
  return solve(read_model(yaml, name));
}

// ---------------------------------------------------------------------------------------------
// Convergence studies (mesh refinement by a factor of 2)

/// Observed order of convergence from three successive results on meshes h, h/2, h/4:
/// p = log2(|x_h/2 - x_h| / |x_h/4 - x_h/2|), assuming the error e(h) = C h^p (vector C).
inline double observed_order(const Vec3& coarse, const Vec3& medium, const Vec3& fine) {
  return std::log2((medium - coarse).norm() / (fine - medium).norm());
}

/// Richardson extrapolation from meshes h and h/2 with order p:
/// x_0 ~ x_h/2 + (x_h/2 - x_h) / (2^p - 1).
inline Vec3 richardson(const Vec3& coarse, const Vec3& fine, double order) {
  return fine + (fine - coarse) / (std::pow(2.0, order) - 1.0);
}

/// Richardson's estimate of the discretisation error of the finer of two results:
/// |x_h/2 - x_h| / (2^p - 1).
inline double richardson_error(const Vec3& coarse, const Vec3& fine, double order) {
  return (fine - coarse).norm() / (std::pow(2.0, order) - 1.0);
}

// ---------------------------------------------------------------------------------------------
// REFERENCE.md 1: the 45-degree bend (Bathe & Bolourchi 1979)

inline constexpr double kBendRadius = 100.0;

/// Section data of the spectral-element result (REFERENCE.md 1, grade B): EA = 1e7,
/// GA = 5e6 x 5/6 (4.16667e6), GJ = 8.3333e5 (G (I2 + I3) = 5e6 / 6), EI = 1e7 / 12.
inline const std::string kSpectralSection =
    "{id: square, EA: 1.0e7, GA2: " + num(5.0e6 * 5.0 / 6.0) + ", GA3: " + num(5.0e6 * 5.0 / 6.0) +
    ", GJ: " + num(5.0e6 / 6.0) + ", EI2: " + num(1.0e7 / 12.0) + ", EI3: " + num(1.0e7 / 12.0) +
    "}";

/// Section data of the paper's own model (examples/bend45.yaml): GA = G A = 5e6, GJ = 7.03e5.
inline const std::string kPaperSection =
    "{id: square, EA: 1.0e7, GA2: 5.0e6, GA3: 5.0e6, GJ: 7.03e5, EI2: " + num(1.0e7 / 12.0) +
    ", EI3: " + num(1.0e7 / 12.0) + "}";

/// The bend in REFERENCE.md's frame: arc x = R (1 - cos s), y = R sin s, s in [0, 45 deg],
/// centre (R, 0, 0), clamped at the origin, dead load P along +z at the tip. The whole problem
/// (positions, arc centre, load, e2) may be turned by `rotation`.
struct BendCase {
  int elements = 8;
  double load = 600.0;
  std::string section = kSpectralSection;
  std::string kinematics = "relative";   // relative | paper
  std::string solver = "newton";         // newton | levenberg-marquardt
  std::string parameters = "rodrigues";  // rodrigues | euler
  int steps = 12;
  int max_iterations = 100;
  Mat3 rotation = Mat3::Identity();
};

/// Initial tip position in REFERENCE.md's frame: (R (1 - cos 45), R sin 45, 0).
inline Vec3 bend_tip0() {
  return {kBendRadius * (1.0 - std::cos(M_PI / 4)), kBendRadius * std::sin(M_PI / 4), 0.0};
}

inline std::string bend_yaml(const BendCase& c) {
  const Mat3& q = c.rotation;
  std::ostringstream y;
  y << "title: 45-degree bend, " << c.elements << " elements\n"
    << "analysis: {type: static, steps: " << c.steps << ", solver: " << c.solver
    << ", max_iterations: " << c.max_iterations << "}\n"
    << "rotations: {parameters: " << c.parameters << "}\n"
    << "formulation: {kinematics: " << c.kinematics << "}\n"
    << "sections:\n  - " << c.section << "\n"
    << "nodes:\n"
    << "  - {id: root, position: " << vec(q * Vec3::Zero()) << "}\n"
    << "  - {id: tip, position: " << vec(q * bend_tip0()) << "}\n"
    << "members:\n"
    << "  - {id: bend, section: square, from: root, to: tip, elements: " << c.elements
    << ", arc: {center: " << vec(q * Vec3(kBendRadius, 0, 0)) << "}, e2: " << vec(q * Vec3::UnitZ())
    << "}\n"
    << "supports:\n  - {node: root, fix: all}\n"
    << "loads:\n  - {node: tip, force: " << vec(q * Vec3(0, 0, c.load)) << "}\n"
    << "output: {vtk: false}\n";
  return y.str();
}

inline StaticRun solve_bend(const BendCase& c) {
  return solve_yaml(bend_yaml(c), "bend45_" + std::to_string(c.elements) + ".yaml");
}

/// A position of the paper's frame (examples/bend45.yaml: arc in x-z, load along y) in
/// REFERENCE.md's frame (arc in x-y, load along z): the same problem with y and z exchanged.
inline Vec3 paper_to_reference_frame(const Vec3& x) {
  return {x.x(), x.z(), x.y()};
}

// ---------------------------------------------------------------------------------------------
// Result files (MODEL_FORMAT.md, Results)

struct Csv {
  std::string header;                          // the header row as written
  std::vector<std::string> columns;            // its column names
  std::vector<std::vector<std::string>> rows;  // the data rows, split at commas

  int column(const std::string& name) const {
    for (std::size_t c = 0; c < columns.size(); ++c)
      if (columns[c] == name) return static_cast<int>(c);
    ADD_FAILURE() << "no column " << name << " in " << header;
    return 0;
  }
  double value(std::size_t row, const std::string& name) const {
    return std::stod(rows.at(row).at(column(name)));
  }
};

inline Csv read_csv(const std::filesystem::path& path) {
  Csv csv;
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot open " << path;
  std::getline(in, csv.header);
  csv.columns = testing::split_commas(csv.header);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) csv.rows.push_back(testing::split_commas(line));
  return csv;
}

inline void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

/// The scratch root of this test process: <tmp>/flexdyn_verification_<pid>.
inline std::filesystem::path scratch_root() {
  return std::filesystem::temp_directory_path() /
         ("flexdyn_verification_" + std::to_string(::getpid()));
}

/// Removes the scratch root when the program's tests all passed (kept for inspection otherwise).
class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    if (!::testing::UnitTest::GetInstance()->Failed()) {
      std::error_code ignored;
      std::filesystem::remove_all(scratch_root(), ignored);
    }
  }
};
inline ::testing::Environment* const kScratchCleanup =
    ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

/// An empty directory of its own for one test: <scratch root>/<name>.
inline std::filesystem::path fresh_directory(const std::string& name) {
  return testing::empty_directory(scratch_root() / name);
}

}  // namespace flexdyn::verification
