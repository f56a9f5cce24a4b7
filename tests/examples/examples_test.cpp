// Every file in examples/ runs here and the claims its header makes are asserted.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("flexdyn_examples_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

int run(const fs::path& model, const fs::path& out) {
  const std::string cmd = std::string(FLEXDYN_BINARY) + " run " + model.string() + " --out " +
                          out.string() + " --quiet > " + (out / "stdout.txt").string() + " 2>&1";
  return std::system(cmd.c_str());
}

/// Rows of a result CSV file: column name -> values, one vector per row.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int col(const std::string& name) const {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return static_cast<int>(k);
    return -1;
  }
};

Csv read_csv(const fs::path& file) {
  Csv csv;
  std::ifstream in(file);
  std::string line;
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string cell;
    while (std::getline(ss, cell, ',')) out.push_back(cell);
    return out;
  };
  if (std::getline(in, line)) csv.header = split(line);
  while (std::getline(in, line)) csv.rows.push_back(split(line));
  return csv;
}

/// The row of `node` at `time` (text match of the time column) in nodes.csv.
std::vector<double> node_row(const Csv& nodes, const std::string& time, const std::string& node) {
  for (const auto& r : nodes.rows)
    if (r[0] == time && r[1] == node) {
      std::vector<double> v;
      for (std::size_t k = 2; k < r.size(); ++k) v.push_back(std::stod(r[k]));
      return v;
    }
  return {};
}

TEST(Examples, Bend45MatchesBatheBolourchi) {
  const fs::path out = fresh_dir("bend45");
  ASSERT_EQ(run(fs::path(FLEXDYN_SOURCE_DIR) / "examples/bend45.yaml", out), 0);
  const Csv nodes = read_csv(out / "nodes.csv");
  const std::vector<double> tip = node_row(nodes, "1", "tip");
  ASSERT_EQ(tip.size(), 16u);
  // Bathe and Bolourchi 1979 (REFERENCE.md 1, grade C, about 3 figures): tip at P = 600 is
  // (15.9, 47.2, 53.4) in REFERENCE's frame, (x, z, y) of the paper's frame used by the example.
  const double ref[3] = {15.9, 53.4, 47.2};
  const double u_ref = std::hypot(15.9 - 29.289321881345245, 47.2 - 70.71067811865476, 53.4);
  // Their 8-element mesh of other elements lands about 1 % from converged values (REFERENCE.md 1);
  // 1.5 % of the tip displacement covers that and the 3-figure rounding.
  constexpr double kPublishedDiscretisation = 0.015;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(tip[c], ref[c], kPublishedDiscretisation * u_ref);
  // six load steps and the unloaded state
  const Csv energy = read_csv(out / "energy.csv");
  EXPECT_EQ(energy.rows.size(), 7u);
}

