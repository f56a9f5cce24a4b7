#include "flexdyn/io/result_writer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/writer_test_helpers.hpp"

namespace flexdyn::io {
namespace {

namespace fs = std::filesystem;
using model::Frame;
using model::Model;
using Row = std::vector<std::string>;
using testing::bits;
using testing::slurp;

constexpr const char* kNodesHeader = "time,node,x,y,z,ux,uy,uz,vx,vy,vz,q0,q1,q2,q3,wx,wy,wz";
constexpr const char* kElementsHeader =
    "time,element,gamma1,gamma2,gamma3,kappa1,kappa2,kappa3,N1,N2,N3,M1,M2,M3";
constexpr const char* kReactionsHeader = "time,node,Fx,Fy,Fz,Mx,My,Mz";
constexpr const char* kEnergyHeader = "time,kinetic,strain,external_work,total";

/// Doubles whose text form is easy to get wrong.
const std::vector<double> kAwkward = testing::awkward_doubles({1e16, -7.0, 2.0 / 3.0 * 1e-7, 0.0});

/// Lines of a file, without their '\n' (ids in these tests hold no line breaks).
std::vector<std::string> lines_of(const fs::path& path) {
  std::istringstream in(slurp(path));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// One CSV line split into fields, RFC 4180 quoting undone; fails the test on bad quoting.
Row split_csv(const std::string& line) {
  Row fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
        EXPECT_TRUE(i + 1 == line.size() || line[i + 1] == ',') << line;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      EXPECT_TRUE(fields.back().empty()) << line;
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  EXPECT_FALSE(quoted) << line;
  return fields;
}

/// Data rows of a CSV file (header checked separately, skipped here).
std::vector<Row> data_rows(const fs::path& path) {
  const std::vector<std::string> lines = lines_of(path);
  std::vector<Row> rows;
  for (std::size_t i = 1; i < lines.size(); ++i) rows.push_back(split_csv(lines[i]));
  return rows;
}

/// The whole field must be a number (strtod also reads "nan", "inf", "-inf").
double parse(const std::string& field) {
  char* end = nullptr;
  const double value = std::strtod(field.c_str(), &end);
  EXPECT_FALSE(field.empty());
  EXPECT_EQ(end, field.c_str() + field.size()) << "not a number: '" << field << "'";
  return value;
}

/// Field `first` onwards of `row` equal bit for bit the components of `expected`.
#define EXPECT_FIELDS_BITWISE(row, first, expected)                                         \
  do {                                                                                      \
    for (Eigen::Index k_ = 0; k_ < (expected).size(); ++k_) {                               \
      const std::string& field_ = (row)[static_cast<std::size_t>((first) + k_)];            \
      EXPECT_EQ(bits(parse(field_)), bits((expected)[k_]))                                  \
          << "field " << (first) + k_ << " '" << field_ << "' expected " << (expected)[k_]; \
    }                                                                                       \
  } while (false)

class ResultWriterTest : public testing::OutputDirectoryTest {
 protected:
  ResultWriterTest() : OutputDirectoryTest("flexdyn_result_writer_") {}

  /// Three nodes (an integer-looking id, a generated one, a plain one), two elements.
  static Model small_model() { return testing::two_element_model({"1", "m/1", "tip"}); }

  /// A frame with distinct, awkward values everywhere; `seed` makes frames differ.
  static Frame frame_for(const Model& model, double time, int seed) {
    int counter = seed;
    const auto next = [&counter] {
      const double value = kAwkward[static_cast<std::size_t>(counter) % kAwkward.size()];
      const double scale = 1.0 + 1e-3 * static_cast<double>(counter / kAwkward.size());
      ++counter;
      return value * scale;
    };
    const auto vec3 = [&next] { return Eigen::Vector3d(next(), next(), next()); };
    const auto quaternion = [&next] { return Eigen::Vector4d(next(), next(), next(), next()); };
    Frame frame = testing::filled_frame(model, time, vec3, quaternion);
    frame.reactions.push_back({0, vec3(), vec3()});
    frame.energy = {next(), next(), next()};
    return frame;
  }

  static void expect_node_row(const Row& row, double time, const std::string& id,
                              const model::NodeResult& r) {
    ASSERT_EQ(row.size(), 18u);
    EXPECT_EQ(bits(parse(row[0])), bits(time));
    EXPECT_EQ(row[1], id);
    EXPECT_FIELDS_BITWISE(row, 2, r.position);
    EXPECT_FIELDS_BITWISE(row, 5, r.displacement);
    EXPECT_FIELDS_BITWISE(row, 8, r.velocity);
    EXPECT_FIELDS_BITWISE(row, 11, r.q);
    EXPECT_FIELDS_BITWISE(row, 15, r.angular_velocity);
  }

  static void expect_element_row(const Row& row, double time, const std::string& id,
                                 const model::ElementResult& r) {
    ASSERT_EQ(row.size(), 14u);
    EXPECT_EQ(bits(parse(row[0])), bits(time));
    EXPECT_EQ(row[1], id);
    EXPECT_FIELDS_BITWISE(row, 2, r.gamma);
    EXPECT_FIELDS_BITWISE(row, 5, r.kappa);
    EXPECT_FIELDS_BITWISE(row, 8, r.force);
    EXPECT_FIELDS_BITWISE(row, 11, r.moment);
  }
};

TEST_F(ResultWriterTest, CreatesDirectoryAndWritesExactHeaderRows) {
  const ResultWriter writer(small_model(), dir_ / "a" / "b");
  EXPECT_EQ(writer.dir(), dir_ / "a" / "b");
  EXPECT_EQ(slurp(writer.dir() / "nodes.csv"), std::string(kNodesHeader) + "\n");
  EXPECT_EQ(slurp(writer.dir() / "elements.csv"), std::string(kElementsHeader) + "\n");
  EXPECT_EQ(slurp(writer.dir() / "reactions.csv"), std::string(kReactionsHeader) + "\n");
  EXPECT_EQ(slurp(writer.dir() / "energy.csv"), std::string(kEnergyHeader) + "\n");
  EXPECT_FALSE(fs::exists(writer.dir() / "summary.json"));
}

TEST_F(ResultWriterTest, TwoFramesReadBackBitIdentical) {
  const Model model = small_model();
  const Frame first = frame_for(model, 0.0, 0);
  const Frame second = frame_for(model, 0.1, 5);
  {
    ResultWriter writer(model, dir_);
    writer.write(first);
    writer.write(second);
  }
  const std::vector<Row> nodes = data_rows(dir_ / "nodes.csv");
  ASSERT_EQ(nodes.size(), 6u);
  const std::vector<Row> elements = data_rows(dir_ / "elements.csv");
  ASSERT_EQ(elements.size(), 4u);
  for (std::size_t f = 0; f < 2; ++f) {
    const Frame& frame = f == 0 ? first : second;
    for (std::size_t n = 0; n < 3; ++n) {
      expect_node_row(nodes[3 * f + n], frame.time, model.nodes[n].id, frame.nodes[n]);
    }
    for (std::size_t e = 0; e < 2; ++e) {
      expect_element_row(elements[2 * f + e], frame.time, model.elements[e].id, frame.elements[e]);
    }
  }
  // The integer-looking id stays as is.
  EXPECT_TRUE(lines_of(dir_ / "nodes.csv")[1].starts_with("0,1,"));
}

TEST_F(ResultWriterTest, AwkwardDoublesAreShortestRoundTripText) {
  Model model = small_model();
  model.output.elements = std::vector<int>{};
  Frame frame;
  frame.time = 0.1;
  frame.nodes.resize(3);
  frame.nodes[0].position = {0.1, 1.0 / 3.0, 1e-300};
  frame.nodes[0].displacement = {-0.0, 5e-324, 1.7976931348623157e308};
  {
    ResultWriter writer(model, dir_);
    writer.write(frame);
  }
  const Row row = data_rows(dir_ / "nodes.csv").at(0);
  EXPECT_EQ(row[0], "0.1");
  EXPECT_EQ(row[2], "0.1");
  EXPECT_EQ(row[3], "0.3333333333333333");
  EXPECT_EQ(row[4], "1e-300");
  EXPECT_EQ(row[5], "-0");
  EXPECT_EQ(row[6], "5e-324");
  EXPECT_EQ(row[7], "1.7976931348623157e+308");
  EXPECT_EQ(row[11], "1");  // q0 of the identity
  EXPECT_EQ(row[12], "0");
  EXPECT_TRUE(std::signbit(parse(row[5])));
  EXPECT_EQ(bits(parse(row[6])), bits(5e-324));
}

TEST_F(ResultWriterTest, NonFiniteValuesAreNanInfMinusInf) {
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Model model = small_model();
  model.output.nodes = std::vector<int>{0};
  model.output.elements = std::vector<int>{};
  Frame frame;
  frame.nodes.resize(3);
  frame.nodes[0].position = {kNan, -kNan, kInf};
  frame.nodes[0].displacement = {-kInf, 0, 0};
  frame.energy = {kInf, 1.0, 2.0};
  {
    ResultWriter writer(model, dir_);
    writer.write(frame);
  }
  const Row row = data_rows(dir_ / "nodes.csv").at(0);
  EXPECT_EQ(row[2], "nan");
  EXPECT_EQ(row[3], "nan");
  EXPECT_EQ(row[4], "inf");
  EXPECT_EQ(row[5], "-inf");
  EXPECT_TRUE(std::isnan(parse(row[2])));
  EXPECT_EQ(lines_of(dir_ / "energy.csv").at(1), "0,inf,1,2,inf");
}

TEST_F(ResultWriterTest, NodeAndElementSelectionInListedOrder) {
  Model model = small_model();
  model.output.nodes = std::vector<int>{2, 0};
  model.output.elements = std::vector<int>{1};
  const Frame frame = frame_for(model, 0.5, 3);
  {
    ResultWriter writer(model, dir_);
    writer.write(frame);
  }
  const std::vector<Row> nodes = data_rows(dir_ / "nodes.csv");
  ASSERT_EQ(nodes.size(), 2u);
  expect_node_row(nodes[0], 0.5, "tip", frame.nodes[2]);
  expect_node_row(nodes[1], 0.5, "1", frame.nodes[0]);
  const std::vector<Row> elements = data_rows(dir_ / "elements.csv");
  ASSERT_EQ(elements.size(), 1u);
  expect_element_row(elements[0], 0.5, "m:2", frame.elements[1]);
}

TEST_F(ResultWriterTest, NoElementsSelectedLeavesHeaderOnly) {
  Model model = small_model();
  model.output.elements = std::vector<int>{};
  Frame frame = frame_for(model, 1.0, 0);
  {
    ResultWriter writer(model, dir_);
    writer.write(frame);
    frame.elements.clear();  // a solver need not compute results nobody writes
    writer.write(frame);
  }
  EXPECT_EQ(slurp(dir_ / "elements.csv"), std::string(kElementsHeader) + "\n");
  EXPECT_EQ(data_rows(dir_ / "nodes.csv").size(), 6u);
}

TEST_F(ResultWriterTest, ReactionRowsNameTheNode) {
  const Model model = small_model();
  Frame frame = frame_for(model, 0.25, 1);
  frame.reactions = {{2, {1.5, -0.1, 1e-300}, {0.0, -0.0, 7.0}},
                     {1, {1.0 / 3.0, 2.0, 3.0}, {4.0, 5.0, 6.0}}};
  {
    ResultWriter writer(model, dir_);
    writer.write(frame);
    frame.reactions.clear();  // a frame without reactions adds no row
    writer.write(frame);
  }
  const std::vector<Row> rows = data_rows(dir_ / "reactions.csv");
  ASSERT_EQ(rows.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    ASSERT_EQ(rows[i].size(), 8u);
    EXPECT_EQ(rows[i][0], "0.25");
    EXPECT_EQ(rows[i][1], i == 0 ? "tip" : "m/1");
  }
  EXPECT_FIELDS_BITWISE(rows[0], 2, Eigen::Vector3d(1.5, -0.1, 1e-300));
  EXPECT_FIELDS_BITWISE(rows[0], 5, Eigen::Vector3d(0.0, -0.0, 7.0));
  EXPECT_FIELDS_BITWISE(rows[1], 2, Eigen::Vector3d(1.0 / 3.0, 2.0, 3.0));
  EXPECT_FIELDS_BITWISE(rows[1], 5, Eigen::Vector3d(4.0, 5.0, 6.0));
}

TEST_F(ResultWriterTest, JointRowsFollowMODEL_FORMAT) {
  Model model = small_model();
  model::Joint hinge;
  hinge.id = "hinge";
  hinge.type = model::JointType::kRevolute;
  hinge.node_a = 2;
  hinge.node_b = model::kGround;
  model::Joint weld = hinge;
  weld.id = "we,ld";
  weld.type = model::JointType::kRigid;
  model.joints = {hinge, weld};
  Frame frame = frame_for(model, 0.5, 3);
  frame.joints.resize(2);
  frame.joints[0] = {{1.5, -2.0, 1e-300}, {0.25, 0.0, -7.0}, 1.0 / 3.0, -4.5};
  frame.joints[1] = {{3.0, 2.0, 1.0}, {-1.0, -2.0, -3.0}, 0.0, 0.0};
  {
    ResultWriter writer(model, dir_);
    writer.write(frame);
  }
  const std::vector<std::string> lines = lines_of(dir_ / "joints.csv");
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "time,joint,Fx,Fy,Fz,Mx,My,Mz,q,qdot");
  const std::vector<Row> rows = data_rows(dir_ / "joints.csv");
  ASSERT_EQ(rows[0].size(), 10u);
  EXPECT_EQ(rows[0][1], "hinge");
  EXPECT_EQ(rows[1][1], "we,ld");  // quoted in the file, as node ids are
  EXPECT_TRUE(lines[2].starts_with("0.5,\"we,ld\",3,")) << lines[2];
  EXPECT_FIELDS_BITWISE(rows[0], 2, Eigen::Vector3d(1.5, -2.0, 1e-300));
  EXPECT_FIELDS_BITWISE(rows[0], 5, Eigen::Vector3d(0.25, 0.0, -7.0));
  EXPECT_EQ(rows[0][8], "0.3333333333333333");
  EXPECT_EQ(rows[0][9], "-4.5");
  // a model without joints has no joints.csv, not even an earlier run's
  const ResultWriter plain(small_model(), dir_);
  EXPECT_FALSE(fs::exists(dir_ / "joints.csv"));
}

TEST_F(ResultWriterTest, EnergyRowHasTotalKineticPlusStrainMinusExternalWork) {
  const Model model = small_model();
  Frame frame = frame_for(model, 0.0, 0);
  frame.energy = {0.1, 0.2, 0.3};
  Frame later = frame;
  later.time = 2.0;
  later.energy = {1.0 / 3.0, 2.5, -1e-300};
  {
    ResultWriter writer(model, dir_);
    writer.write(frame);
    writer.write(later);
  }
  const std::vector<Row> rows = data_rows(dir_ / "energy.csv");
  ASSERT_EQ(rows.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const Frame& f = i == 0 ? frame : later;
    ASSERT_EQ(rows[i].size(), 5u);
    const Eigen::Vector4d expected(f.energy.kinetic, f.energy.strain, f.energy.external_work,
                                   f.energy.kinetic + f.energy.strain - f.energy.external_work);
    EXPECT_EQ(bits(parse(rows[i][0])), bits(f.time));
    EXPECT_FIELDS_BITWISE(rows[i], 1, expected);
  }
}

TEST_F(ResultWriterTest, IdsWithCommaOrQuoteAreQuoted) {
  Model model = small_model();
  model.nodes[0].id = "a,b";
  model.nodes[1].id = "say \"hi\"";
  model.nodes[2].id = "bend/3";
  model.elements[0].id = "bend:2";
  model.elements[1].id = "x,\"y\"";
  const Frame frame = frame_for(model, 0.0, 0);
  {
    ResultWriter writer(model, dir_);
    writer.write(frame);
  }
  const std::vector<std::string> node_lines = lines_of(dir_ / "nodes.csv");
  ASSERT_EQ(node_lines.size(), 4u);
  EXPECT_TRUE(node_lines[1].starts_with("0,\"a,b\",")) << node_lines[1];
  EXPECT_TRUE(node_lines[2].starts_with("0,\"say \"\"hi\"\"\",")) << node_lines[2];
  EXPECT_TRUE(node_lines[3].starts_with("0,bend/3,")) << node_lines[3];
  const std::vector<std::string> element_lines = lines_of(dir_ / "elements.csv");
  ASSERT_EQ(element_lines.size(), 3u);
  EXPECT_TRUE(element_lines[1].starts_with("0,bend:2,")) << element_lines[1];
  EXPECT_TRUE(element_lines[2].starts_with("0,\"x,\"\"y\"\"\",")) << element_lines[2];
  const std::vector<Row> nodes = data_rows(dir_ / "nodes.csv");
  for (std::size_t n = 0; n < 3; ++n) {
    expect_node_row(nodes[n], 0.0, model.nodes[n].id, frame.nodes[n]);
  }
  const std::vector<Row> elements = data_rows(dir_ / "elements.csv");
  expect_element_row(elements[1], 0.0, "x,\"y\"", frame.elements[1]);
  // The reaction at node 0 carries the quoted id too.
  EXPECT_EQ(data_rows(dir_ / "reactions.csv").at(0).at(1), "a,b");
}

TEST_F(ResultWriterTest, RowsAreOnDiskAfterEachWrite) {
  const Model model = small_model();
  ResultWriter writer(model, dir_);
  writer.write(frame_for(model, 0.0, 0));
  // A second reader while the writer is alive sees every row: write() flushed.
  EXPECT_EQ(lines_of(dir_ / "nodes.csv").size(), 4u);
  EXPECT_EQ(lines_of(dir_ / "elements.csv").size(), 3u);
  EXPECT_EQ(lines_of(dir_ / "reactions.csv").size(), 2u);
  EXPECT_EQ(lines_of(dir_ / "energy.csv").size(), 2u);
  writer.write(frame_for(model, 0.5, 1));
  EXPECT_EQ(lines_of(dir_ / "nodes.csv").size(), 7u);
  EXPECT_EQ(lines_of(dir_ / "energy.csv").size(), 3u);
  EXPECT_EQ(slurp(dir_ / "energy.csv").back(), '\n');
}

TEST_F(ResultWriterTest, SecondRunIntoSameDirectoryStartsAfresh) {
  const Model model = small_model();
  {
    ResultWriter writer(model, dir_);
    writer.write(frame_for(model, 0.0, 0));
    writer.write_summary({});
  }
  ASSERT_TRUE(fs::exists(dir_ / "summary.json"));
  const ResultWriter writer(model, dir_);
  EXPECT_EQ(slurp(dir_ / "nodes.csv"), std::string(kNodesHeader) + "\n");
  EXPECT_FALSE(fs::exists(dir_ / "summary.json"));  // it described the earlier run
}

TEST_F(ResultWriterTest, MovedWriterKeepsWriting) {
  const Model model = small_model();
  ResultWriter first(model, dir_);
  ResultWriter writer = std::move(first);
  writer.write(frame_for(model, 0.0, 0));
  EXPECT_EQ(writer.dir(), dir_);
  EXPECT_EQ(data_rows(dir_ / "energy.csv").size(), 1u);
}

TEST_F(ResultWriterTest, SummaryJsonExactTextWithEscaping) {
  const Model model = small_model();
  ResultWriter writer(model, dir_);
  model::RunSummary summary;
  summary.ok = false;
  summary.message = "no convergence at \"t = 0.5\"\\step\n\tline2\x01\x1f caf\xc3\xa9 bad\xff";
  summary.analysis = "dynamic";
  summary.nodes = 3;
  summary.elements = 2;
  summary.dofs = 12;
  summary.statistics = {{"steps", 6.0},
                        {"rejected_steps", 0.0},
                        {"rhs_evaluations", 1234567.0},
                        {"mean\"step", 0.015625},
                        {"residual", std::numeric_limits<double>::quiet_NaN()}};
  summary.wall_seconds = 0.1;
  writer.write_summary(summary);
  const std::string expected =
      "{\n"
      "  \"status\": \"failed\",\n"
      "  \"message\": \"no convergence at \\\"t = 0.5\\\"\\\\step\\n\\tline2\\u0001\\u001f "
      "caf\xc3\xa9 bad\\ufffd\",\n"
      "  \"analysis\": \"dynamic\",\n"
      "  \"nodes\": 3,\n"
      "  \"elements\": 2,\n"
      "  \"dofs\": 12,\n"
      "  \"steps\": 6,\n"
      "  \"rejected_steps\": 0,\n"
      "  \"rhs_evaluations\": 1234567,\n"
      "  \"mean\\\"step\": 0.015625,\n"
      "  \"residual\": null,\n"
      "  \"wall_seconds\": 0.1\n"
      "}\n";
  EXPECT_EQ(slurp(dir_ / "summary.json"), expected);
  EXPECT_FALSE(fs::exists(dir_ / "summary.json.tmp"));
}

TEST_F(ResultWriterTest, SummaryIsRewrittenWhole) {
  const Model model = small_model();
  ResultWriter writer(model, dir_);
  model::RunSummary summary;
  summary.message = std::string(1000, 'x');
  summary.analysis = "static";
  summary.statistics = {{"steps", 10.0}, {"iterations", 42.0}};
  writer.write_summary(summary);
  summary.message = "done";
  summary.statistics = {{"steps", 10.0}};
  summary.wall_seconds = 2.0;
  writer.write_summary(summary);
  EXPECT_EQ(slurp(dir_ / "summary.json"),
            "{\n"
            "  \"status\": \"ok\",\n"
            "  \"message\": \"done\",\n"
            "  \"analysis\": \"static\",\n"
            "  \"nodes\": 0,\n"
            "  \"elements\": 0,\n"
            "  \"dofs\": 0,\n"
            "  \"steps\": 10,\n"
            "  \"wall_seconds\": 2\n"
            "}\n");
  EXPECT_FALSE(fs::exists(dir_ / "summary.json.tmp"));
}

TEST_F(ResultWriterTest, SummaryStatisticRepeatingAKeyIsRejected) {
  ResultWriter writer(small_model(), dir_);
  model::RunSummary summary;
  summary.statistics = {{"nodes", 1.0}};
  EXPECT_THROW(writer.write_summary(summary), std::invalid_argument);
  summary.statistics = {{"steps", 1.0}, {"steps", 2.0}};
  EXPECT_THROW(writer.write_summary(summary), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir_ / "summary.json"));
}

TEST_F(ResultWriterTest, DirectoryUnderARegularFileIsAnErrorNamingThePath) {
  fs::create_directories(dir_);
  std::ofstream(dir_ / "plain_file") << "x";
  const fs::path bad = dir_ / "plain_file" / "out";
  try {
    const ResultWriter writer(small_model(), bad);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(bad.string()), std::string::npos) << message;
    EXPECT_NE(message.find("Not a directory"), std::string::npos) << message;
  }
}

