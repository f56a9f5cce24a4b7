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

/// The values of `column` in the rows whose second column (node, element or joint id) is `id`,
/// one per output time in file order.
std::vector<double> series(const Csv& csv, const std::string& id, const std::string& column) {
  std::vector<double> out;
  const int c = csv.col(column);
  if (c < 0) return out;
  for (const auto& r : csv.rows)
    if (r.size() > static_cast<std::size_t>(c) && r[1] == id) out.push_back(std::stod(r[c]));
  return out;
}

/// The number after "key": in summary.json; NaN when the key is absent.
double summary_number(const fs::path& out, const std::string& key) {
  std::ifstream in(out / "summary.json");
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str(), quoted = "\"" + key + "\":";
  const std::size_t at = s.find(quoted);
  return at == std::string::npos ? std::nan("") : std::stod(s.substr(at + quoted.size()));
}

/// The joint equations hold at round-off at every output state (summary.json; docs/joints.md:
/// projected to 1e-14 of the model's size and of its speed scale). 1e-12 leaves room for the
/// size and speed scales of these models, all below 10 m and 500 m/s.
void expect_joints_hold(const fs::path& out) {
  constexpr double kRoundOff = 1e-12;
  EXPECT_LT(summary_number(out, "constraint_position"), kRoundOff);
  EXPECT_LT(summary_number(out, "constraint_velocity"), 500.0 * kRoundOff);
}

/// A copy of examples/`name` with `t_end` replaced (a shortened run of a long example), in `dir`;
/// empty when the model has no line "  t_end: ...".
fs::path shortened_copy(const std::string& name, const std::string& t_end, const fs::path& dir) {
  std::ifstream in(fs::path(FLEXDYN_SOURCE_DIR) / "examples" / name);
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const std::string key = "\n  t_end: ";
  const std::size_t at = s.find(key);
  if (at == std::string::npos) return {};
  const std::size_t end = s.find('\n', at + key.size());
  s.replace(at + key.size(), end - at - key.size(), t_end);
  const fs::path copy = dir / name;
  std::ofstream(copy) << s;
  return copy;
}

/// The trapezoid rule over samples y(t) from index `first` to `last`.
double trapezoid(const std::vector<double>& t, const std::vector<double>& y, std::size_t first,
                 std::size_t last) {
  double sum = 0.0;
  for (std::size_t k = first; k < last; ++k) sum += 0.5 * (y[k] + y[k + 1]) * (t[k + 1] - t[k]);
  return sum;
}

/// The index of the first output time at or after `t`.
std::size_t index_at(const std::vector<double>& times, double t) {
  std::size_t k = 0;
  while (k + 1 < times.size() && times[k] < t - 1e-9) ++k;
  return k;
}

/// Node ids of a member from `from` to `to` in `elements` elements ("<member>/<k>" inside).
std::vector<std::string> member_nodes(const std::string& member, const std::string& from,
                                      const std::string& to, int elements) {
  std::vector<std::string> ids{from};
  for (int k = 1; k < elements; ++k) ids.push_back(member + "/" + std::to_string(k));
  ids.push_back(to);
  return ids;
}

/// Adds the lumped masses of a member of equal elements (MODEL_FORMAT.md: each element gives
/// each of its two nodes half its mass) to `mass`, by node id.
void add_member_mass(std::map<std::string, double>& mass, const std::vector<std::string>& nodes,
                     double mass_per_length, double length) {
  const double half = 0.5 * mass_per_length * length / static_cast<double>(nodes.size() - 1);
  for (std::size_t k = 0; k + 1 < nodes.size(); ++k) {
    mass[nodes[k]] += half;
    mass[nodes[k + 1]] += half;
  }
}

/// Adds the lumped rotary inertia about z of a member of equal elements in the x-y plane, its
/// section axis 2 along z, to `inertia`, by node id (MODEL_FORMAT.md: each element gives each of
/// its two nodes half of rhoI2 l0 + rhoA l0^3 / 12 about section axis 2).
void add_member_inertia_z(std::map<std::string, double>& inertia,
                          const std::vector<std::string>& nodes, double rho_i2, double rho_a,
                          double length) {
  const double l0 = length / static_cast<double>(nodes.size() - 1);
  const double half = 0.5 * (rho_i2 * l0 + rho_a * l0 * l0 * l0 / 12.0);
  for (std::size_t k = 0; k + 1 < nodes.size(); ++k) {
    inertia[nodes[k]] += half;
    inertia[nodes[k + 1]] += half;
  }
}

