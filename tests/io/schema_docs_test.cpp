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
                          "modes",
                          "about",
                          "spin",
                          "rates",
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
                          "joints",
                          "at",
                          "axes",
                          "drive",
                          "spring",
                          "stiffness",
                          "damping",
                          "rest",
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
      EXPECT_EQ(k.type, "verner, esdirk or auto");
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

/// The key of `table` named `key`; a failure (and an empty key) if there is none.
SchemaKey schema_key(const std::string& table, const std::string& key) {
  for (const SchemaKey& k : model_schema()) {
    if (k.table == table && k.key == key) return k;
  }
  ADD_FAILURE() << "no key " << table << "." << key;
  return {};
}

/// The modal and buckling analyses (MODEL_FORMAT.md): their own keys with the defaults of
/// model.hpp, the static keys for their static solves, and the spin table.
TEST(Schema, ModalAndBucklingAnalyses) {
  EXPECT_EQ(schema_key("static analysis", "type").type, "static, dynamic, modal or buckling");
  const SchemaKey modal_modes = schema_key("modal analysis", "modes");
  EXPECT_EQ(modal_modes.default_value, "10");
  EXPECT_EQ(modal_modes.range, ">= 1");
  EXPECT_EQ(modal_modes.type, "an integer");
  const SchemaKey buckling_modes = schema_key("buckling analysis", "modes");
  EXPECT_EQ(buckling_modes.default_value, "4");
  EXPECT_EQ(buckling_modes.range, ">= 1");
  EXPECT_EQ(schema_key("modal analysis", "about").type, "reference or static");
  EXPECT_EQ(schema_key("modal analysis", "about").default_value, "reference");
  EXPECT_EQ(schema_key("modal analysis", "spin").type, "a map");
  EXPECT_FALSE(schema_key("modal analysis", "spin").required);
  EXPECT_EQ(schema_key("buckling analysis", "method").type, "linear or nonlinear");
  EXPECT_EQ(schema_key("buckling analysis", "method").default_value, "linear");
  for (const char* table : {"modal analysis", "buckling analysis"}) {
    EXPECT_EQ(schema_key(table, "steps").default_value, "1") << table;
    EXPECT_EQ(schema_key(table, "solver").default_value, "newton") << table;
    EXPECT_EQ(schema_key(table, "tolerance").default_value, "1e-10") << table;
    EXPECT_EQ(schema_key(table, "max_iterations").default_value, "100") << table;
  }
  EXPECT_TRUE(schema_key("spin", "axis").required);
  EXPECT_EQ(schema_key("spin", "center").default_value, "[0, 0, 0]");
  const SchemaKey rates = schema_key("spin", "rates");
  EXPECT_TRUE(rates.required);
  EXPECT_EQ(rates.type, "a list of numbers");
  EXPECT_EQ(rates.range, ">= 0");
  // each type has only its own keys
  for (const SchemaKey& k : model_schema()) {
    if (k.table == "modal analysis") {
      EXPECT_NE(k.key, "method");
    } else if (k.table == "buckling analysis") {
      EXPECT_TRUE(k.key != "about" && k.key != "spin") << k.key;
    } else if (k.table == "static analysis") {
      EXPECT_NE(k.key, "modes");
    }
  }
}

/// Every key's row of docs/model_reader.md, "Keys", is the schema's, cell by cell: a default or
/// rule changed in the schema and not in the docs (or the reverse) fails here.
TEST(Schema, EveryKeyRowOfTheReaderDocsIsTheSchemas) {
  const std::string docs =
      slurp(std::filesystem::path(FLEXDYN_SOURCE_DIR) / "docs" / "model_reader.md");
  ASSERT_FALSE(docs.empty());
  std::string table;
  std::size_t from = 0;
  for (const SchemaKey& k : model_schema()) {
    if (k.table != table) {  // each table's rows follow its bold heading
      table = k.table;
      from = docs.find("**" + table + "**\n");
      ASSERT_NE(from, std::string::npos) << "no heading **" << table << "**";
    }
    const std::string row = "| `" + k.key + "` | " + k.type + " | " +
                            (k.required ? "required" : k.default_value) + " | " + k.range + " | " +
                            k.description + " |\n";
    const std::size_t at = docs.find(row, from);
    const std::size_t next_heading = docs.find("\n**", from + 1);
    EXPECT_TRUE(at != std::string::npos && at < next_heading)
        << "docs/model_reader.md lacks, under **" << table << "**, the row\n"
        << row;
  }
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
