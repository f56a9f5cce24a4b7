// Free-flying beam (REFERENCE.md section 5, grade A), through the program and its result files:
// models_dynamic/free_flight.yaml, a free beam (no supports, no gravity) hit by a force F and a
// moment on one end node during 0 <= t < 0.1 (scale "t < 0.1 ? 1 : 0").
// - linear momentum sum m_n v_n (lumped masses: node mass + half rhoA l0 of each element, paper
//   eqs 62, 73) equals the impulse F * 0.1 after the pulse;
// - kinetic + strain energy and the angular momentum about the origin,
//   sum x_n x m_n v_n + R_n J_n omega_n, are constant after the pulse (J_n the lumped rotary
//   inertia, constant in the node axes with `inertia: conserving`);
// - energy.csv: total = kinetic + strain - external_work is constant (zero) over the whole run,
//   the pulse included: the work is integrated with the state.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dynamics_helpers.hpp"

namespace flexdyn::dynamics_verification {
namespace {

constexpr double kPulseEnd = 0.1;
const Vec3 kForce(0, 2, 1);  // free_flight.yaml

/// Lumped rotary inertia per node in its initial axes (= the node axes at all times for the
/// conserving model): sum over elements of S D S^T, S = R_0^T E0, D = diag(rhoJ l0, rhoI2 l0 +
/// rhoA l0^3 / 12, rhoI3 l0 + rhoA l0^3 / 12) / 2 (MODEL_FORMAT.md, paper eq 63), plus the node's
/// own principal inertia.
std::vector<Mat3> lumped_rotary_inertia(const model::Model& m) {
  std::vector<Mat3> j(m.nodes.size());
  for (std::size_t n = 0; n < m.nodes.size(); ++n) j[n] = m.nodes[n].inertia.asDiagonal();
  for (const model::Element& e : m.elements) {
    const model::Section& s = m.sections[e.section];
    const double l0 = e.length, bend = s.rhoA * l0 * l0 * l0 / 12.0;
    const Mat3 d = Vec3(s.rhoJ * l0, s.rhoI2 * l0 + bend, s.rhoI3 * l0 + bend).asDiagonal() * 0.5;
    for (int n : {e.node_i, e.node_j}) {
      const Mat3 s_n = m.nodes[n].orientation.transpose() * e.frame;
      j[n] += s_n * d * s_n.transpose();
    }
  }
  return j;
}

TEST(DynamicsFreeFlight, MomentumImpulseAndEnergyThroughTheProgram) {
  const auto path = dynamic_model_path("free_flight.yaml");
  const io::ReadResult read = io::read_model_file(path.string());
  ASSERT_TRUE(read.model.has_value());
  const model::Model& m = *read.model;
  const ProgramRun run = run_program(path, "free_flight");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  const Table nodes = read_table(run.out / "nodes.csv");
  const Table energy = read_table(run.out / "energy.csv");
  const std::string summary = read_text(run.out / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"ok\""), std::string::npos) << summary;

  const std::vector<double> mass = lumped_masses(m);
  const std::vector<Mat3> inertia = lumped_rotary_inertia(m);
  const std::size_t n_nodes = m.nodes.size();
  ASSERT_EQ(nodes.rows.size() % n_nodes, 0u);
  const std::size_t n_times = nodes.rows.size() / n_nodes;
  ASSERT_EQ(energy.rows.size(), n_times);
  const int c_t = nodes.column("time"), c_x = nodes.column("x"), c_v = nodes.column("vx"),
            c_q = nodes.column("q0"), c_w = nodes.column("wx");
  const Vec3 impulse = kForce * kPulseEnd;

  double p_error = 0.0, e_drift = 0.0, h_drift = 0.0, total_drift = 0.0, scale = 0.0;
  double e_after = -1.0;
  Vec3 h_after = Vec3::Zero();
  bool have_after = false;
  for (std::size_t k = 0; k < n_times; ++k) {
    Vec3 p = Vec3::Zero(), h = Vec3::Zero();
    double t = 0.0;
    for (std::size_t n = 0; n < n_nodes; ++n) {
      const auto& row = nodes.rows[k * n_nodes + n];
      EXPECT_EQ(nodes.ids[k * n_nodes + n], m.nodes[n].id);
      t = row[c_t];
      const Vec3 x(row[c_x], row[c_x + 1], row[c_x + 2]);
      const Vec3 v(row[c_v], row[c_v + 1], row[c_v + 2]);
      const Mat3 r = rotation_of_q({row[c_q], row[c_q + 1], row[c_q + 2], row[c_q + 3]});
      const Vec3 w(row[c_w], row[c_w + 1], row[c_w + 2]);
      p += mass[n] * v;
      h += x.cross(mass[n] * v) + r * (inertia[n] * w);
    }
    const auto& e = energy.rows[k];
    const double kinetic = e[energy.column("kinetic")], strain = e[energy.column("strain")];
    const double work = e[energy.column("external_work")], total = e[energy.column("total")];
    EXPECT_NEAR(total, kinetic + strain - work, 1e-14 * std::max(1.0, work));
    scale = std::max(scale, kinetic + strain);
    total_drift = std::max(total_drift, std::abs(total - energy.rows[0][energy.column("total")]));
    if (t < kPulseEnd + 1e-12) continue;  // the first row after the pulse is t = 0.1
    p_error = std::max(p_error, (p - impulse).norm() / impulse.norm());
    if (!have_after) {
      have_after = true;
      e_after = kinetic + strain;
      h_after = h;
    }
    e_drift = std::max(e_drift, std::abs(kinetic + strain - e_after) / e_after);
    h_drift = std::max(h_drift, (h - h_after).norm() / h_after.norm());
  }
  ASSERT_TRUE(have_after);
  total_drift /= scale;
  // summary.json statistics: the number of integrator steps
  const auto steps_at = summary.find("\"steps\":");
  ASSERT_NE(steps_at, std::string::npos);
  const double steps = std::strtod(summary.c_str() + steps_at + 8, nullptr);
  constexpr double kRtol = 1e-9;  // free_flight.yaml
  std::printf(
      "[measured] free flight: momentum vs impulse %.2e, energy drift after pulse %.2e, "
      "angular momentum drift %.2e, energy.csv total drift %.2e (of max K+U %.4g); "
      "%g steps, %.2f s\n",
      p_error, e_drift, h_drift, total_drift, scale, steps, run.seconds);
  // The momentum gained is the integrator's quadrature of the pulse: exact for the smooth part,
  // and across the discontinuity at t = 0.1 the error test shrinks the step until the velocity
  // error of that step is within rtol |v| + atol; the impulse is then exact to ~rtol.
  constexpr double kImpulseTolerance = 1e-6;
  EXPECT_LT(p_error, kImpulseTolerance);
  // Invariants of the free flight drift at most by the sum of the local errors: steps x rtol.
  const double kInvariantTolerance = steps * kRtol;
  EXPECT_LT(e_drift, kInvariantTolerance);
  EXPECT_LT(h_drift, kInvariantTolerance);
  EXPECT_LT(total_drift, kInvariantTolerance);
}

}  // namespace
}  // namespace flexdyn::dynamics_verification