/// Angular momentum about the global z axis at every output time of a model that moves in the
/// x-y plane (node axes b3 along z), from nodes.csv: the sum of m (x vy - y vx) + J_z wz over
/// the nodes of `mass`; `largest` receives the largest single node's share.
std::vector<double> angular_momentum_z(const Csv& nodes, const std::map<std::string, double>& mass,
                                       const std::map<std::string, double>& inertia_z,
                                       double& largest) {
  std::vector<double> h;
  largest = 0.0;
  for (const auto& [node, m] : mass) {
    const std::vector<double> x = series(nodes, node, "x"), y = series(nodes, node, "y");
    const std::vector<double> vx = series(nodes, node, "vx"), vy = series(nodes, node, "vy");
    const std::vector<double> wz = series(nodes, node, "wz");
    const auto j = inertia_z.find(node);
    const double jz = j == inertia_z.end() ? 0.0 : j->second;
    h.resize(x.size(), 0.0);
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double share = m * (x[k] * vy[k] - y[k] * vx[k]) + jz * wz[k];
      h[k] += share;
      largest = std::max(largest, std::abs(share));
    }
  }
  return h;
}

/// Linear momentum sum m v (component c = 0, 1, 2) at every output time, from nodes.csv.
std::vector<double> momentum(const Csv& nodes, const std::map<std::string, double>& mass, int c) {
  std::vector<double> p;
  for (const auto& [node, m] : mass) {
    const std::vector<double> v = series(nodes, node, std::string("v") + "xyz"[c]);
    p.resize(v.size(), 0.0);
    for (std::size_t k = 0; k < v.size(); ++k) p[k] += m * v[k];
  }
  return p;
}

