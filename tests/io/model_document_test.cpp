// The editable model document (include/flexdyn/io/model_document.hpp): key-path overrides, the
// diagnostics traced back to the file's lines or to key paths, the YAML it writes, and the
// summary of `flexdyn check`.

#include "flexdyn/io/model_document.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace flexdyn::io {
namespace {

/// A static cantilever of 4 elements; line numbers below refer to this text.
const std::string kCantilever =
    "analysis: {type: static, steps: 2}\n"                                        // 1
    "sections:\n"                                                                 // 2
    "  - id: rod\n"                                                               // 3
    "    EA: 1.0e6\n"                                                             // 4
    "    GA2: 1.0e6\n"                                                            // 5
    "    GA3: 1.0e6\n"                                                            // 6
    "    GJ: 10\n"                                                                // 7
    "    EI2: 10\n"                                                               // 8
    "    EI3: 10\n"                                                               // 9
    "nodes:\n"                                                                    // 10
    "  - {id: root, position: [0, 0, 0]}\n"                                       // 11
    "  - {id: 7, position: [1, 0, 0]}\n"                                          // 12
    "members:\n"                                                                  // 13
    "  - {id: m, section: rod, from: root, to: 7, elements: 4, e2: [0, 1, 0]}\n"  // 14
    "supports:\n"                                                                 // 15
    "  - {node: root, fix: all}\n"                                                // 16
    "loads:\n"                                                                    // 17
    "  - {node: 7, force: [0, 0, -0.1]}\n";                                       // 18

class ModelDocumentTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        std::filesystem::temp_directory_path() /
        ("flexdyn_document_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) const {
    const std::filesystem::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }

  /// The messages of the ModelError that `f` throws (empty, and a test failure, if none).
  template <class F>
  static std::vector<std::string> errors_of(F&& f) {
    try {
      f();
    } catch (const ModelError& e) {
      return e.messages();
    }
    ADD_FAILURE() << "no ModelError";
    return {};
  }

  std::filesystem::path dir_;
};

TEST_F(ModelDocumentTest, LoadsAFileAndSetsValuesByKeyPath) {
  ModelDocument d = ModelDocument::load(write("m.yaml", kCantilever));
  EXPECT_DOUBLE_EQ(d.model().sections.at(0).EA, 1.0e6);
  d.set("sections.rod.EA", "2.5e6");
  EXPECT_DOUBLE_EQ(d.model().sections.at(0).EA, 2.5e6);
  d.set("sections.0.GJ", "20");  // an index where the entry has an id works too
  EXPECT_DOUBLE_EQ(d.model().sections.at(0).GJ, 20.0);
  d.set("loads.0.force", "[0, 0, -0.2]");  // a list entry without id: by index
  EXPECT_DOUBLE_EQ(d.model().loads.at(0).force.z(), -0.2);
  d.set("nodes.7.position", "[2, 0, 0]");  // an integer id selects by id, not index 7
  EXPECT_DOUBLE_EQ(d.model().nodes.at(1).position.x(), 2.0);
  d.update({{"analysis.steps", "5"}, {"analysis.solver", "levenberg-marquardt"}});
  EXPECT_EQ(d.model().analysis.steps, 5);
  EXPECT_EQ(d.model().analysis.solver, model::StaticSolver::kLevenbergMarquardt);
}

TEST_F(ModelDocumentTest, ABadOverrideLeavesTheDocumentAsItWas) {
  ModelDocument d = ModelDocument::load(write("m.yaml", kCantilever));
  const std::string before = d.to_yaml();
  const auto errors = errors_of([&] {
    d.update({{"sections.rod.EA", "2e6"}, {"sections.rod.GJ", "-1"}});
  });
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("m.yaml: set sections.rod.GJ: 'GJ' in section 'rod' is -1; expected a "
                           "number > 0"),
            std::string::npos)
      << errors[0];
  EXPECT_EQ(d.to_yaml(), before);
  EXPECT_DOUBLE_EQ(d.model().sections.at(0).EA, 1.0e6);
}

TEST_F(ModelDocumentTest, ReportsEveryBadPathValueAndKeyAtOnce) {
  ModelDocument d = ModelDocument::load(write("m.yaml", kCantilever));
  const auto errors = errors_of([&] {
    d.update({{"nodes.tip.position", "[1, 0, 0]"},
              {"analysis.stepz", "3"},
              {"sections.rod.EI2", "[1, 2"},
              {"analysis.steps.x", "1"}});
  });
  ASSERT_EQ(errors.size(), 4u);
  EXPECT_NE(errors[0].find("set nodes.tip.position: 'tip' selects no entry of nodes (entries: "
                           "root, 7)"),
            std::string::npos)
      << errors[0];
  EXPECT_NE(errors[1].find("set sections.rod.EI2: the value '[1, 2' is not YAML"),
            std::string::npos)
      << errors[1];
  EXPECT_NE(errors[2].find("set analysis.steps.x: analysis.steps is '2', which has no entry 'x'"),
            std::string::npos)
      << errors[2];
  EXPECT_NE(errors[3].find("set analysis.stepz: unknown key 'stepz'"), std::string::npos)
      << errors[3];
}