TEST_F(ResultWriterTest, FileThatCannotBeOpenedIsAnErrorNamingTheFile) {
  fs::create_directories(dir_ / "energy.csv");  // a directory where the file should go
  try {
    const ResultWriter writer(small_model(), dir_);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find((dir_ / "energy.csv").string()), std::string::npos) << message;
    EXPECT_NE(message.find("Is a directory"), std::string::npos) << message;
  }
}

TEST_F(ResultWriterTest, SelectionOutOfRangeIsRejected) {
  Model model = small_model();
  model.output.nodes = std::vector<int>{0, 3};
  EXPECT_THROW((ResultWriter{model, dir_}), std::invalid_argument);
  model.output.nodes.reset();
  model.output.elements = std::vector<int>{-1};
  EXPECT_THROW((ResultWriter{model, dir_}), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir_));
}

TEST_F(ResultWriterTest, FrameNotMatchingTheModelIsRejectedBeforeWriting) {
  const Model model = small_model();
  ResultWriter writer(model, dir_);
  Frame frame = frame_for(model, 0.0, 0);
  frame.nodes.pop_back();
  EXPECT_THROW(writer.write(frame), std::invalid_argument);
  frame = frame_for(model, 0.0, 0);
  frame.elements.clear();
  EXPECT_THROW(writer.write(frame), std::invalid_argument);
  frame = frame_for(model, 0.0, 0);
  frame.reactions[0].node = 3;
  EXPECT_THROW(writer.write(frame), std::invalid_argument);
  for (const char* name : {"nodes.csv", "elements.csv", "reactions.csv", "energy.csv"}) {
    EXPECT_EQ(lines_of(dir_ / name).size(), 1u) << name;
  }
}

}  // namespace
}  // namespace flexdyn::io