/// The balance of linear momentum of the whole model between output indices `first` and
/// `last`, component c: the impulse of the forces that act on it from outside (the joint
/// reactions on its nodes from the ground, by the trapezoid rule over the outputs, plus its
/// weight `weight_c` (that component of M g) times the time) less the change of its momentum.
double momentum_balance(const Csv& nodes, const Csv& joints,
                        const std::map<std::string, double>& mass,
                        const std::vector<std::string>& ground_joints, double weight_c, int c,
                        std::size_t first, std::size_t last) {
  const std::vector<double> t = series(joints, ground_joints.front(), "time");
  std::vector<double> force(t.size(), 0.0);
  for (const std::string& j : ground_joints) {
    const std::vector<double> f = series(joints, j, std::string("F") + "xyz"[c]);
    for (std::size_t k = 0; k < t.size(); ++k) force[k] += f[k];
  }
  const std::vector<double> p = momentum(nodes, mass, c);
  return trapezoid(t, force, first, last) + weight_c * (t[last] - t[first]) - (p[last] - p[first]);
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
  // energy (measured 4.8e-10)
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

/// The rocker angle (from +x, about +z) of examples/four_bar_flexible.yaml's linkage with rigid
/// links at crank angle theta: A = (0, 0), |AB| = 0.1, |BC| = 0.35, |DC| = 0.3, D = (0.4, 0),
/// C on the side of the line B -> D where it is assembled (left of it, above the ground link:
/// a crank-rocker never changes branch).
double four_bar_rocker_angle(double theta) {
  const double a = 0.1, b = 0.35, c = 0.3, d = 0.4;
  const double bx = a * std::cos(theta), by = a * std::sin(theta);
  const double vx = d - bx, vy = -by, l = std::hypot(vx, vy);
  const double along = (b * b - c * c + l * l) / (2.0 * l);
  const double across = std::sqrt(b * b - along * along);
  const double cx = bx + (along * vx - across * vy) / l, cy = by + (along * vy + across * vx) / l;
  return std::atan2(cy, cx - d);
}

TEST(Examples, FourBarFlexibleFollowsItsDriveTheLoopClosureAndCarriesItsWeight) {
  const fs::path out = fresh_dir("four_bar_flexible");
  ASSERT_EQ(run(fs::path(FLEXDYN_SOURCE_DIR) / "examples/four_bar_flexible.yaml", out), 0);
  const Csv joints = read_csv(out / "joints.csv");
  const std::vector<double> t = series(joints, "A", "time");
  const std::vector<double> crank = series(joints, "A", "q"), rocker = series(joints, "D", "q");
  ASSERT_EQ(t.size(), 601u);  // every 2.5 ms to 1.5 s
  ASSERT_EQ(rocker.size(), t.size());
  const double pi = std::acos(-1.0);
  // The drive's equation holds at round-off (1e-14), so q equals the drive to 1e-10.
  constexpr double kDriveRoundOff = 1e-10;
  // Joint D's q against the rigid linkage: the links bend under their weight and inertia. The
  // rocker's end slope under its own weight alone, pinned at both ends, is
  // w L^3 / (24 EI) = 4.62 * 0.3^3 / (24 * 9.45) = 5.5e-4 rad; 5e-3 leaves room for the
  // inertia loads and the coupler's bending. The other branch or a slipping joint would be off
  // by tenths of a radian (the rocker swings through 0.7 rad).
  constexpr double kLinkDeflection = 5e-3;
  const double rocker_start = four_bar_rocker_angle(pi / 2);
  double lowest = 0.0, highest = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double drive =
        t[k] < 0.5 ? pi * (t[k] - 0.5 / pi * std::sin(pi * t[k] / 0.5)) : 2 * pi * (t[k] - 0.25);
    EXPECT_NEAR(crank[k], drive, kDriveRoundOff) << "t = " << t[k];
    EXPECT_NEAR(rocker[k], four_bar_rocker_angle(pi / 2 + crank[k]) - rocker_start, kLinkDeflection)
        << "t = " << t[k];
    lowest = std::min(lowest, rocker[k]);
    highest = std::max(highest, rocker[k]);
  }
  EXPECT_GT(highest - lowest, 0.6);  // a full turn of the crank: the rocker's whole swing
  expect_joints_hold(out);

  // The ground joints A and D carry the links' weight: over the crank's turn from t = 0.5 to
  // 1.5, the impulse of their forces and of the weight equals the change of momentum.
  const double steel = 7850.0;
  std::map<std::string, double> mass;
  add_member_mass(mass, member_nodes("crank", "A", "B1", 2), steel * 0.02 * 0.01, 0.1);
  add_member_mass(mass, member_nodes("coupler", "B2", "C1", 4), steel * 0.02 * 0.003, 0.35);
  add_member_mass(mass, member_nodes("rocker", "D", "C2", 4), steel * 0.02 * 0.003, 0.3);
  const Csv nodes = read_csv(out / "nodes.csv");
  double total_mass = 0.0;
  for (const auto& [node, m] : mass) total_mass += m;
  const double weight = 9.81 * total_mass;
  const std::size_t first = index_at(t, 0.5), last = t.size() - 1;
  // The reactions vibrate with the links (10 to 20 % of their mean, at periods of a few ms,
  // sampled every 2.5 ms): the trapezoid rule over the samples is good to a fraction of a
  // percent of the weight's impulse; 1 % of it. A missing reaction, spring or drive torque
  // in joints.csv would upset the balance by the whole weight.
  constexpr double kSampledImpulse = 0.01;
  const double impulse = weight * (t[last] - t[first]);
  for (int c = 0; c < 2; ++c)
    EXPECT_NEAR(
        momentum_balance(nodes, joints, mass, {"A", "D"}, c == 1 ? -weight : 0.0, c, first, last),
        0.0, kSampledImpulse * impulse)
        << "component " << c;

  // Ideal joints do no work; the drive's work is in external_work. The implicit integrator
  // damps the unresolved axial modes a little: the total only decreases, by less than 1e-3 of
  // the drive's work (measured 6e-6).
  const Csv energy = read_csv(out / "energy.csv");
  const int tot = energy.col("total"), work = energy.col("external_work");
  const double drive_work = std::stod(energy.rows.back()[work]);
  ASSERT_GT(drive_work, 0.0);
  for (const auto& r : energy.rows) {
    EXPECT_LT(std::stod(r[tot]), 1e-12 * drive_work) << "t = " << r[0];
    EXPECT_GT(std::stod(r[tot]), -1e-3 * drive_work) << "t = " << r[0];
  }
}