TEST_F(ModelDocumentTest, ErrorsOfTheFileKeepTheirLinesBesideAnOverride) {
  std::string text = kCantilever;
  text.replace(text.find("GJ: 10"), 6, "GJ: -10");  // line 7, value at column 9
  const std::string path = write("bad.yaml", text);
  const auto plain = errors_of([&] { ModelDocument::load(path); });
  ASSERT_EQ(plain.size(), 1u);
  EXPECT_EQ(plain[0].rfind(path + ":7:9: 'GJ' in section 'rod' is -10", 0), 0u) << plain[0];
  // the same error through the re-emitted document, with an override elsewhere
  const auto with_set = errors_of([&] { ModelDocument::load(path, {{"analysis.steps", "0"}}); });
  ASSERT_EQ(with_set.size(), 2u);
  EXPECT_EQ(with_set[0].rfind(path + ": set analysis.steps: 'steps'", 0), 0u) << with_set[0];
  EXPECT_EQ(with_set[1], plain[0]);
  // an override may repair the file (a template)
  const ModelDocument repaired = ModelDocument::load(path, {{"sections.rod.GJ", "10"}});
  EXPECT_DOUBLE_EQ(repaired.model().sections.at(0).GJ, 10.0);
}

TEST_F(ModelDocumentTest, AModelGivenAsJsonNamesKeyPaths) {
  const std::string json =
      R"({"analysis": {"type": "static"}, "sections": [{"id": "rod", "EA": 1, "GA2": 1, "GA3": 1,
      "GJ": 1, "EI2": "stiff", "EI3": 1}], "nodes": [{"id": "a", "position": [0, 0, 0]},
      {"id": "b", "position": [1, 0]}], "beams": [{"id": "e", "nodes": ["a", "b"], "section": "rod",
      "e2": [0, 1, 0]}], "supports": [{"node": "a", "fix": "all"}], "lods": []})";
  const auto errors = errors_of([&] { ModelDocument::from_text(json, "model"); });
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_NE(errors[0].find("model: sections.rod.EI2: 'EI2' in section 'rod' is 'stiff'"),
            std::string::npos)
      << errors[0];
  EXPECT_NE(errors[1].find("model: nodes.b.position: "), std::string::npos) << errors[1];
  EXPECT_NE(errors[2].find("model: lods: unknown key 'lods'"), std::string::npos) << errors[2];
}

TEST_F(ModelDocumentTest, WritesYamlThatReadsBackToTheSameModel) {
  ModelDocument d = ModelDocument::load(write("m.yaml", kCantilever));
  d.update({{"nodes.7.position", "[1.5, 0.25, 0]"}, {"title", "\"a: quoted # title\""}});
  const std::string yaml = d.to_yaml();
  const ModelDocument back = ModelDocument::from_text(yaml, "back");
  EXPECT_EQ(back.model().title, "a: quoted # title");
  ASSERT_EQ(back.model().nodes.size(), d.model().nodes.size());
  for (std::size_t i = 0; i < d.model().nodes.size(); ++i) {
    EXPECT_EQ(back.model().nodes[i].id, d.model().nodes[i].id);
    EXPECT_EQ(back.model().nodes[i].position, d.model().nodes[i].position);
  }
  EXPECT_EQ(back.model().elements.size(), 4u);
  EXPECT_EQ(back.to_yaml(), yaml);  // a fixed point
}

TEST_F(ModelDocumentTest, ACopyIsIndependent) {
  ModelDocument a = ModelDocument::load(write("m.yaml", kCantilever));
  ModelDocument b = a;
  b.set("sections.rod.EA", "3e6");
  EXPECT_DOUBLE_EQ(a.model().sections.at(0).EA, 1.0e6);
  EXPECT_DOUBLE_EQ(b.model().sections.at(0).EA, 3.0e6);
  EXPECT_EQ(b.source(), a.source());
}

TEST(ModelSummary, ListsWhatCheckPrints) {
  const ModelDocument d = ModelDocument::from_text(kCantilever, "m");
  const std::vector<SummaryEntry> s = model_summary(d.model());
  ASSERT_GE(s.size(), 7u);
  EXPECT_EQ(s[0].key, "analysis");
  EXPECT_EQ(std::get<std::string>(s[0].value), "static");
  EXPECT_EQ(s[1].key, "nodes");
  EXPECT_EQ(std::get<long long>(s[1].value), 5);  // 2 given, 3 interior of the member
  EXPECT_EQ(s[4].key, "dofs");
  EXPECT_EQ(std::get<long long>(s[4].value), 24);  // 5 nodes x 6, root fixed
  EXPECT_EQ(s[6].key, "length");
  EXPECT_DOUBLE_EQ(std::get<double>(s[6].value), 1.0);
}

TEST(ParseOverride, SplitsAtTheFirstEqualsSign) {
  const Override o = parse_override("title=a=b");
  EXPECT_EQ(o.key_path, "title");
  EXPECT_EQ(o.value, "a=b");
  EXPECT_THROW(parse_override("analysis.t_end"), ModelError);
  EXPECT_THROW(parse_override("=3"), ModelError);
}

}  // namespace
}  // namespace flexdyn::io
