// The schema is data shared by the reader, its messages and the docs: every key is documented,
// and every seed of the fuzzer corpus reads without a crash.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "flexdyn/io/model_reader.hpp"
#include "io/reader_test_helpers.hpp"

namespace flexdyn::io {
namespace {

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

TEST(Schema, CoversEveryKeyOfModelFormat) {
  std::set<std::string> keys;
  for (const SchemaKey& k : model_schema()) keys.insert(k.key);
  for (const char* key : {"title",
                          "analysis",
                          "type",
                          "steps",
                          "solver",
                          "tolerance",
                          "max_iterations",
                          "t_end",
                          "integrator",
                          "rtol",
                          "atol",
                          "max_step",
                          "rotations",
                          "parameters",
                          "formulation",
                          "kinematics",
                          "inertia",
                          "gravity",
                          "sections",
                          "id",
                          "EA",
                          "GA2",
                          "GA3",
                          "GJ",
                          "EI2",
                          "EI3",
                          "rhoA",
                          "rhoJ",
                          "rhoI2",
                          "rhoI3",
                          "material",
                          "E",
                          "nu",
                          "G",
                          "rho",
                          "shape",
                          "circle",
                          "radius",
                          "rectangle",
                          "width",
                          "height",
                          "tube",
                          "outer_radius",
                          "inner_radius",
                          "shear_factor",
                          "nodes",
                          "position",
                          "orientation",
                          "axis",
                          "angle_deg",
                          "angle",
                          "matrix",
                          "mass",
                          "velocity",
                          "angular_velocity",
                          "members",
                          "section",
                          "from",
                          "to",
                          "elements",
                          "arc",
                          "center",
                          "e2",
                          "beams",
                          "supports",
                          "node",
                          "fix",
                          "prescribed",
                          "rotation",
                          "displacement",
                          "ux",
                          "uy",
                          "uz",
                          "loads",
                          "force",
                          "moment",
                          "frame",
                          "scale",
                          "output",
                          "dir",
                          "every",
                          "vtk"}) {
    EXPECT_TRUE(keys.count(key)) << key;
  }
}

/// Beyond MODEL_FORMAT.md: the implicit integrator and fixed steps, each with its default and
/// rule in the schema (so in the reader's messages and docs/model_reader.md).
TEST(Schema, DynamicAnalysisHasTheImplicitIntegratorAndFixedStep) {
  bool integrator = false, step = false;
  for (const SchemaKey& k : model_schema()) {
    if (k.table != "dynamic analysis") continue;
    if (k.key == "integrator") {
      integrator = true;
      EXPECT_EQ(k.type, "verner or esdirk");
      EXPECT_EQ(k.default_value, "verner");
    }
    if (k.key == "step") {
      step = true;
      EXPECT_EQ(k.range, "> 0");
      EXPECT_TRUE(k.default_value.empty());  // adaptive steps when absent
      EXPECT_FALSE(k.required);
    }
  }
  EXPECT_TRUE(integrator);
  EXPECT_TRUE(step);
}

/// Beyond MODEL_FORMAT.md: the step limit of a dynamic analysis, by default the solver's.
TEST(Schema, DynamicAnalysisHasMaxSteps) {
  bool found = false;
  for (const SchemaKey& k : model_schema()) {
    if (k.key != "max_steps") continue;
    found = true;
    EXPECT_EQ(k.table, "dynamic analysis");
    EXPECT_EQ(k.type, "an integer");
    EXPECT_EQ(k.default_value, "50000000");
    EXPECT_EQ(k.range, ">= 1");
    EXPECT_FALSE(k.required);
  }
  EXPECT_TRUE(found);
}

TEST(Schema, EveryKeyIsInTheReaderDocs) {
  const std::string docs =
      slurp(std::filesystem::path(FLEXDYN_SOURCE_DIR) / "docs" / "model_reader.md");
  ASSERT_FALSE(docs.empty());
  for (const SchemaKey& k : model_schema()) {
    EXPECT_NE(docs.find("`" + k.key + "`"), std::string::npos) << k.table << "." << k.key;
    if (!k.range.empty()) {
      EXPECT_NE(docs.find(k.range), std::string::npos) << k.table << "." << k.key << " " << k.range;
    }
  }
}

TEST(FuzzCorpus, SeedsReadWithoutCrashAndValidSeedsAreValid) {
  const auto dir = std::filesystem::path(FLEXDYN_SOURCE_DIR) / "fuzz" / "corpus";
  int seeds = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    ++seeds;
    const ReadResult r = read_model_string(slurp(entry.path()), entry.path().filename());
    if (entry.path().filename().string().rfind("valid_", 0) == 0) {
      EXPECT_TRUE(r.model) << entry.path() << "\n" << testing::all_errors(r);
    } else {
      EXPECT_FALSE(r.model) << entry.path();
    }
  }
  EXPECT_GE(seeds, 4);
}

TEST(Examples, EveryExampleModelReadsWithoutErrors) {
  const auto dir = std::filesystem::path(FLEXDYN_SOURCE_DIR) / "examples";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no examples/";
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    const ReadResult r = read_model_file(entry.path().string());
    EXPECT_TRUE(r.model) << entry.path() << "\n" << testing::all_errors(r);
  }
}

}  // namespace
}  // namespace flexdyn::io