TEST(Examples, DeployableBoomSettlesOnTheSpringsRestAnglesAndKeepsItsMomentum) {
  const fs::path out = fresh_dir("deployable_boom");
  ASSERT_EQ(run(fs::path(FLEXDYN_SOURCE_DIR) / "examples/deployable_boom.yaml", out), 0);
  const double pi = std::acos(-1.0);
  const Csv joints = read_csv(out / "joints.csv");
  const Csv energy = read_csv(out / "energy.csv");
  const Csv nodes = read_csv(out / "nodes.csv");
  ASSERT_EQ(energy.rows.size(), 301u);  // every 0.05 s to 15 s
  const double k_root = 10.0, k_fold = 5.0;
  const std::map<std::string, double> rest = {
      {"root", -pi / 2}, {"fold1", 170.0 * pi / 180.0}, {"fold2", -170.0 * pi / 180.0}};
  // The springs' energy at the stowed position, k q_rest^2 / 2 each, is all there is at t = 0.
  const double stowed = 0.5 * k_root * rest.at("root") * rest.at("root") +
                        2.0 * 0.5 * k_fold * rest.at("fold1") * rest.at("fold1");
  const int kin = energy.col("kinetic"), str = energy.col("strain"), tot = energy.col("total");
  const int work = energy.col("external_work");
  EXPECT_NEAR(std::stod(energy.rows.front()[str]), stowed, 1e-12 * stowed);
  // Deployed: each hinge within 2e-3 rad (0.11 degrees) of its rest angle, the last swing of
  // the slowest, lightly damped mode, whose first overshoot is 0.06 rad; the boom at rest
  // (kinetic energy below 1e-6 of the stowed energy) and straight, its tip 3 m from the root
  // hinge (to 1 mm: the three segments in line).
  constexpr double kSettled = 2e-3;
  for (const auto& [joint, angle] : rest) {
    const std::vector<double> q = series(joints, joint, "q");
    ASSERT_EQ(q.size(), 301u) << joint;
    EXPECT_NEAR(q.back(), angle, kSettled) << joint;
  }
  const auto& last = energy.rows.back();
  EXPECT_LT(std::stod(last[kin]), 1e-6 * stowed);
  const std::vector<double> h0 = node_row(nodes, "15", "h0"), tip = node_row(nodes, "15", "tip");
  ASSERT_EQ(tip.size(), 16u);
  EXPECT_NEAR(std::hypot(tip[0] - h0[0], tip[1] - h0[1], tip[2] - h0[2]), 3.0, 1e-3);
  // The dampers took it all: their work (negative external work) is minus the stowed energy,
  // and the total kinetic + strain - work stays the stowed energy, less the implicit
  // integrator's damping of the unresolved beam modes (below 1e-3 of it; measured 6e-5).
  EXPECT_NEAR(std::stod(last[work]), -stowed, 1e-3 * stowed);
  for (const auto& r : energy.rows) {
    EXPECT_LT(std::stod(r[tot]), stowed * (1.0 + 1e-12)) << "t = " << r[0];
    EXPECT_GT(std::stod(r[tot]), stowed * (1.0 - 1e-3)) << "t = " << r[0];
  }
  expect_joints_hold(out);

  // No external force or moment: the centre of mass stays where it was (internal joint forces
  // cancel in pairs and the projection moves no centre of mass: round-off, 1e-12 m), and the
  // angular momentum about z stays zero to the integration error of the fixed steps (1e-4 of
  // the largest single node's share, the bus's and the boom's momenta being equal and opposite).
  const double rho = 1600.0, r_out = 0.02, r_in = 0.019;
  const double rho_a = rho * pi * (r_out * r_out - r_in * r_in);
  const double rho_i2 = rho * pi * (std::pow(r_out, 4) - std::pow(r_in, 4)) / 4.0;
  std::map<std::string, double> mass{{"bus", 100.0}, {"h0", 0.05},  {"h1a", 0.05}, {"h1b", 0.05},
                                     {"h2a", 0.05},  {"h2b", 0.05}, {"tip", 0.2}};
  std::map<std::string, double> inertia_z{{"bus", 16.7}};  // about the node axis b3 = z
  for (const auto& segment :
       {member_nodes("seg1", "h0", "h1a", 3), member_nodes("seg2", "h1b", "h2a", 3),
        member_nodes("seg3", "h2b", "tip", 3)}) {
    add_member_mass(mass, segment, rho_a, 1.0);
    add_member_inertia_z(inertia_z, segment, rho_i2, rho_a, 1.0);
  }
  double total_mass = 0.0;
  for (const auto& [node, m] : mass) total_mass += m;
  std::vector<double> cx(301, 0.0), cy(301, 0.0);
  for (const auto& [node, m] : mass) {
    const std::vector<double> x = series(nodes, node, "x"), y = series(nodes, node, "y");
    ASSERT_EQ(x.size(), 301u) << node;
    for (std::size_t k = 0; k < 301; ++k) {
      cx[k] += m * x[k] / total_mass;
      cy[k] += m * y[k] / total_mass;
    }
  }
  double largest_share = 0.0;
  const std::vector<double> h = angular_momentum_z(nodes, mass, inertia_z, largest_share);
  ASSERT_GT(largest_share, 0.0);
  for (std::size_t k = 0; k < 301; ++k) {
    EXPECT_LT(std::hypot(cx[k] - cx[0], cy[k] - cy[0]), 1e-12) << "t = " << energy.rows[k][0];
    EXPECT_LT(std::abs(h[k]), 1e-4 * largest_share) << "t = " << energy.rows[k][0];
  }
  // the bus turned the other way from the boom's unfolding (positively about z)
  const std::vector<double> bus = node_row(nodes, "15", "bus");
  EXPECT_GT(bus[9] * bus[12], 0.0);  // q0 q3 > 0: a positive turn about z
}

