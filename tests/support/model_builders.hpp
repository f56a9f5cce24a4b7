#pragma once
// Small models built in code for tests of the layers below the reader.

#include <cmath>
#include <string>

#include "flexdyn/model/model.hpp"

namespace flexdyn::testing {

/// A straight cantilever along global x from the origin, clamped at node 0, n elements,
/// section axes E2 = global y, E3 = global z.
inline model::Model straight_cantilever(int n, double length, const model::Section& section) {
  model::Model m;
  m.sections.push_back(section);
  for (int k = 0; k <= n; ++k) {
    model::Node node;
    node.id = std::to_string(k);
    node.position = model::Vec3(length * k / n, 0.0, 0.0);
    m.nodes.push_back(node);
  }
  for (int k = 0; k < n; ++k) {
    model::Element e;
    e.id = std::string("e") + std::to_string(k + 1);
    e.node_i = k;
    e.node_j = k + 1;
    e.section = 0;
    e.length = length / n;
    m.elements.push_back(e);
  }
  model::Support clamp;
  clamp.node = 0;
  clamp.fixed.fill(true);
  m.supports.push_back(clamp);
  return m;
}

inline model::Section section_of(double ea, double ga, double gj, double ei) {
  model::Section s;
  s.id = "s";
  s.EA = ea;
  s.GA2 = s.GA3 = ga;
  s.GJ = gj;
  s.EI2 = s.EI3 = ei;
  return s;
}

/// A solid steel circle of radius 0.01 m (E 2.1e11, G 8.1e10, rho 7850, shear factor 0.9): EA,
/// GA, GJ = G 2I, EI with I = pi r^4 / 4, and the inertia rho A, rho 2I, rho I per length.
inline model::Section steel_rod_section() {
  const double r = 0.01, a = M_PI * r * r, i = M_PI * r * r * r * r / 4.0;
  model::Section s = section_of(2.1e11 * a, 0.9 * 8.1e10 * a, 8.1e10 * 2.0 * i, 2.1e11 * i);
  s.rhoA = 7850.0 * a;
  s.rhoJ = 7850.0 * 2.0 * i;
  s.rhoI2 = s.rhoI3 = 7850.0 * i;
  return s;
}

inline model::Load tip_load(int node, const model::Vec3& force, const model::Vec3& moment,
                            model::LoadFrame frame = model::LoadFrame::kGlobal) {
  model::Load l;
  l.node = node;
  l.force = force;
  l.moment = moment;
  l.frame = frame;
  return l;
}

}  // namespace flexdyn::testing
