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

TEST(Examples, HubWithAppendagesKeepsItsCentreOfMassAndEnergy) {
  const fs::path out = fresh_dir("hub");
  // the example as written, shortened to 0.02 s of the 0.5 s run
  std::ifstream in(fs::path(FLEXDYN_SOURCE_DIR) / "examples/hub_appendages.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string model = text.str();
  const std::string from = "t_end: 0.5", to = "t_end: 0.02";
  ASSERT_NE(model.find(from), std::string::npos);
  model.replace(model.find(from), from.size(), to);
  const std::string e_from = "every: 0.01", e_to = "every: 0.005";
  model.replace(model.find(e_from), e_from.size(), e_to);
  const fs::path file = out / "hub_short.yaml";
  std::ofstream(file) << model;
  fs::create_directories(out / "res");
  ASSERT_EQ(run(file, out / "res"), 0);
  const Csv nodes = read_csv(out / "res/nodes.csv");
  const std::vector<double> hub = node_row(nodes, "0.02", "7");
  ASSERT_EQ(hub.size(), 16u);
  // A free structure under pure moments: the centre of mass stays at the origin, and by the
  // symmetry of the two appendages the hub, at the centre, stays there too (1e-8 of the 15 in
  // arm: the integrator tolerance rtol 1e-6 acts on motions of order 1e-2 in 0.02 s).
  EXPECT_LT(std::hypot(hub[0], hub[1], hub[2]), 1e-8 * 15.0);
  const std::vector<double> tip1 = node_row(nodes, "0.02", "1");
  const std::vector<double> tip13 = node_row(nodes, "0.02", "13");
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(tip1[c], -tip13[c], 1e-8 * 15.0);
  // the spin-up has begun: the tips turned about z
  EXPECT_GT(std::abs(tip1[1]), 1e-3);
  // energy balance: total = kinetic + strain - work stays 0 to the integrator tolerance
  const Csv energy = read_csv(out / "res/energy.csv");
  const int kin = energy.col("kinetic"), tot = energy.col("total");
  const double k_end = std::stod(energy.rows.back()[kin]);
  ASSERT_GT(k_end, 0.0);
  for (const auto& r : energy.rows) EXPECT_LT(std::abs(std::stod(r[tot])), 1e-5 * k_end);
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

}  // namespace