TEST(Examples, RobotArmFollowsItsDrivesAndVibratesAboutItsTarget) {
  const fs::path out = fresh_dir("robot_arm_two_link");
  ASSERT_EQ(run(fs::path(FLEXDYN_SOURCE_DIR) / "examples/robot_arm_two_link.yaml", out), 0);
  // a step that leaves the joints is projected, and the implicit integrator goes on with its
  // Jacobian (docs/joints.md) instead of computing it anew after a restart (2 410 Jacobians for
  // the 3 000 steps then; 403 now)
  EXPECT_LT(summary_number(out, "jacobian_evaluations"), summary_number(out, "steps") / 5);
  const double pi = std::acos(-1.0), move = 1.0;
  const Csv joints = read_csv(out / "joints.csv");
  const Csv nodes = read_csv(out / "nodes.csv");
  const Csv energy = read_csv(out / "energy.csv");
  const std::vector<double> t = series(joints, "shoulder", "time");
  ASSERT_EQ(t.size(), 1201u);  // every 2.5 ms to 3 s
  // Both joints follow the cycloidal profile to round-off (the drive's equation holds to 1e-14).
  constexpr double kDriveRoundOff = 1e-10;
  for (const std::string joint : {"shoulder", "elbow"}) {
    const std::vector<double> q = series(joints, joint, "q");
    ASSERT_EQ(q.size(), t.size());
    for (std::size_t k = 0; k < t.size(); ++k) {
      const double s = t[k] / move;
      const double profile = s < 1.0 ? pi / 2 * (s - std::sin(2 * pi * s) / (2 * pi)) : pi / 2;
      EXPECT_NEAR(q[k], profile, kDriveRoundOff) << joint << ", t = " << t[k];
    }
  }
  // After the move: the rigid arm's tip would stand at (-0.4, 0.5); the flexible one vibrates
  // about it. The mean over the two seconds of vibration (five periods of the first mode) is off
  // the centre by at most the amplitude / (pi * 5) for the unfinished period, plus the links'
  // foreshortening (amplitude^2 / reach): 1 cm for the 6.5 cm measured amplitude. The
  // vibration itself stays below 10 cm and above 1 cm: the links are flexible and undamped.
  const std::vector<double> x = series(nodes, "tip", "x"), y = series(nodes, "tip", "y");
  ASSERT_EQ(x.size(), t.size());
  const std::size_t first = index_at(t, move), last = t.size() - 1;
  const double span = t[last] - t[first];
  EXPECT_NEAR(trapezoid(t, x, first, last) / span, -0.4, 0.01);
  EXPECT_NEAR(trapezoid(t, y, first, last) / span, 0.5, 0.01);
  double farthest = 0.0;
  for (std::size_t k = first; k <= last; ++k)
    farthest = std::max(farthest, std::hypot(x[k] + 0.4, y[k] - 0.5));
  EXPECT_GT(farthest, 0.01);
  EXPECT_LT(farthest, 0.1);
  // Once the joints stand still the drives do no work (their power is torque times q', zero):
  // external_work stays where the move left it, to round-off; the vibration keeps its energy,
  // kinetic + strain constant (no damping in the model; the implicit integrator's damping of
  // the resolved first mode at 400 steps per period is far below 1e-5 of it).
  const int kin = energy.col("kinetic"), str = energy.col("strain");
  const int work = energy.col("external_work");
  // (from the first output after the step that ends the move)
  const std::size_t still = first + 1;
  const double w_move = std::stod(energy.rows[still][work]);
  const double e_move = std::stod(energy.rows[still][kin]) + std::stod(energy.rows[still][str]);
  ASSERT_GT(e_move, 0.0);
  for (std::size_t k = still; k < energy.rows.size(); ++k) {
    const auto& r = energy.rows[k];
    EXPECT_NEAR(std::stod(r[work]), w_move, 1e-12 * w_move) << "t = " << r[0];
    EXPECT_NEAR(std::stod(r[kin]) + std::stod(r[str]), e_move, 1e-5 * e_move) << "t = " << r[0];
  }
  // and during the move all of the drives' work went into the arm, less the implicit
  // integrator's damping of the axial modes (below 1e-4 of it)
  EXPECT_NEAR(e_move, w_move, 1e-4 * w_move);
  expect_joints_hold(out);

  // The shoulder's moment (joints.csv: on the arm, at the joint point, the origin) is the only
  // external moment about z: its impulse is the arm's angular momentum about the origin, to the
  // trapezoid rule over the outputs every 2.5 ms (1e-3 of the largest momentum). A wrong sign,
  // frame or point of the reported moment would miss by the whole momentum.
  const double rho = 2700.0;
  std::map<std::string, double> mass{{"elbow1", 1.0}, {"tip", 0.5}};
  std::map<std::string, double> inertia_z{{"elbow1", 1e-3}};
  const auto link1 = member_nodes("link1", "shoulder", "elbow1", 5);
  const auto link2 = member_nodes("link2", "elbow2", "tip", 4);
  add_member_mass(mass, link1, rho * 0.04 * 0.005, 0.5);
  add_member_mass(mass, link2, rho * 0.04 * 0.004, 0.4);
  // rectangle: width 0.04 along section axis 2 (z), height h in the plane: I2 = width h^3 / 12
  add_member_inertia_z(inertia_z, link1, rho * 0.04 * std::pow(0.005, 3) / 12.0, rho * 0.04 * 0.005,
                       0.5);
  add_member_inertia_z(inertia_z, link2, rho * 0.04 * std::pow(0.004, 3) / 12.0, rho * 0.04 * 0.004,
                       0.4);
  double largest_share = 0.0;
  const std::vector<double> h = angular_momentum_z(nodes, mass, inertia_z, largest_share);
  const std::vector<double> moment = series(joints, "shoulder", "Mz");
  ASSERT_EQ(h.size(), t.size());
  double largest = 0.0;
  for (double v : h) largest = std::max(largest, std::abs(v));
  ASSERT_GT(largest, 0.0);
  for (std::size_t k = 1; k < t.size(); ++k)
    EXPECT_NEAR(trapezoid(t, moment, 0, k), h[k] - h[0], 1e-3 * largest) << "t = " << t[k];
}

