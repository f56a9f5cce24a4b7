// The element and node loops of system/ on 1, 2 and 3 threads (system/threads.hpp): internal
// forces, residual and static tangent, the dynamic right-hand side (both inertia models, both
// rotation parameters) and the dynamic Jacobian must be the same bits for every thread count,
// the internal forces the bits of a plain serial loop over the elements, and the Jacobian filled
// in place the bits of its first assembly from triplets. The models are large
// enough for every loop to run in parallel (thousands of nodes and elements): a straight
// cantilever, and a branched comb whose junction nodes sum three elements each (where a changed
// summation order would show) and whose elements are not numbered along the beams.

#include "flexdyn/system/threads.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <thread>
#include <vector>

#include "flexdyn/rotations/so3.hpp"
#include "flexdyn/system/dynamics.hpp"
#include "flexdyn/system/structure.hpp"
#include "support/dynamic_states.hpp"
#include "support/joint_builders.hpp"
#include "support/model_builders.hpp"

namespace flexdyn::system {
namespace {

/// More elements and nodes than every loop's serial threshold (src/system/parallel.hpp).
constexpr int kSpineElements = 2400;
constexpr int kBranchEvery = 40;     // a branch at every 40th spine node
constexpr int kBranchElements = 12;  // elements per branch

model::Section dynamic_section() {
  model::Section s = testing::section_of(2.0e6, 8.0e5, 160.0, 200.0);
  s.rhoA = 0.8;
  s.rhoJ = 2.0e-4;
  s.rhoI2 = s.rhoI3 = 1.0e-4;
  return s;
}

model::Element element_between(const model::Model& m, int i, int j, const std::string& id) {
  model::Element e;
  e.id = id;
  e.node_i = i;
  e.node_j = j;
  e.section = 0;
  const Vec3 chord = m.nodes[j].position - m.nodes[i].position;
  e.length = chord.norm();
  const Vec3 e1 = chord / e.length;
  const Vec3 e2 = std::abs(e1.z()) < 0.9 ? Vec3(e1.cross(Vec3::UnitZ()).normalized())
                                         : Vec3(e1.cross(Vec3::UnitX()).normalized());
  e.frame.col(0) = e1;
  e.frame.col(1) = e2;
  e.frame.col(2) = e1.cross(e2);
  return e;
}

/// A spine along x with branches along y and z at every kBranchEvery-th node; the branch
/// elements come first in the element list, the spine's after them in reverse order.
model::Model branched_comb() {
  model::Model m;
  m.sections.push_back(dynamic_section());
  const double h = 1.0 / kSpineElements;
  for (int k = 0; k <= kSpineElements; ++k) {
    model::Node node;
    node.id = "s" + std::to_string(k);
    node.position = Vec3(k * h, 0.0, 0.0);
    m.nodes.push_back(node);
  }
  int branch = 0;
  for (int k = kBranchEvery; k < kSpineElements; k += kBranchEvery, ++branch) {
    const Vec3 direction = branch % 2 == 0 ? Vec3::UnitY() : Vec3::UnitZ();
    int previous = k;
    for (int b = 1; b <= kBranchElements; ++b) {
      model::Node node;
      node.id = "b" + std::to_string(branch) + "_" + std::to_string(b);
      node.position = m.nodes[k].position + direction * (b * 2.0 * h);
      m.nodes.push_back(node);
      const int current = static_cast<int>(m.nodes.size()) - 1;
      m.elements.push_back(element_between(m, previous, current, node.id));
      previous = current;
    }
  }
  for (int k = kSpineElements - 1; k >= 0; --k)
    m.elements.push_back(element_between(m, k, k + 1, "e" + std::to_string(k)));
  model::Support clamp;
  clamp.node = 0;
  clamp.fixed.fill(true);
  m.supports.push_back(clamp);
  return m;
}

model::Model cantilever() {
  return testing::straight_cantilever(kSpineElements, 1.0, dynamic_section());
}

/// Dynamic: gravity, a follower tip force and a fixed global moment on node 3.
model::Model dynamic(model::Model m, model::RotationParameters p, model::InertiaModel inertia) {
  m.analysis.type = model::AnalysisType::kDynamic;
  m.rotation_parameters = p;
  m.inertia = inertia;
  m.gravity = Vec3(0.0, 0.0, -9.81);
  m.loads.push_back(testing::tip_load(kSpineElements, Vec3(0.0, 1.0, -2.0), Vec3(0.1, 0.0, 0.2),
                                      model::LoadFrame::kNode));
  m.loads.push_back(testing::tip_load(3, Vec3(1.0, 0.0, 0.0), Vec3(0.0, 0.3, -0.1)));
  return m;
}

/// The cantilever with joints: a rigid body on a revolute spring-damper hinge at its tip and a
/// spherical joint holding its middle node to the ground (the Jacobian's joints' part).
model::Model with_joints(model::Model m) {
  model::Node body;
  body.id = "body";
  body.position = m.nodes[kSpineElements].position + Vec3(0.05, 0.0, 0.0);
  body.mass = 0.2;
  body.inertia = Vec3(1e-3, 2e-3, 1.5e-3);
  m.nodes.push_back(body);
  const int b = static_cast<int>(m.nodes.size()) - 1;
  model::Joint hinge = testing::make_joint("hinge", model::JointType::kRevolute, b, kSpineElements,
                                           m.nodes[kSpineElements].position, Vec3(0.0, 1.0, 1.0));
  hinge.spring = testing::joint_spring(3.0, 0.2);
  m.joints.push_back(hinge);
  const int middle = kSpineElements / 2;
  m.joints.push_back(testing::make_joint("pin", model::JointType::kSpherical, middle,
                                         model::kGround, m.nodes[middle].position));
  return m;
}

/// Every node displaced and turned by a few hundredths, smoothly varying with its index.
Poses deformed(const Structure& s) {
  Poses p = s.initial_poses();
  for (int n = 1; n < s.node_count(); ++n) {
    const double a = 0.01 * n;
    p.x[n] += 1e-3 * Vec3(std::sin(a), std::cos(1.3 * a), std::sin(0.7 * a));
    p.r[n] = p.r[n] * rotations::exp_so3<double>(
                          Vec3(0.05 * std::sin(a), 0.04 * std::cos(a), 0.03 * std::sin(2.0 * a)));
  }
  return p;
}

/// The state of `poses` with velocities and angular velocities of a few tenths.
Vector moving_state(const DynamicSystem& sys, const Poses& poses) {
  const model::Model& m = sys.structure().model();
  Vector y;
  sys.initial_state(y);
  for (int n = 1; n < sys.structure().node_count(); ++n) {
    double* b = y.data() + sys.node_offset(n);
    const Vec3 u = poses.x[n] - m.nodes[n].position;
    const Mat3 c = m.nodes[n].orientation.transpose() * poses.r[n];
    for (int i = 0; i < 3; ++i) {
      b[i] = u(i);
      b[3 + i] = 0.3 * std::sin(0.02 * n + i);
      b[6 + i] = 0.4 * std::cos(0.03 * n + 2 * i);
    }
    testing::write_rotation_parameters(sys.node_block(), c, b);
  }
  return y;
}

bool same_bits(const Vector& a, const Vector& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

bool same_bits(const SparseMatrix& a, const SparseMatrix& b) {
  const auto bytes = [](const SparseMatrix& m, auto* p) {
    return sizeof(*p) * static_cast<std::size_t>(m.nonZeros());
  };
  if (a.rows() != b.rows() || a.cols() != b.cols() || a.nonZeros() != b.nonZeros()) return false;
  if (a.nonZeros() == 0) return true;  // an empty matrix's arrays may be null (no memcmp)
  return std::memcmp(a.valuePtr(), b.valuePtr(), bytes(a, a.valuePtr())) == 0 &&
         std::memcmp(a.innerIndexPtr(), b.innerIndexPtr(), bytes(a, a.innerIndexPtr())) == 0 &&
         std::memcmp(a.outerIndexPtr(), b.outerIndexPtr(),
                     sizeof(int) * static_cast<std::size_t>(a.outerSize() + 1)) == 0;
}

/// Restores the calling thread's thread count after a test.
class Threads : public ::testing::Test {
 protected:
  void TearDown() override { set_thread_count(saved_); }
  const int saved_ = thread_count();
};

constexpr int kThreadCounts[] = {1, 2, 3};

/// The internal forces as one serial loop over the elements adds them.
Vector serial_internal_forces(const Structure& s, const Poses& p) {
  Vector f = Vector::Zero(6 * s.node_count());
  elements::Vec12 fe;
  for (int k = 0; k < s.element_count(); ++k) {
    const model::Element& e = s.model().elements[k];
    elements::internal_forces(s.kinematics(), s.geometry(k), s.stiffness(k),
                              {p.x[e.node_i], p.r[e.node_i]}, {p.x[e.node_j], p.r[e.node_j]}, fe);
    f.segment<6>(6 * e.node_i) += fe.head<6>();
    f.segment<6>(6 * e.node_j) += fe.tail<6>();
  }
  return f;
}

void expect_static_assembly_independent_of_threads(const model::Model& m) {
  const Structure s(m);
  const Poses p = deformed(s);
  const Vector serial = serial_internal_forces(s, p);
  Vector f1, r1, full1;
  SparseMatrix k1;
  double scale1 = 0.0;
  for (const int threads : kThreadCounts) {
    SCOPED_TRACE(threads);
    set_thread_count(threads);
    ASSERT_EQ(thread_count(), threads);
    Vector f, r, full;
    SparseMatrix k;
    double scale = 0.0;
    s.internal_forces(p, f);
    s.residual_and_tangent(p, 0.7, r, k, scale, &full);
    EXPECT_TRUE(same_bits(f, serial)) << "internal forces differ from the serial loop's";
    if (threads == 1) {
      f1 = f, r1 = r, full1 = full, k1 = k, scale1 = scale;
      continue;
    }
    EXPECT_TRUE(same_bits(f, f1));
    EXPECT_TRUE(same_bits(r, r1));
    EXPECT_TRUE(same_bits(full, full1));
    EXPECT_TRUE(same_bits(k, k1));
    EXPECT_EQ(std::memcmp(&scale, &scale1, sizeof scale), 0);
  }
  // the comparisons are of something: the forces and the tangent are not trivially zero
  EXPECT_GT(f1.norm(), 0.0);
  EXPECT_GT(Vector::Map(k1.valuePtr(), k1.nonZeros()).norm(), 0.0);
}

TEST_F(Threads, StaticAssemblyOfACantileverHasTheSameBitsForAnyThreadCount) {
  expect_static_assembly_independent_of_threads(cantilever());
}

TEST_F(Threads, StaticAssemblyOfABranchedModelHasTheSameBitsForAnyThreadCount) {
  const model::Model m = branched_comb();
  ASSERT_GT(m.nodes.size(), 2000u);
  expect_static_assembly_independent_of_threads(m);
}

void expect_dynamics_independent_of_threads(const model::Model& m, bool with_jacobian) {
  const Structure s(m);
  const DynamicSystem sys(s, m.rotation_parameters, m.inertia);
  const Vector y = moving_state(sys, deformed(s));
  Vector ydot1;
  SparseMatrix j1, tangent1;
  for (const int threads : kThreadCounts) {
    SCOPED_TRACE(threads);
    set_thread_count(threads);
    DynamicWorkspace w = sys.make_workspace();
    Vector ydot(sys.state_size());
    sys.rhs(0.3, y.data(), ydot.data(), w);
    SparseMatrix j, tangent;
    if (with_jacobian) {
      // the first call assembles by triplets, later ones add the same terms in place
      SparseMatrix by_triplets;
      sys.jacobian(0.3, y.data(), w, by_triplets);
      sys.jacobian(0.3, y.data(), w, j);
      EXPECT_TRUE(same_bits(j, by_triplets)) << "the in-place Jacobian differs from the triplets'";
      s.tangent_at(w.poses, 0.3, tangent);
    }
    if (threads == 1) {
      ydot1 = ydot, j1 = j, tangent1 = tangent;
      continue;
    }
    EXPECT_TRUE(same_bits(ydot, ydot1));
    EXPECT_TRUE(same_bits(j, j1));
    EXPECT_TRUE(same_bits(tangent, tangent1));
  }
  EXPECT_GT(ydot1.norm(), 0.0);
  EXPECT_NE(ydot1(sys.work_index()), 0.0);  // the external power, a sum over all nodes
  if (with_jacobian) {
    EXPECT_GT(j1.nonZeros(), tangent1.nonZeros());
  }
}

TEST_F(Threads, RhsAndJacobianHaveTheSameBitsForAnyThreadCount) {
  using model::InertiaModel;
  using model::RotationParameters;
  expect_dynamics_independent_of_threads(
      dynamic(cantilever(), RotationParameters::kRodrigues, InertiaModel::kConserving), true);
  expect_dynamics_independent_of_threads(
      dynamic(branched_comb(), RotationParameters::kEuler, InertiaModel::kConserving), true);
  expect_dynamics_independent_of_threads(
      with_joints(dynamic(cantilever(), RotationParameters::kRodrigues, InertiaModel::kConserving)),
      true);
}

TEST_F(Threads, RhsWithThePaperInertiaHasTheSameBitsForAnyThreadCount) {
  using model::InertiaModel;
  using model::RotationParameters;
  expect_dynamics_independent_of_threads(
      dynamic(branched_comb(), RotationParameters::kRodrigues, InertiaModel::kPaper), false);
}

TEST_F(Threads, PoolsSurviveChangingCountsAndConcurrentCallers) {
  // each calling thread keeps its own pool; a changed count replaces it (workers that have not
  // even started yet must still end)
  const model::Model m = testing::straight_cantilever(600, 1.0, dynamic_section());
  const Structure s(m);
  const Poses p = deformed(s);
  const Vector serial = serial_internal_forces(s, p);
  const auto repeat = [&](int first_count, int* mismatches) {
    AssemblyBuffers buffers;
    Vector f;
    for (int k = 0; k < 200; ++k) {
      set_thread_count(first_count + k % 3);
      s.internal_forces(p, f, buffers);
      *mismatches += same_bits(f, serial) ? 0 : 1;
    }
  };
  int here = 0, there = 0;
  std::thread other(repeat, 2, &there);
  repeat(3, &here);
  other.join();
  EXPECT_EQ(here, 0);
  EXPECT_EQ(there, 0);
}

TEST_F(Threads, ThreadCountsAreParsedStrictly) {
  EXPECT_EQ(parse_thread_count("1", "--threads"), 1);
  EXPECT_EQ(parse_thread_count("16", "--threads"), 16);
  for (const char* bad : {"0", "-1", "-2", "1.5", "two", "", "2x", " 2", "+2"}) {
    SCOPED_TRACE(bad);
    try {
      parse_thread_count(bad, "FLEXDYN_THREADS");
      ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("FLEXDYN_THREADS '" + std::string(bad) + "'"),
                std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("expected a positive integer"), std::string::npos);
    }
  }
  EXPECT_THROW(set_thread_count(0), std::invalid_argument);
}

}  // namespace
}  // namespace flexdyn::system
