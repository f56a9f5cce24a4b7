// Linearized analyses of loaded beams, run through the program (flexdyn run, modes.csv,
// mode_shapes.csv):
//  - the pre-stressed pinned-pinned beam (`type: modal, about: static`): Euler-Bernoulli with a
//    constant axial force P (tension positive) gives omega^2 = omega_0^2 (1 + P / P_E),
//    P_E = pi^2 EI / L^2 (the sine mode is the mode at every P; e.g. Timoshenko, Young & Weaver,
//    Vibration problems in engineering, 4th ed. 1974, ch. 5, beams under axial force):
//    f^2 linear in P, zero at P = -P_E;
//  - Euler's buckling loads of the four classical end conditions (`type: buckling`, a unit
//    compressive load): pinned-pinned pi^2 EI / L^2, clamped-free pi^2 EI / (4 L^2),
//    clamped-clamped 4 pi^2 EI / L^2, clamped-pinned x^2 EI / L^2 with x = 4.493409, the
//    first positive root of tan x = x (2.0457 pi^2 EI / L^2; Timoshenko & Gere, Theory of
//    Elastic Stability, 2nd ed. 1961, ch. 2), and `method: nonlinear` on the clamped-free one;
//  - lateral-torsional buckling of a deep cantilever under a tip load at the centroid:
//    P_cr = 4.0126 sqrt(EI_z GJ) / L^2 (L. Prandtl, Kipperscheinungen, dissertation, Munich 1899;
//    A. G. M. Michell, Phil. Mag. 48, 1899; Timoshenko & Gere ch. 6, the cantilever: the
//    coefficient 4.013 for the load at the centroid of the end section), models_modal/ltb_*.yaml.
//
// The column is a unit beam (L = EI = 1) with EA = GA = 1e6: the shear correction of the Euler
// loads (Engesser, P / kGA) is below 4e-5, the axial shortening before buckling P / EA below
// 4e-5. Its other bending stiffness is EI3 = 2, so that each load and frequency is simple.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "verification/dynamics_helpers.hpp"
#include "verification/verification_helpers.hpp"

namespace flexdyn::verification {
namespace {

namespace dv = dynamics_verification;

constexpr double kEulerLoad = M_PI * M_PI;       // pinned-pinned, L = EI2 = 1
constexpr double kTanRoot = 4.4934094579090642;  // first positive root of tan x = x

/// The results of one run: modes.csv, mode_shapes.csv.
struct Result {
  dv::Table modes;
  Csv shapes;