// The benchmark problems of Bauchau et al. (2016) as defined in REFERENCE.md 7-9 run for minutes
// (docs/joint_benchmarks.md): here shortened copies, checked on what must hold on the way.

TEST(Examples, Bauchau2016FourBarFollowsTheParallelogramWhileItsBarsTakeUpTheMisalignment) {
  const fs::path out = fresh_dir("bauchau2016_four_bar");
  const fs::path model = shortened_copy("bauchau2016_four_bar.yaml", "0.3", out);
  ASSERT_FALSE(model.empty());
  ASSERT_EQ(run(model, out), 0);
  const Csv joints = read_csv(out / "joints.csv");
  const Csv nodes = read_csv(out / "nodes.csv");
  const std::vector<double> t = series(joints, "A", "time");
  const std::vector<double> crank = series(joints, "A", "q"), follower = series(joints, "D", "q");
  const std::vector<double> ux = series(nodes, "C2", "ux"), uy = series(nodes, "C2", "uy");
  ASSERT_EQ(t.size(), 31u);  // every 10 ms to 0.3 s
  ASSERT_EQ(ux.size(), t.size());
  // The crank follows -0.6 t at round-off. With rigid bars the parallelogram's follower would
  // turn with the crank and C move as B, 0.12 (sin 0.6t, cos 0.6t - 1); the misaligned joint C
  // would lock it, the bars' bending takes it up: the in-plane moment at the middle of bar 1
  // is about 10 N m by t = 1 s, which bends the bars by 1e-4 of their length. 2e-3 rad and
  // 2e-4 m bound that with room; a follower that lost the parallelogram would be off by the
  // whole crank angle.
  constexpr double kDriveRoundOff = 1e-10, kBarsAngle = 2e-3, kBarsDeflection = 2e-4;
  for (std::size_t k = 0; k < t.size(); ++k) {
    EXPECT_NEAR(crank[k], -0.6 * t[k], kDriveRoundOff) << "t = " << t[k];
    EXPECT_NEAR(follower[k], -0.6 * t[k], kBarsAngle) << "t = " << t[k];
    EXPECT_NEAR(ux[k], 0.12 * std::sin(0.6 * t[k]), kBarsDeflection) << "t = " << t[k];
    EXPECT_NEAR(uy[k], 0.12 * (std::cos(0.6 * t[k]) - 1.0), kBarsDeflection) << "t = " << t[k];
  }
  expect_joints_hold(out);
  // No gravity, ideal joints: the drive's work is the gain of kinetic and strain energy, less
  // the implicit integrator's damping of the unresolved axial modes (below 1e-3 of the work).
  // The total starts at the kinetic energy of the initial state, whose velocities the
  // projection at t = 0 makes consistent with the drive's speed (node A turning at -0.6 rad/s).
  const Csv energy = read_csv(out / "energy.csv");
  const int tot = energy.col("total"), work = energy.col("external_work");
  const double drive_work = std::stod(energy.rows.back()[work]);
  const double start = std::stod(energy.rows.front()[tot]);
  ASSERT_GT(drive_work, 0.0);
  for (const auto& r : energy.rows) {
    EXPECT_LT(std::stod(r[tot]) - start, 1e-12 * drive_work) << "t = " << r[0];
    EXPECT_GT(std::stod(r[tot]) - start, -1e-3 * drive_work) << "t = " << r[0];
  }
}

