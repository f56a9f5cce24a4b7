#include <gtest/gtest.h>

#include "flexdyn/model/model.hpp"

namespace flexdyn::model {
namespace {

/// Three nodes in a line, two elements of lengths 1.5 and 2.5 with rhoA = 2; node masses 0.5,
/// 0 and 1; node 0 clamped; node 2 has a prescribed rotation and ux, and a support of uy.
Model three_node_model() {
  Model m;
  m.sections.push_back(Section{"s", 1, 1, 1, 1, 1, 1, 2.0, 0, 0, 0});
  for (int i = 0; i < 3; ++i) {
    Node n;
    n.id = std::to_string(i);
    m.nodes.push_back(n);
  }
  m.nodes[0].mass = 0.5;
  m.nodes[2].mass = 1.0;
  m.elements.push_back(Element{"e1", 0, 1, 0, Mat3::Identity(), 1.5});
  m.elements.push_back(Element{"e2", 1, 2, 0, Mat3::Identity(), 2.5});
  m.supports.push_back(Support{0, {true, true, true, true, true, true}});
  m.supports.push_back(Support{2, {false, true, false, false, false, false}});
  Prescribed p;
  p.node = 2;
  p.rotation = PrescribedRotation{};
  p.displacement[0] = TimeFunction::constant(0.0);
  m.prescribed.push_back(p);
  return m;
}

TEST(ConstrainedComponents, SupportsAndPrescribedMotion) {
  const auto flags = constrained_components(three_node_model());
  ASSERT_EQ(flags.size(), 3u);
  EXPECT_EQ(flags[0], (DofFlags{true, true, true, true, true, true}));
  EXPECT_EQ(flags[1], (DofFlags{}));
  // ux prescribed, uy supported, uz free, the rotation prescribed (rx ry rz).
  EXPECT_EQ(flags[2], (DofFlags{true, true, false, true, true, true}));
}

TEST(Summarize, CountsDofsMassAndLength) {
  const ModelSummary s = summarize(three_node_model());
  EXPECT_EQ(s.nodes, 3);
  EXPECT_EQ(s.elements, 2);
  EXPECT_EQ(s.dofs, 18 - 6 - 0 - 5);                // 7
  EXPECT_DOUBLE_EQ(s.mass, 0.5 + 1.0 + 2.0 * 4.0);  // nodes + rhoA (1.5 + 2.5)
  EXPECT_DOUBLE_EQ(s.length, 4.0);
}

TEST(Summarize, EmptyModel) {
  const ModelSummary s = summarize(Model{});
  EXPECT_EQ(s.nodes, 0);
  EXPECT_EQ(s.dofs, 0);
  EXPECT_EQ(s.mass, 0.0);
}

}  // namespace
}  // namespace flexdyn::model
