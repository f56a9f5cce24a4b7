// `flexdyn check` on each analysis type (docs/model_reader.md, "Modal and buckling analyses"):
// the analysis name and the summary lines, and for modal and buckling models their modes. It
// runs the built program (FLEXDYN_BINARY); the io test program does not depend on it, so a
// build of this target alone skips these tests when the program is missing.

#include <gtest/gtest.h>

#include <string>

#include "io/check_helpers.hpp"

namespace flexdyn::io {
namespace {

using testing::check;
using testing::CheckCommand;
using testing::has_lines;
using testing::Outcome;

/// A cantilever of 6 elements, 7 nodes, 36 free dofs, mass 3 (rhoA 2 over length 1, tip 1).
std::string cantilever(const std::string& analysis) {
  return "analysis: " + analysis +
         "\n"
         "sections:\n"
         "  - {id: s, EA: 1, GA2: 1, GA3: 1, GJ: 1, EI2: 1, EI3: 1, rhoA: 2, rhoJ: 1}\n"
         "nodes:\n"
         "  - {id: a, position: [0, 0, 0]}\n"
         "  - {id: b, position: [1, 0, 0], mass: 1, inertia: [1, 1, 1]}\n"
         "members:\n"
         "  - {id: m, section: s, from: a, to: b, elements: 6, e2: [0, 1, 0]}\n"
         "supports:\n"
         "  - {node: a, fix: all}\n"
         "loads:\n"
         "  - {node: b, force: [-1, 0, 0]}\n";
}

TEST_F(CheckCommand, ModalModelPrintsTheSummaryAndItsModes) {
  const Outcome o = check(
      "modal", cantilever("{type: modal, modes: 5, spin: {axis: [0, 0, 1], rates: [0, 50, 100]}}"));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_TRUE(has_lines(o.out, {"analysis: modal", "nodes: 7", "elements: 6", "dofs: 36", "mass: 3",
                                "length: 1", "modes: 5", "about: reference", "spin rates: 3"}));
  const Outcome about = check("modal_static", cantilever("{type: modal, about: static}"));
  ASSERT_EQ(about.exit_code, 0) << about.err;
  EXPECT_TRUE(has_lines(about.out, {"analysis: modal", "modes: 10", "about: static"}));
  EXPECT_EQ(about.out.find("spin"), std::string::npos) << about.out;
}

TEST_F(CheckCommand, BucklingModelPrintsTheSummaryAndItsModes) {
  const Outcome o = check("buckling", cantilever("{type: buckling, method: nonlinear}"));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_TRUE(has_lines(o.out, {"analysis: buckling", "nodes: 7", "elements: 6", "dofs: 36",
                                "mass: 3", "length: 1", "modes: 4", "method: nonlinear"}));
}

/// Static and dynamic models print what they always did: no modes line.
TEST_F(CheckCommand, StaticAndDynamicModelsPrintNoModes) {
  const Outcome stat = check("static", cantilever("{type: static}"));
  ASSERT_EQ(stat.exit_code, 0) << stat.err;
  EXPECT_TRUE(has_lines(stat.out, {"analysis: static", "dofs: 36"}));
  const Outcome dyn = check("dynamic", cantilever("{type: dynamic, t_end: 1}"));
  ASSERT_EQ(dyn.exit_code, 0) << dyn.err;
  EXPECT_TRUE(has_lines(dyn.out, {"analysis: dynamic", "nodes: 7", "elements: 6", "dofs: 36",
                                  "mass: 3", "length: 1"}));
  for (const Outcome* o : {&stat, &dyn}) {
    EXPECT_EQ(o->out.find("modes:"), std::string::npos) << o->out;
  }
}

TEST_F(CheckCommand, TooManyModesExitTwoAtTheValue) {
  const Outcome o = check("too_many", cantilever("{type: modal, modes: 40}"));
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("too_many.yaml:1:32: modes: 40 is more than the model's 36 free dofs"),
            std::string::npos)
      << o.err;
  EXPECT_TRUE(o.out.empty()) << o.out;
}

}  // namespace
}  // namespace flexdyn::io