TEST(Examples, Bauchau2016LateralBucklingStartsPastTheCriticalLoad) {
  const fs::path out = fresh_dir("bauchau2016_lateral_buckling");
  const fs::path model = shortened_copy("bauchau2016_lateral_buckling.yaml", "0.2", out);
  ASSERT_FALSE(model.empty());
  ASSERT_EQ(run(model, out), 0);
  const double pi = std::acos(-1.0), d = 1e-4;
  const Csv joints = read_csv(out / "joints.csv");
  const Csv nodes = read_csv(out / "nodes.csv");
  const std::vector<double> t = series(joints, "G", "time"), crank = series(joints, "G", "q");
  ASSERT_EQ(t.size(), 101u);  // every 2 ms to 0.2 s
  // The crank follows -phi(t) about +y at round-off; the link's top (joint C) stays at the
  // link's length from the rigid crank's tip B = G + c (cos phi, 0, sin phi): the link
  // shortens by 0.08 mm under 10 kN (EA = 33e6), 0.5 mm bounds it and the crank's own strain.
  std::map<std::string, std::vector<double>> top;
  for (const char* c : {"x", "y", "z"}) top[c] = series(nodes, "link_top", c);
  ASSERT_EQ(top["z"].size(), t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double phi = pi / 2 * (1.0 - std::cos(pi * t[k] / 0.4));
    EXPECT_NEAR(crank[k], -phi, 1e-10) << "t = " << t[k];
    const double bx = 0.95 + 0.05 * std::cos(phi), bz = -0.25 + 0.05 * std::sin(phi);
    EXPECT_NEAR(std::hypot(top["x"][k] - bx, top["y"][k] - d, top["z"][k] - bz), 0.25, 5e-4)
        << "t = " << t[k];
  }
  // Lateral buckling. The critical tip load of the cantilever, 4.013 sqrt(EI_z GJ) / L^2 =
  // 2.93 kN (REFERENCE.md 8). Below 0.8 of it the lateral offset d = 0.1 mm is amplified at
  // most about 1 / (1 - 0.8) = 5 times: the mid-span lateral displacement stays below 10 d.
  // Past it the strip buckles sideways: the displacement grows beyond 100 d (1 cm).
  const double critical = 4.013 * std::sqrt(608.3 * 877.2);
  const std::vector<double> fx = series(joints, "C", "Fx"), fy = series(joints, "C", "Fy"),
                            fz = series(joints, "C", "Fz");
  const std::vector<double> lateral = series(nodes, "beam/10", "uy");
  ASSERT_EQ(lateral.size(), t.size());
  double largest_load = 0.0, largest_lateral = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    largest_load = std::max(largest_load, std::hypot(fx[k], fy[k], fz[k]));
    if (largest_load < 0.8 * critical) {
      EXPECT_LT(std::abs(lateral[k]), 10.0 * d) << "t = " << t[k];
    }
    largest_lateral = std::max(largest_lateral, std::abs(lateral[k]));
  }
  EXPECT_GT(largest_load, critical);
  EXPECT_GT(largest_lateral, 100.0 * d);
  expect_joints_hold(out);
  // The explicit integrator keeps the energy balance to its tolerance: the total stays within
  // 1e-4 of the drive's largest work.
  const Csv energy = read_csv(out / "energy.csv");
  const int tot = energy.col("total"), work = energy.col("external_work");
  double largest_work = 0.0;
  for (const auto& r : energy.rows) largest_work = std::max(largest_work, std::stod(r[work]));
  ASSERT_GT(largest_work, 0.0);
  for (const auto& r : energy.rows)
    EXPECT_LT(std::abs(std::stod(r[tot])), 1e-4 * largest_work) << "t = " << r[0];
}

