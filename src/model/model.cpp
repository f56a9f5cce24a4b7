#include "flexdyn/model/model.hpp"

namespace flexdyn::model {

TimeFunction TimeFunction::constant(double value) {
  return TimeFunction(std::to_string(value), [value](double) { return value; });
}

std::vector<DofFlags> constrained_components(const Model& model) {
  std::vector<DofFlags> flags(model.nodes.size(), DofFlags{});
  const auto valid = [&](int node) {
    return node >= 0 && static_cast<std::size_t>(node) < flags.size();
  };
  for (const Support& s : model.supports) {
    if (!valid(s.node)) continue;
    for (int c = 0; c < 6; ++c) flags[s.node][c] = flags[s.node][c] || s.fixed[c];
  }
  for (const Prescribed& p : model.prescribed) {
    if (!valid(p.node)) continue;
    for (int c = 0; c < 3; ++c) {
      if (p.displacement[c]) flags[p.node][c] = true;
    }
    if (p.rotation) {
      for (int c = 3; c < 6; ++c) flags[p.node][c] = true;  // rx ry rz all follow the motion
    }
  }
  return flags;
}

ModelSummary summarize(const Model& model) {
  ModelSummary summary;
  summary.nodes = static_cast<int>(model.nodes.size());
  summary.elements = static_cast<int>(model.elements.size());
  int constrained = 0;
  for (const DofFlags& f : constrained_components(model)) {
    for (bool c : f) constrained += c ? 1 : 0;
  }
  summary.dofs = 6 * summary.nodes - constrained;
  for (const Node& n : model.nodes) summary.mass += n.mass;
  for (const Element& e : model.elements) {
    summary.length += e.length;
    if (e.section >= 0 && static_cast<std::size_t>(e.section) < model.sections.size()) {
      summary.mass += model.sections[e.section].rhoA * e.length;
    }
  }
  return summary;
}

const char* analysis_name(AnalysisType type) {
  switch (type) {
    case AnalysisType::kStatic:
      return "static";
    case AnalysisType::kDynamic:
      return "dynamic";
    case AnalysisType::kModal:
      return "modal";
    case AnalysisType::kBuckling:
      return "buckling";
  }
  return "static";
}

}  // namespace flexdyn::model