TEST(Examples, HubWithAppendagesBendsBackAndKeepsItsSymmetryAndEnergy) {
  const fs::path out = fresh_dir("hub");
  // the example as written: 3 ms, about 860 explicit steps
  ASSERT_EQ(run(fs::path(FLEXDYN_SOURCE_DIR) / "examples/hub_appendages.yaml", out), 0);
  const Csv nodes = read_csv(out / "nodes.csv");
  const double pi = std::acos(-1.0), arm = 15.0;
  // A free structure under pure moments, symmetric under inversion through the hub: the hub
  // stays at the origin and the tips at opposite positions (1e-8 of the 15 in arm; measured
  // 1e-14, round-off).
  constexpr double kSymmetry = 1e-8;
  // Directions in the x-y plane: of tip 13, and of the hub's b1 axis (first column of the
  // rotation of q0 q1 q2 q3, node_row columns 9..12), followed from output to output.
  auto wrap = [pi](double a) { return std::remainder(a, 2.0 * pi); };
  double tip_turn = 0.0, hub_turn = 0.0, tip_before = 0.0, hub_before = 0.0, largest_lag = 0.0;
  int times = 0;
  for (const auto& r : nodes.rows) {
    if (r[1] != "7") continue;
    const std::vector<double> hub = node_row(nodes, r[0], "7");
    const std::vector<double> tip1 = node_row(nodes, r[0], "1");
    const std::vector<double> tip13 = node_row(nodes, r[0], "13");
    ASSERT_EQ(tip13.size(), 16u) << "t = " << r[0];
    EXPECT_LT(std::hypot(hub[0], hub[1], hub[2]), kSymmetry * arm) << "t = " << r[0];
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(tip1[c], -tip13[c], kSymmetry * arm) << r[0];
    const double q0 = hub[9], q1 = hub[10], q2 = hub[11], q3 = hub[12];
    const double hub_angle =
        std::atan2(2.0 * (q1 * q2 + q0 * q3), q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3);
    const double tip_angle = std::atan2(tip13[1], tip13[0]);
    if (times++ > 0) {
      tip_turn += wrap(tip_angle - tip_before);
      hub_turn += wrap(hub_angle - hub_before);
    }
    tip_before = tip_angle;
    hub_before = hub_angle;
    largest_lag = std::max(largest_lag, wrap(hub_angle - tip_angle));
  }
  EXPECT_EQ(times, 31);  // t = 0, 1e-4, ..., 3e-3
  // The header's claims: the hub turns 154 degrees in 3 ms while the appendages bend back,
  // their tips up to 82 degrees behind the hub's b1 axis (the paper's Fig. 5); bounds well
  // inside the measured values, outside what rigid appendages (lag 0) would give.
  EXPECT_GT(hub_turn, 140.0 * pi / 180.0);
  EXPECT_LT(hub_turn, 170.0 * pi / 180.0);
  EXPECT_LT(tip_turn, hub_turn - 45.0 * pi / 180.0);
  EXPECT_GT(largest_lag, 70.0 * pi / 180.0);
  // energy balance: total = kinetic + strain - work stays 0, to rtol = 1e-6 of the final kinetic
  // energy (measured 4e-11)
  const Csv energy = read_csv(out / "energy.csv");
  const int kin = energy.col("kinetic"), tot = energy.col("total");
  const double k_end = std::stod(energy.rows.back()[kin]);
  ASSERT_GT(k_end, 0.0);
  for (const auto& r : energy.rows) EXPECT_LT(std::abs(std::stod(r[tot])), 1e-6 * k_end);
}

TEST(Examples, SteelCantileverImplicitSwingsAboutTheStaticDeflection) {
  const fs::path out = fresh_dir("steel_implicit");
  ASSERT_EQ(run(fs::path(FLEXDYN_SOURCE_DIR) / "examples/steel_cantilever_implicit.yaml", out), 0);
  // fixed steps of 1 ms to t = 1: exactly 1000, no stability limit
  std::ifstream summary_file(out / "summary.json");
  std::stringstream summary;
  summary << summary_file.rdbuf();
  EXPECT_NE(summary.str().find("\"steps\": 1000,"), std::string::npos) << summary.str();
  // Euler-Bernoulli static deflection q L^4 / (8 EI), q = rho A g, EI = E pi r^4 / 4 (the shear
  // part q L^2 / (2 kappa G A) is 3e-6 of it)
  const double pi = std::acos(-1.0), r = 0.01, area = pi * r * r;
  const double q = 7850.0 * area * 9.81, ei = 2.1e11 * pi * r * r * r * r / 4.0;
  const double w_static = q / (8.0 * ei);
  const Csv nodes = read_csv(out / "nodes.csv");
  const int uz = nodes.col("uz");
  double sum = 0.0, lowest = 0.0;
  int count = 0;
  for (const auto& row : nodes.rows) {
    if (row[1] != "tip") continue;
    const double w = std::stod(row[uz]);
    sum += w;
    lowest = std::min(lowest, w);
    ++count;
  }
  ASSERT_EQ(count, 501);
  // A suddenly applied load: the tip oscillates about the static deflection (measured: mean
  // 0.9963 of it) and first reaches about twice it (measured 2.027: the higher modes add to the
  // first). The mean over 14.5 periods is off by up to 1 / (2 pi 14.5) = 1.1 % of the amplitude
  // for the unfinished period; the 16-element mesh adds 0.3 %: 2 % covers both. The extreme is
  // the first mode's 2 plus the higher modes' share, a few percent: 5 %.
  constexpr double kMeanTolerance = 0.02, kPeakTolerance = 0.05;
  EXPECT_NEAR(-sum / count, w_static, kMeanTolerance * w_static);
  EXPECT_NEAR(-lowest, 2.0 * w_static, kPeakTolerance * 2.0 * w_static);
  // L-stable damping of the unresolved modes: the energy total only decreases, by little
  // (measured -1.5e-6 J, 4e-5 of the kinetic + strain energy at the end)
  const Csv energy = read_csv(out / "energy.csv");
  const int tot = energy.col("total"), kin = energy.col("kinetic"), str = energy.col("strain");
  const auto& last = energy.rows.back();
  const double total = std::stod(last[tot]);
  const double mechanical = std::stod(last[kin]) + std::stod(last[str]);
  EXPECT_LT(total, 0.0);
  EXPECT_LT(-total, 1e-3 * mechanical);
}

