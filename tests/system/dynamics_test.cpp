#include "flexdyn/system/dynamics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "support/allocation_counter.hpp"
#include "support/model_builders.hpp"

namespace flexdyn::system {
namespace {

model::Model spinning_cantilever() {
  model::Model m = testing::straight_cantilever(6, 2.0, testing::section_of(1e5, 5e4, 50, 80));
  m.sections[0].rhoA = 2.0;
  m.sections[0].rhoJ = 0.1;
  m.sections[0].rhoI2 = m.sections[0].rhoI3 = 0.05;
  m.analysis.type = model::AnalysisType::kDynamic;
  m.loads.push_back(testing::tip_load(6, {0, 3, 1}, {0.5, 0, 0}, model::LoadFrame::kNode));
  m.nodes[3].velocity = {0.1, 0.2, -0.3};
  m.nodes[4].angular_velocity = {1.0, -2.0, 0.5};
  return m;
}

TEST(DynamicSystem, RightHandSideAllocatesNothing) {
  const model::Model m = spinning_cantilever();
  const Structure s(m);
  const DynamicSystem sys(s, model::RotationParameters::kRodrigues,
                          model::InertiaModel::kConserving);
  DynamicWorkspace w = sys.make_workspace();
  Vector y, ydot(sys.state_size());
  sys.initial_state(y);
  sys.rhs(0.0, y.data(), ydot.data(), w);  // warm-up
  const long before = testing::g_new_calls.load();
  for (int k = 0; k < 10; ++k) sys.rhs(0.01 * k, y.data(), ydot.data(), w);
  EXPECT_EQ(testing::g_new_calls.load() - before, 0);
  EXPECT_TRUE(ydot.allFinite());
}

/// A single rigid body: the rotational equations reduce to Euler's equations
/// I omega' = -omega x I omega (paper eqs 39-40 with no load), and eq (13) at phi = 0 gives
/// phi' = omega.
TEST(DynamicSystem, RigidBodyFollowsEulersEquations) {
  model::Model m;
  model::Node n;
  n.id = "body";
  n.mass = 2.0;
  n.inertia = {1.0, 2.0, 3.0};
  n.angular_velocity = {0.3, -0.4, 0.5};
  n.velocity = {1.0, 0.0, 0.0};
  m.nodes.push_back(n);
  m.analysis.type = model::AnalysisType::kDynamic;
  const Structure s(m);
  for (auto kind : {model::RotationParameters::kRodrigues, model::RotationParameters::kEuler}) {
    const DynamicSystem sys(s, kind, model::InertiaModel::kConserving);
    DynamicWorkspace w = sys.make_workspace();
    Vector y, ydot(sys.state_size());
    sys.initial_state(y);
    sys.rhs(0.0, y.data(), ydot.data(), w);
    const Vec3 om = n.angular_velocity, i = n.inertia;
    const Vec3 expected(-(i(2) - i(1)) * om(1) * om(2) / i(0),
                        -(i(0) - i(2)) * om(0) * om(2) / i(1),
                        -(i(1) - i(0)) * om(0) * om(1) / i(2));
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(ydot(6 + c), expected(c), 1e-15);
      // phi' = omega at phi = 0 (eq 13); eps' = omega / 2 at eps = 0, eps4 = 1 (eq 10)
      const double factor = kind == model::RotationParameters::kEuler ? 0.5 : 1.0;
      EXPECT_NEAR(ydot(9 + c), factor * om(c), 1e-15);
      EXPECT_NEAR(ydot(c), n.velocity(c), 0.0);  // eq (75)
      EXPECT_NEAR(ydot(3 + c), 0.0, 0.0);        // no force
    }
    EXPECT_NEAR(ydot(sys.work_index()), 0.0, 0.0);  // no load, no power
  }
}

/// A free node without mass cannot be integrated: the error names it.
TEST(DynamicSystem, FreeNodeWithoutMassIsAnError) {
  model::Model m;
  model::Node n;
  n.id = "ghost";
  m.nodes.push_back(n);
  const Structure s(m);
  try {
    DynamicSystem sys(s, model::RotationParameters::kEuler, model::InertiaModel::kConserving);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'ghost'"), std::string::npos) << e.what();
  }
}

/// Prescribed rotation angle(t) = t^3 about z: omega_b = R^T z 3 t^2, omega_b' = R^T z 6 t, from
/// the central differences of the time function (accurate to ~1e-9).
TEST(DynamicSystem, PrescribedRotationRates) {
  model::Model m = testing::straight_cantilever(2, 1.0, testing::section_of(1, 1, 1, 1));
  m.supports.clear();
  model::Prescribed p;
  p.node = 0;
  p.rotation = model::PrescribedRotation{
      Vec3::UnitZ(), model::TimeFunction("t^3", [](double t) { return t * t * t; })};
  m.prescribed.push_back(p);
  m.sections[0].rhoA = 1.0;
  m.sections[0].rhoJ = 1.0;
  const Structure s(m);
  const DynamicSystem sys(s, model::RotationParameters::kRodrigues,
                          model::InertiaModel::kConserving);
  const double t = 0.7;
  const PrescribedState ps = sys.prescribed_state(0, t);
  EXPECT_NEAR(ps.omega(2), 3 * t * t, 1e-9);
  EXPECT_NEAR(ps.omega_dot(2), 6 * t, 1e-6);
  EXPECT_NEAR(ps.r(0, 0), std::cos(t * t * t), 1e-15);
  EXPECT_NEAR(ps.r(1, 0), std::sin(t * t * t), 1e-15);
}

/// spinning_cantilever() with its node list shuffled: the chain 0-1-...-6 listed as 0, 6, 3, 1,
/// 5, 2, 4 (a wide band in the model's order, as members' interior nodes give), with a second
/// load at a middle node.
model::Model shuffled_cantilever() {
  model::Model m = spinning_cantilever();
  m.loads.push_back(testing::tip_load(3, {0.2, -1, 0.5}, {0, 0.3, 0}));
  const std::vector<int> index_of = {0, 3, 5, 2, 6, 4, 1};  // chain node k -> list index
  std::vector<model::Node> nodes(m.nodes.size());
  for (std::size_t k = 0; k < m.nodes.size(); ++k) nodes[index_of[k]] = m.nodes[k];
  m.nodes = nodes;
  for (auto& e : m.elements) {
    e.node_i = index_of[e.node_i];
    e.node_j = index_of[e.node_j];
  }
  for (auto& s : m.supports) s.node = index_of[s.node];
  for (auto& l : m.loads) l.node = index_of[l.node];
  return m;
}

/// A state of the model's motion in the layout of `sys`: displacements, velocities, angular
/// velocities and rotations that differ from node to node (zero at the clamped node 0), the same
/// physical state whatever the order of the node blocks.
Vector moving_state(const DynamicSystem& sys) {
  Vector y;
  sys.initial_state(y);
  const model::Model& m = sys.structure().model();
  for (int n = 1; n < sys.structure().node_count(); ++n) {
    const double s = m.nodes[n].position.x();  // 0 ... 2 along the beam
    double* b = y.data() + sys.node_offset(n);
    const Vec3 u(0.01 * s, 0.05 * s * s, -0.03 * s);
    const Vec3 v(0.5 * s, -0.2 * std::sin(s), 0.3 * s * s);
    const Vec3 omega(0.4 * s, -0.7 * std::cos(s), 0.2 * s);
    const Vec3 p(0.05 * s, -0.02 * s * s, 0.08 * std::sin(s));
    for (int c = 0; c < 3; ++c) {
      b[c] = u(c);
      b[3 + c] = v(c);
      b[6 + c] = omega(c);
      b[9 + c] = p(c);  // a Rodrigues vector, or eps of the Euler parameters
    }
    if (sys.node_block() == 13) b[12] = std::sqrt(1.0 - p.squaredNorm());  // eps4
  }
  y(sys.work_index()) = 0.25;
  return y;
}

/// The bandwidth order is a permutation of the node blocks that makes the shuffled chain's
/// half-bandwidth that of a chain in order, (1 + 1) block - 1.
TEST(DynamicSystem, BandwidthOrderPermutesTheNodeBlocks) {
  const model::Model m = shuffled_cantilever();
  const Structure s(m);
  for (auto kind : {model::RotationParameters::kRodrigues, model::RotationParameters::kEuler}) {
    const DynamicSystem nodes(s, kind, model::InertiaModel::kConserving, StateOrder::kNodes);
    const DynamicSystem band(s, kind, model::InertiaModel::kConserving, StateOrder::kBandwidth);
    const int block = band.node_block();
    const int count = s.node_count();
    std::vector<int> offsets;
    for (int n = 0; n < count; ++n) {
      EXPECT_EQ(nodes.node_offset(n), n * block);  // the model's order
      EXPECT_EQ(band.node_offset(n) % block, 0) << n;
      offsets.push_back(band.node_offset(n));
    }
    std::sort(offsets.begin(), offsets.end());
    for (int k = 0; k < count; ++k) EXPECT_EQ(offsets[k], k * block) << k;  // distinct, 0 .. N-1
    EXPECT_EQ(band.state_size(), nodes.state_size());
    EXPECT_EQ(band.work_index(), count * block);  // the work stays last
    // chain neighbours in consecutive blocks; in the list order chain nodes 3 and 4 sit at list
    // indices 2 and 6: (4 + 1) block - 1
    EXPECT_EQ(band.jacobian_half_bandwidth(), 2 * block - 1);
    EXPECT_EQ(nodes.jacobian_half_bandwidth(), 5 * block - 1);
    for (const model::Element& e : m.elements)
      EXPECT_EQ(std::abs(band.node_offset(e.node_i) - band.node_offset(e.node_j)), block);
  }
}

/// The right-hand side does not depend on where the node blocks sit: the same physical state in
/// both orders gives the same derivatives of every node, bit for bit (the node loop and the power
/// sum run in the model's order either way); the initial state, the difference-quotient scales
/// and the output frame too.
TEST(DynamicSystem, RightHandSideIsIndependentOfTheStateOrder) {
  const model::Model m = shuffled_cantilever();
  const Structure s(m);
  for (auto kind : {model::RotationParameters::kRodrigues, model::RotationParameters::kEuler})
    for (auto inertia : {model::InertiaModel::kConserving, model::InertiaModel::kPaper}) {
      const DynamicSystem a(s, kind, inertia, StateOrder::kNodes);
      const DynamicSystem b(s, kind, inertia, StateOrder::kBandwidth);
      const int block = a.node_block();
      Vector y0a, y0b, scale_a, scale_b;
      a.initial_state(y0a);
      b.initial_state(y0b);
      a.state_scales(scale_a);
      b.state_scales(scale_b);
      const Vector ya = moving_state(a), yb = moving_state(b);
      DynamicWorkspace wa = a.make_workspace(), wb = b.make_workspace();
      Vector da(a.state_size()), db(b.state_size());
      const double t = 0.3;
      a.rhs(t, ya.data(), da.data(), wa);
      b.rhs(t, yb.data(), db.data(), wb);
      for (int n = 0; n < s.node_count(); ++n)
        for (int c = 0; c < block; ++c) {
          const int ia = a.node_offset(n) + c, ib = b.node_offset(n) + c;
          EXPECT_EQ(ya(ia), yb(ib)) << n << " " << c;  // the same physical state
          EXPECT_EQ(da(ia), db(ib)) << "node " << n << ", entry " << c;
          EXPECT_EQ(y0a(ia), y0b(ib)) << n << " " << c;
          EXPECT_EQ(scale_a(ia), scale_b(ib)) << n << " " << c;
        }
      EXPECT_EQ(da(a.work_index()), db(b.work_index()));
      EXPECT_NE(da(a.work_index()), 0.0);  // the loads do work: the power sum is exercised
      EXPECT_GT(da.norm(), 0.0);
      const model::Frame fa = a.make_frame(t, ya.data(), wa);
      const model::Frame fb = b.make_frame(t, yb.data(), wb);
      for (int n = 0; n < s.node_count(); ++n) {
        EXPECT_EQ(fa.nodes[n].position, fb.nodes[n].position) << n;
        EXPECT_EQ(fa.nodes[n].velocity, fb.nodes[n].velocity) << n;
        EXPECT_EQ(fa.nodes[n].q, fb.nodes[n].q) << n;
        EXPECT_EQ(fa.nodes[n].angular_velocity, fb.nodes[n].angular_velocity) << n;
      }
      ASSERT_EQ(fa.reactions.size(), fb.reactions.size());
      for (std::size_t r = 0; r < fa.reactions.size(); ++r) {
        EXPECT_EQ(fa.reactions[r].force, fb.reactions[r].force) << r;
        EXPECT_EQ(fa.reactions[r].moment, fb.reactions[r].moment) << r;
      }
      EXPECT_EQ(fa.energy.kinetic, fb.energy.kinetic);
      EXPECT_EQ(fa.energy.strain, fb.energy.strain);
      EXPECT_EQ(fa.energy.external_work, fb.energy.external_work);
    }
}

}  // namespace
}  // namespace flexdyn::system