  /// Components ux uy uz rx ry rz of `mode`'s shape at `node` (mode_shapes.csv, first rate).
  std::vector<double> shape(int mode, const std::string& node) const {
    for (std::size_t r = 0; r < shapes.rows.size(); ++r)
      if (shapes.value(r, "mode") == mode && shapes.rows[r][shapes.column("node")] == node) {
        std::vector<double> out;
        for (const char* c : {"ux", "uy", "uz", "rx", "ry", "rz"})
          out.push_back(shapes.value(r, c));
        return out;
      }
    ADD_FAILURE() << "no shape of mode " << mode << " at " << node;
    return std::vector<double>(6, 0.0);
  }
  /// The least positive load factor of a buckling run and its mode number.
  std::pair<double, int> lowest_positive_factor() const {
    const std::vector<double> factor = modes.values("load_factor"), mode = modes.values("mode");
    std::pair<double, int> best{0.0, 0};
    for (std::size_t k = 0; k < factor.size(); ++k)
      if (factor[k] > 0.0 && (best.second == 0 || factor[k] < best.first))
        best = {factor[k], static_cast<int>(mode[k])};
    EXPECT_GT(best.second, 0) << "no positive load factor";
    return best;
  }
};

Result run_text(const std::string& yaml, const std::string& name) {
  const auto model = dv::fresh_directory(name + "_model") / (name + ".yaml");
  write_text(model, yaml);
  const dv::ProgramRun run = dv::run_program(model, name);
  EXPECT_EQ(run.exit_code, 0) << name << ": " << run.stderr_text;
  return {dv::read_table(run.out / "modes.csv"), read_csv(run.out / "mode_shapes.csv")};
}

// ---------------------------------------------------------------------------------------------
// The unit column

enum class Ends { kPinnedPinned, kClampedFree, kClampedClamped, kClampedPinned };

/// The column along x from a (x = 0) to b (x = 1); the axial force at b along x (negative:
/// compression). Pinned: the translations fixed and, at a, the twist; b of pinned and clamped
/// ends slides along x.
std::string column_yaml(const std::string& analysis, Ends ends, int elements, double force) {
  const char* a = ends == Ends::kPinnedPinned ? "[ux, uy, uz, rx]" : "all";
  const char* b = ends == Ends::kClampedFree      ? ""
                  : ends == Ends::kClampedClamped ? "[uy, uz, rx, ry, rz]"
                                                  : "[uy, uz]";
  std::ostringstream y;
  y << "analysis: " << analysis << "\n"
    << "formulation: {rotary_inertia: section}\n"
    << "sections:\n  - {id: s, EA: 1.0e6, GA2: 1.0e6, GA3: 1.0e6, GJ: 1.0, EI2: 1.0, EI3: 2.0, "
       "rhoA: 1.0, rhoJ: 2.0e-6, rhoI2: 1.0e-6, rhoI3: 1.0e-6}\n"
    << "nodes:\n  - {id: a, position: [0, 0, 0]}\n  - {id: b, position: [1, 0, 0]}\n"
    << "members:\n  - {id: m, section: s, from: a, to: b, elements: " << elements << "}\n"
    << "supports:\n  - {node: a, fix: " << a << "}\n";
  if (*b) y << "  - {node: b, fix: " << b << "}\n";
  if (force != 0.0) y << "loads:\n  - {node: b, force: [" << num(force) << ", 0, 0]}\n";
  y << "output: {vtk: false}\n";
  return y.str();
}

double buckling_factor(Ends ends, int elements, const std::string& method = "linear") {
  const std::string analysis = "{type: buckling, modes: 2, method: " + method + "}";
  return run_text(column_yaml(analysis, ends, elements, -1.0),
                  "column_" + std::to_string(static_cast<int>(ends)) + "_" + method + "_" +
                      std::to_string(elements))
      .lowest_positive_factor()
      .first;
}

// Pre-stressed pinned-pinned beam, 40 elements, P / P_E from -0.8 to 0.8.
constexpr int kPrestressElements = 40;
constexpr double kLoadRatios[] = {-0.8, -0.4, 0.0, 0.4, 0.8};
// f^2 departs from a line by the change of length P / EA (< 8e-6) and the shear terms
// (P / kGA < 8e-6); relative to f_0^2.
constexpr double kLinearity = 1e-4;
// The zero crossing is the Euler load of the same mesh (its discrete modes are the sampled sines
// at every P), up to the same P / EA and P / kGA terms.
constexpr double kSameMesh = 1e-4;
// The discrete Euler load's mesh error: (pi h / L)^2 / 6 = 1.03e-3 on 40 elements (the leading
// term, measured by EulerLoadsOfTheFourEndConditions to 2 % on these meshes); 1.2 x.
constexpr double kPrestressMeshError =
    1.2 * M_PI * M_PI / (kPrestressElements * kPrestressElements) / 6;

TEST(ModalBuckling, PrestressedPinnedBeamFrequencySquaredIsLinearInTheAxialLoad) {
  std::vector<double> load, f2;
  for (const double ratio : kLoadRatios) {
    const double p = ratio * kEulerLoad;
    const Result r = run_text(column_yaml("{type: modal, modes: 1, about: static, steps: 1}",
                                          Ends::kPinnedPinned, kPrestressElements, p),
                              "prestressed_" + std::to_string(static_cast<int>(10 * ratio)));
    load.push_back(p);
    f2.push_back(std::pow(r.modes.values("frequency").at(0), 2));
  }
  const double b = dv::slope(load, f2);
  double mean_p = 0.0, mean_f2 = 0.0;
  for (std::size_t k = 0; k < load.size(); ++k) {
    mean_p += load[k] / load.size();
    mean_f2 += f2[k] / load.size();
  }
  const double a = mean_f2 - b * mean_p;  // the fit's f^2 at P = 0
  double misfit = 0.0;
  for (std::size_t k = 0; k < load.size(); ++k)
    misfit = std::max(misfit, std::abs(f2[k] - (a + b * load[k])) / a);
  const double zero = -a / b;
  const double euler_same_mesh = buckling_factor(Ends::kPinnedPinned, kPrestressElements);
  const double f0_eb = M_PI / 2.0;  // (pi / L)^2 sqrt(EI / rhoA) / (2 pi)
  std::printf(
      "[measured] prestressed pinned beam, %d elements: f^2 = %.8f + %.8f P (f_0 %.6f Hz, "
      "EB %.6f), misfit %.1e of f_0^2; zero at P = %.6f = %.7f P_E (buckling, same mesh: "
      "%.7f P_E)\n",
      kPrestressElements, a, b, std::sqrt(a), f0_eb, misfit, zero, zero / kEulerLoad,
      euler_same_mesh / kEulerLoad);
  EXPECT_LT(misfit, kLinearity);
  EXPECT_NEAR(-zero, euler_same_mesh, kSameMesh * euler_same_mesh);
  EXPECT_NEAR(-zero / kEulerLoad, 1.0, kPrestressMeshError);
  // the slope relative to f_0^2: 1 / P_E
  EXPECT_NEAR(b / a * kEulerLoad, 1.0, kPrestressMeshError);
}

// Two-node elements: the Euler loads converge at order 2 from above; Richardson's limit from
// 20 and 40 elements (order 2) is within 2e-4 of the classical value: the shear correction
// (< 4e-5) and the h^4 term left by the extrapolation (measured < 3e-5).
constexpr int kColumnMeshes[] = {10, 20, 40};
constexpr double kOrderLow = 1.8, kOrderHigh = 2.2;
constexpr double kEulerTolerance = 2e-4;

TEST(ModalBuckling, EulerLoadsOfTheFourEndConditions) {
  struct Case {
    Ends ends;
    const char* name;
    double reference;
  };
  const Case cases[] = {{Ends::kPinnedPinned, "pinned-pinned", kEulerLoad},
                        {Ends::kClampedFree, "clamped-free", kEulerLoad / 4.0},
                        {Ends::kClampedClamped, "clamped-clamped", 4.0 * kEulerLoad},
                        {Ends::kClampedPinned, "clamped-pinned", kTanRoot * kTanRoot}};
  for (const Case& c : cases) {
    std::vector<double> p;
    for (const int n : kColumnMeshes) p.push_back(buckling_factor(c.ends, n));
    const double order = std::log2((p[0] - p[1]) / (p[1] - p[2]));
    const double limit = p[2] + (p[2] - p[1]) / 3.0;
    std::printf(
        "[measured] Euler load %s: reference %.6f (%.5f pi^2); 10/20/40 elements %.6f %.6f "
        "%.6f (%.2e %.2e %.2e); order %.3f; limit %.6f (%.1e)\n",
        c.name, c.reference, c.reference / kEulerLoad, p[0], p[1], p[2], p[0] / c.reference - 1,
        p[1] / c.reference - 1, p[2] / c.reference - 1, order, limit, limit / c.reference - 1);
    EXPECT_GT(order, kOrderLow) << c.name;
    EXPECT_LT(order, kOrderHigh) << c.name;
    EXPECT_NEAR(limit / c.reference, 1.0, kEulerTolerance) << c.name;
    EXPECT_GT(p[2], c.reference) << c.name;  // from above: the discrete beam is stiffer
  }
}

// method: nonlinear follows the straight column's static path (pure compression) to the
// singular tangent: the linear factor of the same mesh, up to the shortening P / EA = 2.5e-6.
constexpr double kNonlinearVsLinear = 1e-4;
constexpr int kNonlinearElements = 20;
// 20 elements, clamped-free (effective length 2 L): (pi h / 2 L)^2 / 6 = 1.03e-3; 1.2 x.
constexpr double kNonlinearMeshError =
    1.2 * M_PI * M_PI / (4.0 * kNonlinearElements * kNonlinearElements) / 6;

TEST(ModalBuckling, NonlinearMethodGivesTheEulerLoadOfTheClampedFreeColumn) {
  const double linear = buckling_factor(Ends::kClampedFree, kNonlinearElements);
  const double nonlinear = buckling_factor(Ends::kClampedFree, kNonlinearElements, "nonlinear");
  std::printf(
      "[measured] clamped-free column, %d elements: linear %.8f, nonlinear %.8f (%.1e); "
      "pi^2 / 4 = %.8f (%.2e)\n",
      kNonlinearElements, linear, nonlinear, nonlinear / linear - 1, kEulerLoad / 4,
      nonlinear / (kEulerLoad / 4) - 1);
  EXPECT_NEAR(nonlinear / linear, 1.0, kNonlinearVsLinear);
  EXPECT_NEAR(nonlinear / (kEulerLoad / 4.0), 1.0, kNonlinearMeshError);
}

// ---------------------------------------------------------------------------------------------
// Lateral-torsional buckling (models_modal/ltb_deep_cantilever.yaml)

std::filesystem::path modal_model(const std::string& file) {
  return std::filesystem::path(FLEXDYN_SOURCE_DIR) / "tests" / "verification" / "models_modal" /
         file;
}

/// The model file's text with its mesh and method replaced.
std::string ltb_yaml(const std::string& file, int elements, const std::string& method) {
  std::string text = read_text(modal_model(file));
  const auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << file << " has no '" << from << "'";
    if (at != std::string::npos) text.replace(at, from.size(), to);
  };
  replace("elements: 20", "elements: " + std::to_string(elements));
  replace("method: linear}", "method: " + method + "}");
  return text;
}

struct Deep {
  double ei_weak, ei_strong, gj, length;
};

/// The section as the program reads it (GJ from its torsion constant of the rectangle).
Deep deep_section(const std::string& file) {
  const auto m = read_model(read_text(modal_model(file)), file);
  if (!m) return {1, 1, 1, 1};
  const model::Section& s = m->sections.at(0);
  return {s.EI3, s.EI2, s.GJ, m->nodes.at(1).position.x()};
}

double ltb_classical(const Deep& d) {
  constexpr double kGamma = 4.0126;  // Timoshenko & Gere ch. 6, load at the centroid
  return kGamma * std::sqrt(d.ei_weak * d.gj) / (d.length * d.length);
}

/// The in-plane deflection before buckling raises the critical load; for uniform bending by the
/// factor 1 / sqrt((1 - EI_z / EI_y) (1 - GJ / EI_y)) (Kirby & Nethercot, Design for
/// structural stability, 1979; N. S. Trahair, Flexural-torsional buckling of structures, 1993,
/// the effects of prebuckling deflections), approximately for other loadings.
double prebuckling_factor(const Deep& d) {
  return 1.0 / std::sqrt((1.0 - d.ei_weak / d.ei_strong) * (1.0 - d.gj / d.ei_strong));
}

constexpr int kLtbMeshes[] = {10, 20, 40};
// Richardson's limit (order 2, 20/40 elements) against the classical load: the shear
// flexibility (P / GA ~ 1e-6 of the lateral stiffness) and the h^4 term left by the extrapolation
// (the observed order is 2.006); measured 1.9e-5.
constexpr double kLtbTolerance = 2e-4;
// The lateral mode: its largest translation (1) is u_y, u_z and the in-plane rotation are
// round-off (< 1e-9 of it).
constexpr double kOutOfPlane = 1e-9;

TEST(ModalBuckling, DeepCantileverBucklesLaterallyAtPrandtlMichellLoad) {
  const std::string file = "ltb_deep_cantilever.yaml";
  const Deep d = deep_section(file);
  const double classical = ltb_classical(d), raised = classical * prebuckling_factor(d);
  std::vector<double> p;
  for (const int n : kLtbMeshes) {
    const Result r = run_text(ltb_yaml(file, n, "linear"), "ltb_deep_" + std::to_string(n));
    const auto [factor, mode] = r.lowest_positive_factor();
    const std::vector<double> tip = r.shape(mode, "tip");
    EXPECT_NEAR(std::abs(tip[1]), 1.0, 1e-12) << n << " elements: not a lateral mode";
    EXPECT_LT(std::abs(tip[2]), kOutOfPlane) << n << " elements";
    EXPECT_LT(std::abs(tip[4]), kOutOfPlane) << n << " elements";
    p.push_back(factor);
  }
  const double order = std::log2((p[0] - p[1]) / (p[1] - p[2]));
  const double limit = p[2] + (p[2] - p[1]) / 3.0;
  const Result nl = run_text(ltb_yaml(file, kLtbMeshes[1], "nonlinear"), "ltb_deep_nonlinear");
  const double nonlinear = nl.lowest_positive_factor().first;
  std::printf(
      "[measured] deep cantilever: EI_z %.1f, GJ %.1f, EI_y %.1f; P_cr %.2f (with the prebuckling "
      "factor %.5f: %.2f); linear 10/20/40 %.2f %.2f %.2f, order %.3f, limit %.2f (%.2e); "
      "nonlinear (20) %.2f: %.5f x linear\n",
      d.ei_weak, d.gj, d.ei_strong, classical, prebuckling_factor(d), raised, p[0], p[1], p[2],
      order, limit, limit / classical - 1, nonlinear, nonlinear / p[1]);
  EXPECT_GT(order, kOrderLow);
  EXPECT_LT(order, kOrderHigh);
  // the linear method (K1 the geometric stiffness of the linear solution's resultants, no
  // prebuckling deflection) gives the classical load
  EXPECT_NEAR(limit / classical, 1.0, kLtbTolerance);
  // along the nonlinear path the deflection before buckling raises the load: by the factor
  // for uniform bending within half its excess (the factor is approximate for a tip load)
  EXPECT_GT(nonlinear, p[1]);
  EXPECT_NEAR(nonlinear / p[1], prebuckling_factor(d), 0.5 * (prebuckling_factor(d) - 1.0));
}

// A cantilever under a transverse tip load has no in-plane buckling load (its in-plane static
// path stiffens). With the first-order initial-displacement terms in K1 (the change of the
// strain-displacement matrix along the linear solution, before 66f04d1) K0 + lambda K1 turned
// singular in plane below the lateral load when EI_y / EI_z is moderate:
// models_modal/ltb_shallow_cantilever.yaml (h / b = 5) gave +-1.42e5 with tip shape (u_z, r_y)
// beside the lateral 2.67e5. The lowest factor must be the lateral one, at Prandtl-Michell's load
// to the mesh error of 20 elements (2.1e-3 on the deep cantilever; 1.5 x).
constexpr double kShallowTolerance = 1.5 * 2.1e-3;

TEST(ModalBuckling, LinearBucklingFindsNoInPlaneRootUnderATransverseLoad) {
  const std::string file = "ltb_shallow_cantilever.yaml";
  const Result r = run_text(read_text(modal_model(file)), "ltb_shallow");
  const auto [factor, mode] = r.lowest_positive_factor();
  const std::vector<double> tip = r.shape(mode, "tip");
  const double classical = ltb_classical(deep_section(file));
  std::printf(
      "[measured] shallow cantilever: lowest factor %.1f (%.2e from P_cr %.1f), tip shape u_y "
      "%.3g u_z %.3g\n",
      factor, factor / classical - 1, classical, tip[1], tip[2]);
  EXPECT_NEAR(std::abs(tip[1]), 1.0, 1e-12) << "the lowest mode is not lateral";
  EXPECT_LT(std::abs(tip[2]), kOutOfPlane);
  EXPECT_NEAR(factor / classical, 1.0, kShallowTolerance);
}

}  // namespace
}  // namespace flexdyn::verification