TEST(Examples, RotatingBladeCampbellDiagramFollowsWrightEtAl) {
  const fs::path out = fresh_dir("rotating_blade");
  ASSERT_EQ(run(fs::path(FLEXDYN_SOURCE_DIR) / "examples/rotating_blade_campbell.yaml", out), 0);
  const Csv modes = read_csv(out / "modes.csv");
  const Csv shapes = read_csv(out / "mode_shapes.csv");
  const int rate_col = modes.col("rate"), omega_col = modes.col("omega");
  const int uy = shapes.col("uy"), uz = shapes.col("uz");
  ASSERT_EQ(modes.rows.size(), 28u);  // 4 modes at 7 rates
  ASSERT_EQ(shapes.rows.size(), 28u * 41u);
  // Per rate, the lowest flapwise (tip uz dominant) and chordwise (tip uy dominant) omega.
  std::map<double, double> flap, chord;
  for (std::size_t i = 0; i < modes.rows.size(); ++i) {
    const auto& tip = shapes.rows[41 * i + 1];  // mode i's rows in model node order: root, tip, ...
    ASSERT_EQ(tip[2], "tip");
    const double rate = std::stod(modes.rows[i][rate_col]);
    const double omega = std::stod(modes.rows[i][omega_col]);
    auto& lowest = std::abs(std::stod(tip[uz])) > std::abs(std::stod(tip[uy])) ? flap : chord;
    if (!lowest.count(rate) || omega < lowest[rate]) lowest[rate] = omega;
  }
  ASSERT_EQ(flap.size(), 7u);
  ASSERT_EQ(chord.size(), 7u);
  // Wright, Smith, Thresher and Wang (J. Appl. Mech. 49, 1982), first flapwise nondimensional
  // frequency of the uniform cantilever at nondimensional speeds 0, 2, ..., 12 (0: 1.875104^2)
  const std::map<double, double> wright = {{0, 3.5160}, {2, 4.1373},   {4, 5.5850},  {6, 7.3604},
                                           {8, 9.2568}, {10, 11.2023}, {12, 13.1702}};
  // 40 elements: the mesh error of the first mode is 3e-4 (docs/modal.md, verification); the
  // table's 5 digits are 1e-5
  for (const auto& [rate, reference] : wright) EXPECT_NEAR(flap[rate], reference, 5e-4 * reference);
  // inextensible beam: the in-plane mode is softened by the spin, omega_c^2 = omega_f^2 - Omega^2
  for (const auto& [rate, omega_f] : flap)
    EXPECT_NEAR(chord[rate] * chord[rate], omega_f * omega_f - rate * rate,
                1e-3 * omega_f * omega_f);
}

}  // namespace
