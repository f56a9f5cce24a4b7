// The dynamic right-hand side with joints against the number of joints (docs/joints.md,
// docs/performance.md): a chain of n rigid links on spherical joints (a hanging chain, 3
// equations per joint), of n links on revolute joints (5 per joint), and a flexible beam of n
// elements with the same beam cut at every node and welded by rigid joints (6 per joint, the
// beam's own right-hand side beside it). Per joint: the cost over the joint-free right-hand side.
// Also the exact Jacobian with joints, per joint.

#include <benchmark/benchmark.h>

#include <string>

#include "flexdyn/system/dynamics.hpp"
#include "support/joint_builders.hpp"
#include "support/model_builders.hpp"

namespace flexdyn::bench {
namespace {

/// n rigid links of 0.1 m along x, each a node at its centre joined to the next at their common
/// end, the first to the ground.
model::Model link_chain(int n, model::JointType type) {
  model::Model m;
  m.analysis.type = model::AnalysisType::kDynamic;
  m.gravity = model::Vec3(0, -9.81, 0);
  for (int k = 0; k < n; ++k) {
    model::Node link;
    link.id = "link" + std::to_string(k);
    link.position = model::Vec3(0.1 * k + 0.05, 0, 0);
    link.mass = 0.1;
    link.inertia = model::Vec3(1e-5, 1e-4, 1e-4);
    link.angular_velocity = model::Vec3(0, 0, 0.1 * (k % 3));
    m.nodes.push_back(link);
    const int previous = k == 0 ? model::kGround : k - 1;
    m.joints.push_back(testing::make_joint("j" + std::to_string(k), type, k, previous,
                                           model::Vec3(0.1 * k, 0, 0)));
  }
  return m;
}

/// The steel rod of n elements cut at each interior node: the right node of each cut is a copy
/// that the next element starts from, welded to the left one by a rigid joint.
model::Model welded_rod(int n) {
  model::Model m = testing::straight_cantilever(n, 1.0, testing::steel_rod_section());
  m.analysis.type = model::AnalysisType::kDynamic;
  m.gravity = model::Vec3(0, -9.81, 0);
  for (int k = 1; k < n; ++k) {
    model::Node copy = m.nodes[k];
    copy.id += "b";
    m.nodes.push_back(copy);
    const int c = static_cast<int>(m.nodes.size()) - 1;
    m.elements[k].node_i = c;
    m.joints.push_back(testing::make_joint("w" + std::to_string(k), model::JointType::kRigid, k, c,
                                           copy.position));
  }
  return m;
}

void run_rhs(benchmark::State& state, const model::Model& m) {
  const system::Structure s(m);
  const system::DynamicSystem sys(s, m.rotation_parameters, m.inertia);
  system::DynamicWorkspace w = sys.make_workspace();
  system::Vector y, ydot(sys.state_size());
  sys.initial_state(y);
  sys.rhs(0.0, y.data(), ydot.data(), w);
  for (auto _ : state) {
    sys.rhs(0.0, y.data(), ydot.data(), w);
    benchmark::DoNotOptimize(ydot.data());
  }
  state.counters["joints"] = static_cast<double>(m.joints.size());
  state.counters["equations"] = s.constraint_count();
  state.counters["per_joint"] = benchmark::Counter(
      static_cast<double>(std::max<std::size_t>(m.joints.size(), 1)),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_RhsSphericalChain(benchmark::State& state) {
  run_rhs(state, link_chain(static_cast<int>(state.range(0)), model::JointType::kSpherical));
}
void BM_RhsRevoluteChain(benchmark::State& state) {
  run_rhs(state, link_chain(static_cast<int>(state.range(0)), model::JointType::kRevolute));
}
void BM_RhsWeldedRod(benchmark::State& state) {
  run_rhs(state, welded_rod(static_cast<int>(state.range(0))));
}
void BM_RhsRodWithoutJoints(benchmark::State& state) {
  // the same rod in one piece: n - 1 nodes fewer and no joint
  model::Model m = testing::straight_cantilever(static_cast<int>(state.range(0)), 1.0,
                                                testing::steel_rod_section());
  m.analysis.type = model::AnalysisType::kDynamic;
  m.gravity = model::Vec3(0, -9.81, 0);
  run_rhs(state, m);
}

void BM_ProjectSphericalChain(benchmark::State& state) {
  const model::Model m = link_chain(static_cast<int>(state.range(0)), model::JointType::kSpherical);
  const system::Structure s(m);
  const system::DynamicSystem sys(s, m.rotation_parameters, m.inertia);
  system::DynamicWorkspace w = sys.make_workspace();
  system::Vector y0;
  sys.initial_state(y0);
  for (int k = 0; k < y0.size(); ++k) y0(k) += 1e-9 * ((k * 7) % 5 - 2);  // off the joints
  for (auto _ : state) {
    system::Vector y = y0;
    benchmark::DoNotOptimize(sys.project(0.0, y.data(), w).position);
  }
  state.counters["per_joint"] = benchmark::Counter(
      static_cast<double>(m.joints.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

/// The exact Jacobian with joints (DynamicSystem::jacobian, docs/joints.md "Implicit
/// integrator"), per joint: the welded rod's joints share no node, so each is its own group and
/// the cost is linear; a chain's joints form one group, whose block is dense in its nodes.
void run_jacobian(benchmark::State& state, const model::Model& m) {
  const system::Structure s(m);
  const system::DynamicSystem sys(s, m.rotation_parameters, m.inertia);
  system::DynamicWorkspace w = sys.make_workspace();
  system::Vector y;
  sys.initial_state(y);
  system::SparseMatrix j;
  sys.jacobian(0.0, y.data(), w, j);  // the pattern, once
  for (auto _ : state) {
    sys.jacobian(0.0, y.data(), w, j);
    benchmark::DoNotOptimize(j.valuePtr());
  }
  state.counters["state"] = sys.state_size();
  state.counters["nonzeros"] = static_cast<double>(j.nonZeros());
  state.counters["per_joint"] = benchmark::Counter(
      static_cast<double>(m.joints.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_JacobianWeldedRod(benchmark::State& state) {
  run_jacobian(state, welded_rod(static_cast<int>(state.range(0))));
}
void BM_JacobianSphericalChain(benchmark::State& state) {
  run_jacobian(state, link_chain(static_cast<int>(state.range(0)), model::JointType::kSpherical));
}

BENCHMARK(BM_RhsSphericalChain)->Arg(10)->Arg(100)->Arg(1000);
BENCHMARK(BM_RhsRevoluteChain)->Arg(10)->Arg(100)->Arg(1000);
BENCHMARK(BM_RhsWeldedRod)->Arg(10)->Arg(100)->Arg(1000);
BENCHMARK(BM_RhsRodWithoutJoints)->Arg(10)->Arg(100)->Arg(1000);
BENCHMARK(BM_ProjectSphericalChain)->Arg(10)->Arg(100)->Arg(1000);
BENCHMARK(BM_JacobianWeldedRod)->Arg(10)->Arg(100)->Arg(1000);
BENCHMARK(BM_JacobianSphericalChain)->Arg(10)->Arg(100);

}  // namespace
}  // namespace flexdyn::bench
