// The exact Jacobian df/dy of the dynamic system (DynamicSystem::jacobian) against central
// differences of the right-hand side, for each rotation parameterisation, on a model with
// every kind of term: bending and twisting beams in a general state, a follower force and a
// follower moment, a fixed global moment (its node-axis components turn with the node), gravity,
// a rigid body with gyroscopic terms, a hinged node (two rotation components held) and a node
// whose displacement is prescribed; and with joints of every type, a drive and a spring-damper.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "flexdyn/system/dynamics.hpp"
#include "support/joint_builders.hpp"
#include "support/model_builders.hpp"

namespace flexdyn::system {
namespace {

model::Model loaded_beam() {
  model::Model m = testing::straight_cantilever(5, 2.0, testing::section_of(1e4, 5e3, 60, 80));
  m.sections[0].rhoA = 2.0;
  m.sections[0].rhoJ = 0.1;
  m.sections[0].rhoI2 = m.sections[0].rhoI3 = 0.05;
  m.analysis.type = model::AnalysisType::kDynamic;
  m.gravity = {0, 0, -9.81};
  m.loads.push_back(testing::tip_load(5, {0, 3, 1}, {0.5, -0.2, 0.3}, model::LoadFrame::kNode));
  m.loads.push_back(testing::tip_load(3, {1, 0, 0}, {0.7, 0.4, -0.6}));
  m.loads.back().scale = model::TimeFunction("1 + t", [](double t) { return 1.0 + t; });
  m.nodes[5].mass = 0.5;
  m.nodes[5].inertia = {0.3, 0.2, 0.1};
  model::Support hinge;
  hinge.node = 2;
  hinge.fixed = {false, false, false, true, false, true};  // rx rz held: turns about b2
  m.supports.push_back(hinge);
  model::Prescribed p;
  p.node = 4;
  p.displacement[1] =
      model::TimeFunction("0.01*sin(3*t)", [](double t) { return 0.01 * std::sin(3.0 * t); });
  m.prescribed.push_back(p);
  return m;
}

/// A general state: displacements, velocities, angular velocities and rotation parameters of
/// tenths (held components zero), Euler parameters normalised.
Vector general_state(const DynamicSystem& sys, double parameter_scale) {
  Vector y;
  sys.initial_state(y);
  const model::Model& m = sys.structure().model();
  for (int n = 1; n < sys.structure().node_count(); ++n) {
    const double s = m.nodes[n].position.x();
    double* b = y.data() + sys.node_offset(n);
    for (int c = 0; c < 3; ++c) {
      const bool translation_free = sys.structure().dof(n, c) >= 0;
      const bool rotation_free = sys.structure().dof(n, 3 + c) >= 0;
      b[c] = translation_free ? 0.02 * s * std::sin(c + s) : 0.0;
      b[3 + c] = translation_free ? 0.3 * std::cos(2 * c + s) : 0.0;
      b[6 + c] = rotation_free ? 0.8 * std::sin(3 * c + 2 * s) : 0.0;
      b[9 + c] = rotation_free ? parameter_scale * std::cos(c + 3 * s) : 0.0;
    }
    if (sys.node_block() == 13 && sys.uses_euler_parameters(n)) {
      const Vec3 e(b[9], b[10], b[11]);
      b[12] = std::sqrt(1.0 - e.squaredNorm());
    }
  }
  return y;
}

/// Largest difference, relative to the largest entry, between the exact Jacobian and central
/// differences with step h (the work's row excluded).
double jacobian_error(const DynamicSystem& sys, const Vector& y, double t, double h) {
  DynamicWorkspace w = sys.make_workspace();
  SparseMatrix j;
  sys.jacobian(t, y.data(), w, j);
  Eigen::MatrixXd exact(j);
  const int n = sys.state_size();
  Eigen::MatrixXd diff = Eigen::MatrixXd::Zero(n, n);
  Vector fp(n), fm(n);
  for (int col = 0; col < n; ++col) {
    Vector yp = y, ym = y;
    yp(col) += h;
    ym(col) -= h;
    sys.rhs(t, yp.data(), fp.data(), w);
    sys.rhs(t, ym.data(), fm.data(), w);
    diff.col(col) = (fp - fm) / (2.0 * h);
  }
  diff.row(sys.work_index()).setZero();  // left out by design
  // Entries of held components never change (their rates are zero), so their columns do not
  // enter Newton's corrections; the right-hand side reads them anyway, so differences see them.
  const Structure& st = sys.structure();
  std::vector<int> held;
  for (int node = 0; node < st.node_count(); ++node) {
    const int o = sys.node_offset(node);
    bool rotation_held = true;
    for (int c = 0; c < 3; ++c) {
      if (st.dof(node, c) < 0) held.push_back(o + c), held.push_back(o + 3 + c);
      // a hinge's parameters stay along its free axis: the held directions are never taken
      if (st.dof(node, 3 + c) < 0) held.push_back(o + 6 + c), held.push_back(o + 9 + c);
      rotation_held = rotation_held && st.dof(node, 3 + c) < 0;
    }
    if (rotation_held)
      for (int q = 9; q < sys.node_block(); ++q) held.push_back(o + q);
  }
  for (const int col : held) diff.col(col).setZero(), exact.col(col).setZero();
  return (diff - exact).cwiseAbs().maxCoeff() / exact.cwiseAbs().maxCoeff();
}

/// A general state for the parameterisation: Rodrigues vectors of up to 0.3 (Euler parameters'
/// vector part of 0.15); for `switching` Rodrigues vectors of up to 4, so that the first switch
/// turns some nodes to Euler parameters and the Jacobian sees both kinds.
Vector state_for(DynamicSystem& sys, model::RotationParameters kind) {
  const bool switching = kind == model::RotationParameters::kSwitching;
  Vector y = general_state(sys, kind == model::RotationParameters::kEuler ? 0.15
                                : switching                               ? 4.0
                                                                          : 0.3);
  if (switching) {
    EXPECT_TRUE(sys.rebase_if_needed(y.data()));
    EXPECT_GT(sys.parameter_switches(), 0);
  }
  return y;
}

/// The exact Jacobian at (0.3, y) against central differences: a missing term (K, a rate
/// matrix, the gyroscopic, a load or a joint term) is off by O(1e-2) or more; central
/// differences at h = 1e-5 by h^2 f'''/6 and round-off, ~1e-11; above round-off the difference
/// error falls as h^2 (steps 4e-3 and 2e-3).
void expect_central_differences(const DynamicSystem& sys, const Vector& y, const char* label) {
  const double fine = jacobian_error(sys, y, 0.3, 1e-5);
  const double coarse = jacobian_error(sys, y, 0.3, 4e-3);
  const double medium = jacobian_error(sys, y, 0.3, 2e-3);
  std::printf("  %s: Jacobian error %.1e, %.1e, %.1e at h = 4e-3, 2e-3, 1e-5\n", label, coarse,
              medium, fine);
  EXPECT_LT(fine, 1e-8) << label;
  EXPECT_GT(coarse / medium, 3.0) << label;
  EXPECT_LT(coarse / medium, 5.0) << label;
}

const char* const kParameterisationNames[] = {"rodrigues", "euler", "switching"};

TEST(DynamicJacobian, MatchesCentralDifferencesForEachParameterisation) {
  const model::Model m = loaded_beam();
  const Structure s(m);
  for (auto kind : {model::RotationParameters::kRodrigues, model::RotationParameters::kEuler,
                    model::RotationParameters::kSwitching}) {
    DynamicSystem sys(s, kind, model::InertiaModel::kConserving);
    const Vector y = state_for(sys, kind);
    expect_central_differences(sys, y, kParameterisationNames[static_cast<int>(kind)]);
  }
}

/// A beam on a driven hub (the spin-up model's kind: translations held, the rotation prescribed,
/// angle = 2 t^2): the hub's frame, angular velocity and acceleration enter the neighbouring
/// element's forces and the inertia of the beam, which the Jacobian must follow.
TEST(DynamicJacobian, MatchesCentralDifferencesOnADrivenHub) {
  model::Model m = testing::straight_cantilever(4, 2.0, testing::section_of(1e4, 5e3, 60, 80));
  m.sections[0].rhoA = 2.0;
  m.sections[0].rhoJ = 0.1;
  m.sections[0].rhoI2 = m.sections[0].rhoI3 = 0.05;
  m.analysis.type = model::AnalysisType::kDynamic;
  m.supports[0].fixed = {true, true, true, false, false, false};
  model::Prescribed p;
  p.node = 0;
  p.rotation = model::PrescribedRotation{
      Vec3::UnitZ(), model::TimeFunction("2*t^2", [](double t) { return 2.0 * t * t; })};
  m.prescribed.push_back(p);
  const Structure s(m);
  for (auto kind : {model::RotationParameters::kRodrigues, model::RotationParameters::kEuler}) {
    DynamicSystem sys(s, kind, model::InertiaModel::kConserving);
    const Vector y = general_state(sys, kind == model::RotationParameters::kEuler ? 0.15 : 0.3);
    for (const double t : {0.3, 1.1}) {
      const double fine = jacobian_error(sys, y, t, 1e-5);
      std::printf("  parameterisation %d, t = %.1f: Jacobian error %.1e\n", static_cast<int>(kind),
                  t, fine);
      EXPECT_LT(fine, 1e-8) << static_cast<int>(kind) << " t " << t;
    }
  }
}

/// Rodrigues parameters re-based (R = R_base C(phi), the base of each node past the re-basing
/// norm set to its orientation): the Jacobian goes through the base rotations.
TEST(DynamicJacobian, MatchesCentralDifferencesAfterRebasing) {
  const model::Model m = loaded_beam();
  const Structure s(m);
  DynamicSystem sys(s, model::RotationParameters::kRodrigues, model::InertiaModel::kConserving);
  Vector y = general_state(sys, 4.0);
  ASSERT_TRUE(sys.rebase_if_needed(y.data()));
  y = general_state(sys, 0.3);  // the bases stay: parameters of tenths about them
  const double fine = jacobian_error(sys, y, 0.3, 1e-5);
  std::printf("  re-based Rodrigues parameters: Jacobian error %.1e\n", fine);
  EXPECT_LT(fine, 1e-8);
}

/// A free beam held by a spherical joint and a universal joint to the ground, a rigid body on a
/// revolute spring-damper hinge at its tip, a second body sliding on the first along a driven
/// prismatic joint, a third welded (rigid joint) to the beam's middle; apart, a body on a
/// cylindrical joint whose slide a support holds, and a body hinged by two held rotation
/// components on a spherical joint to a node whose y displacement and rotation are prescribed:
/// every joint type, six groups of joints (joints that share only the ground are apart).
model::Model jointed_model() {
  using model::JointType;
  model::Model m = testing::free_dynamic_beam();
  const auto body = [&m](const char* id, const Vec3& x, double mass, const Vec3& inertia) {
    model::Node b;
    b.id = id;
    b.position = x;
    b.mass = mass;
    b.inertia = inertia;
    m.nodes.push_back(b);
    return static_cast<int>(m.nodes.size()) - 1;
  };
  const int b5 = body("b5", Vec3(1.2, 0.1, 0), 0.8, Vec3(0.01, 0.02, 0.015));
  const int b6 = body("b6", Vec3(1.5, 0.1, 0.05), 0.3, Vec3(0.004, 0.003, 0.005));
  const int b7 = body("b7", Vec3(0.75, -0.1, 0.02), 0.5, Vec3(0.006, 0.008, 0.007));
  const int b8 = body("b8", Vec3(2.0, 1.0, 0.5), 0.6, Vec3(0.01, 0.012, 0.009));
  const int driven = body("driven", Vec3(2.5, -0.5, 0.2), 0.4, Vec3(0.003, 0.004, 0.005));
  const int b10 = body("b10", Vec3(2.7, -0.4, 0.25), 0.7, Vec3(0.008, 0.006, 0.01));
  m.joints.push_back(
      testing::make_joint("root", JointType::kSpherical, 0, model::kGround, Vec3::Zero()));
  m.joints.push_back(
      testing::make_joint("cross", JointType::kUniversal, 2, model::kGround, Vec3(0.5, 0, 0)));
  model::Joint hinge =
      testing::make_joint("hinge", JointType::kRevolute, b5, 4, Vec3(1.1, 0, 0), Vec3(0, 1, 1));
  hinge.spring = testing::joint_spring(3.0, 0.2, 0.1);
  m.joints.push_back(hinge);
  model::Joint slide = testing::make_joint("slide", JointType::kPrismatic, b6, b5,
                                           Vec3(1.3, 0.1, 0), Vec3(1, 0.2, 0));
  slide.drive =
      model::TimeFunction("0.1*sin(2*t)", [](double t) { return 0.1 * std::sin(2.0 * t); });
  m.joints.push_back(slide);
  m.joints.push_back(
      testing::make_joint("weld", JointType::kRigid, b7, 3, Vec3(0.75, -0.05, 0.01)));
  m.joints.push_back(testing::make_joint("sleeve", JointType::kCylindrical, b8, model::kGround,
                                         Vec3(2.0, 1.0, 0.5), Vec3(1, 0, 0.3)));
  m.joints.push_back(
      testing::make_joint("ball", JointType::kSpherical, b10, driven, Vec3(2.6, -0.45, 0.2)));
  model::Support no_slide;  // the sleeve's axis has a z component: b8 turns and no more
  no_slide.node = b8;
  no_slide.fixed = {false, false, true, false, false, false};
  m.supports.push_back(no_slide);
  model::Support pivot;  // b10 turns about z alone: its parameters stay along z
  pivot.node = b10;
  pivot.fixed = {false, false, false, true, true, false};
  m.supports.push_back(pivot);
  model::Prescribed p;
  p.node = driven;
  p.displacement[1] =
      model::TimeFunction("0.05*sin(3*t)", [](double t) { return 0.05 * std::sin(3.0 * t); });
  p.rotation = model::PrescribedRotation{
      Vec3(0, 0.6, 0.8), model::TimeFunction("t^2", [](double t) { return t * t; })};
  m.prescribed.push_back(p);
  return m;
}

/// With joints: the multipliers' part, through G a = gamma, and the joint kernels' terms, in
/// the model's state order and in the implicit integrator's (bandwidth-reducing) one.
TEST(DynamicJacobian, MatchesCentralDifferencesWithJoints) {
  const model::Model m = jointed_model();
  const Structure s(m);
  for (const auto order : {StateOrder::kNodes, StateOrder::kBandwidth})
    for (auto kind : {model::RotationParameters::kRodrigues, model::RotationParameters::kEuler,
                      model::RotationParameters::kSwitching}) {
      DynamicSystem sys(s, kind, model::InertiaModel::kConserving, order);
      ASSERT_TRUE(sys.has_analytic_jacobian());
      Vector y = state_for(sys, kind);
      for (int c = 0; c < 6; ++c)  // general_state leaves node 0 at rest
        y(sys.node_offset(0) + 3 + c) = 0.2 * std::cos(1.0 + c);
      const std::string label = std::string(kParameterisationNames[static_cast<int>(kind)]) +
                                (order == StateOrder::kNodes ? ", joints" : ", joints, RCM order");
      expect_central_differences(sys, y, label.c_str());
      if (order != StateOrder::kNodes || kind == model::RotationParameters::kSwitching) continue;
      // the joints' part is far above that resolution: the model without joints differs (not
      // for `switching`, whose switched nodes the joint-free system would read as Rodrigues)
      DynamicWorkspace w = sys.make_workspace();
      SparseMatrix with;
      sys.jacobian(0.3, y.data(), w, with);
      model::Model free = m;
      free.joints.clear();
      const Structure s_free(free);
      DynamicSystem sys_free(s_free, kind, model::InertiaModel::kConserving);
      DynamicWorkspace w_free = sys_free.make_workspace();
      SparseMatrix without;
      sys_free.jacobian(0.3, y.data(), w_free, without);
      const Eigen::MatrixXd a(with), b(without);
      EXPECT_GT((a - b).cwiseAbs().maxCoeff(), 1e-3 * a.cwiseAbs().maxCoeff());
    }
}

/// The pattern depends on the model only: a zero state and a general one give the same
/// structure (the implicit integrator's sparse factorisation analyses it once).
TEST(DynamicJacobian, PatternIndependentOfTheState) {
  const model::Model m = loaded_beam();
  const Structure s(m);
  DynamicSystem sys(s, model::RotationParameters::kSwitching, model::InertiaModel::kConserving);
  DynamicWorkspace w = sys.make_workspace();
  Vector y0;
  sys.initial_state(y0);
  SparseMatrix a, b;
  sys.jacobian(0.0, y0.data(), w, a);
  Vector y = general_state(sys, 4.0);
  sys.rebase_if_needed(y.data());
  sys.jacobian(0.3, y.data(), w, b);
  ASSERT_EQ(a.nonZeros(), b.nonZeros());
  for (int k = 0; k <= a.outerSize(); ++k) EXPECT_EQ(a.outerIndexPtr()[k], b.outerIndexPtr()[k]);
  for (int k = 0; k < a.nonZeros(); ++k) EXPECT_EQ(a.innerIndexPtr()[k], b.innerIndexPtr()[k]);
}

}  // namespace
}  // namespace flexdyn::system