TEST(Examples, Bauchau2016RotatingShaftSpinsUpOnItsBearingsAndCarriesItsWeight) {
  const fs::path out = fresh_dir("bauchau2016_rotating_shaft");
  const fs::path model = shortened_copy("bauchau2016_rotating_shaft.yaml", "1.0", out);
  ASSERT_FALSE(model.empty());
  ASSERT_EQ(run(model, out), 0);
  const double pi = std::acos(-1.0);
  const Csv joints = read_csv(out / "joints.csv");
  const Csv nodes = read_csv(out / "nodes.csv");
  const std::vector<double> t = series(joints, "spin", "time");
  const std::vector<double> spin = series(joints, "spin", "q"),
                            far = series(joints, "bearing", "q");
  ASSERT_EQ(t.size(), 401u);  // every 2.5 ms to 1 s
  ASSERT_EQ(far.size(), t.size());
  // The driven end follows the spin angle (to round-off of angles up to 36 rad); the free end
  // turns with it, behind by the shaft's twist: the spin-up torque, (spin inertia 2.19 kg m^2)
  // x (largest acceleration 48 pi / 1 = 151 rad/s^2) = 330 N m, twists the driven half by
  // 330 x 3 / GJ = 3.6e-3 rad; 0.02 rad bounds it with the unbalance's torque m g e.
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double angle = t[k] <= 0.5 ? 24.0 * (t[k] - 0.5 / pi * std::sin(2 * pi * t[k]))
                                     : 12.0 + 48.0 * (t[k] - 0.5);
    EXPECT_NEAR(spin[k], angle, 1e-9) << "t = " << t[k];
    EXPECT_NEAR(far[k], spin[k], 0.02) << "t = " << t[k];
  }
  // The rigid joint holds the disk's centre of mass at e = 0.05 from the shaft's mid-span node.
  std::map<std::string, std::vector<double>> disk, mid;
  for (const char* c : {"x", "y", "z"}) {
    disk[c] = series(nodes, "disk", c);
    mid[c] = series(nodes, "mid", c);
  }
  for (std::size_t k = 0; k < t.size(); ++k)
    EXPECT_NEAR(std::hypot(disk["x"][k] - mid["x"][k], disk["y"][k] - mid["y"][k],
                           disk["z"][k] - mid["z"][k]),
                0.05, 1e-12)
        << "t = " << t[k];
  expect_joints_hold(out);
  // The bearings carry the weight: the impulse of the two ground joints' forces and of the
  // weight equals the change of momentum, vertically and sideways (the trapezoid rule over 400
  // samples, 26 per turn at 48 rad/s: 1 % of the weight's impulse).
  std::map<std::string, double> mass{{"disk", 70.573}};
  add_member_mass(mass, member_nodes("shaft1", "left", "mid", 6), 11.64, 3.0);
  add_member_mass(mass, member_nodes("shaft2", "mid", "right", 6), 11.64, 3.0);
  double total_mass = 0.0;
  for (const auto& [node, m] : mass) total_mass += m;
  EXPECT_NEAR(total_mass, 70.573 + 6 * 11.64, 1e-12);
  const double weight = 9.81 * total_mass, impulse = weight * t.back();
  for (int c = 1; c < 3; ++c)
    EXPECT_NEAR(momentum_balance(nodes, joints, mass, {"spin", "bearing"}, c == 2 ? -weight : 0.0,
                                 c, 0, t.size() - 1),
                0.0, 0.01 * impulse)
        << "component " << c;
  // energy: the explicit integrator keeps the balance within 1e-5 of the drive's work
  const Csv energy = read_csv(out / "energy.csv");
  const int tot = energy.col("total"), work = energy.col("external_work");
  const double drive_work = std::stod(energy.rows.back()[work]);
  ASSERT_GT(drive_work, 0.0);
  for (const auto& r : energy.rows)
    EXPECT_LT(std::abs(std::stod(r[tot])), 1e-5 * drive_work) << "t = " << r[0];
}

}  // namespace
