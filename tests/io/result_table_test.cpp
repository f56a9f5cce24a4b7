#include "flexdyn/io/result_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "flexdyn/io/result_writer.hpp"
#include "io/writer_test_helpers.hpp"

namespace flexdyn::io {
namespace {

namespace fs = std::filesystem;
using model::Frame;
using testing::bits;

/// Doubles whose text form is easy to get wrong, subnormals and negative exponents among them.
const std::vector<double> kAwkward = testing::awkward_doubles(
    {2.2250738585072009e-308, -1.5e-310, 2.0 / 3.0 * 1e-7, -3.25e-5, 1e16, 0.0, -7.0});

/// The number columns of row `row`, in column order.
std::vector<double> numbers_of_row(const ResultTable& table, std::size_t row) {
  std::vector<double> values;
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    if (!table.is_text[c]) values.push_back(table.numbers[c].at(row));
  }
  return values;
}

/// `values` appended with the components of each of `vectors`.
template <class... Vectors>
std::vector<double> concatenated(std::vector<double> values, const Vectors&... vectors) {
  (values.insert(values.end(), vectors.data(), vectors.data() + vectors.size()), ...);
  return values;
}

void expect_bitwise(const std::vector<double>& actual, const std::vector<double>& expected,
                    const std::string& where) {
  ASSERT_EQ(actual.size(), expected.size()) << where;
  for (std::size_t i = 0; i < actual.size(); ++i) {
    EXPECT_EQ(bits(actual[i]), bits(expected[i]))
        << where << ", number " << i << ": " << actual[i] << " read, " << expected[i] << " written";
  }
}

class ResultTableTest : public testing::OutputDirectoryTest {
 protected:
  ResultTableTest() : OutputDirectoryTest("flexdyn_result_table_") {}

  /// A file of `text` in the test's directory.
  fs::path file_with(const std::string& text) const {
    fs::create_directories(dir_);
    const fs::path path = dir_ / "table.csv";
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  /// The message read_result_table throws for a file of `text` ("" if it reads it).
  std::string error_for(const std::string& text) const {
    const fs::path path = file_with(text);
    try {
      read_result_table(path);
    } catch (const std::runtime_error& error) {
      return error.what();
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return "";
  }

  std::string prefix(int line) const {
    return (dir_ / "table.csv").string() + ":" + std::to_string(line) + ": ";
  }
};

TEST_F(ResultTableTest, ReadsBackEveryFileOfTheResultWriterBitForBit) {
  // Ids that CSV must quote: a comma, double quotes, a line break.
  model::Model model = testing::two_element_model({"a,b", "say \"hi\"", "line\nbreak"});
  model::Joint hinge;
  hinge.id = "hinge,\"1\"";
  model.joints = {hinge};
  std::size_t counter = 0;
  const auto next = [&counter] { return kAwkward[counter++ % kAwkward.size()]; };
  const auto vec3 = [&next] { return Eigen::Vector3d(next(), next(), next()); };
  const auto quaternion = [&next] { return Eigen::Vector4d(next(), next(), next(), next()); };
  std::vector<Frame> frames;
  for (const double time : {0.0, 0.1, 1e-300}) {
    Frame frame = testing::filled_frame(model, time, vec3, quaternion);
    frame.reactions.push_back({2, vec3(), vec3()});
    frame.joints.push_back({vec3(), vec3(), next(), next()});
    frame.energy = {next(), next(), next()};
    frames.push_back(frame);
  }
  {
    ResultWriter writer(model, dir_);
    for (const Frame& frame : frames) writer.write(frame);
  }

  const ResultTable nodes = read_result_table(dir_ / "nodes.csv");
  EXPECT_EQ(nodes.columns,
            (std::vector<std::string>{"time", "node", "x", "y", "z", "ux", "uy", "uz", "vx", "vy",
                                      "vz", "q0", "q1", "q2", "q3", "wx", "wy", "wz"}));
  EXPECT_EQ(nodes.column("node"), 1);
  EXPECT_EQ(nodes.column("uz"), 7);
  EXPECT_EQ(nodes.column("absent"), -1);
  EXPECT_TRUE(nodes.is_text[1]);
  EXPECT_FALSE(nodes.is_text[0]);
  ASSERT_EQ(nodes.rows, 9u);
  const ResultTable elements = read_result_table(dir_ / "elements.csv");
  ASSERT_EQ(elements.rows, 6u);
  const ResultTable reactions = read_result_table(dir_ / "reactions.csv");
  ASSERT_EQ(reactions.rows, 3u);
  const ResultTable joints = read_result_table(dir_ / "joints.csv");
  ASSERT_EQ(joints.rows, 3u);
  const ResultTable energy = read_result_table(dir_ / "energy.csv");
  ASSERT_EQ(energy.rows, 3u);

  for (std::size_t f = 0; f < frames.size(); ++f) {
    const Frame& frame = frames[f];
    for (std::size_t n = 0; n < 3; ++n) {
      const std::size_t row = 3 * f + n;
      const model::NodeResult& r = frame.nodes[n];
      EXPECT_EQ(nodes.text[1][row], model.nodes[n].id);
      expect_bitwise(numbers_of_row(nodes, row),
                     concatenated({frame.time}, r.position, r.displacement, r.velocity, r.q,
                                  r.angular_velocity),
                     "nodes.csv row " + std::to_string(row));
    }
    for (std::size_t e = 0; e < 2; ++e) {
      const std::size_t row = 2 * f + e;
      const model::ElementResult& r = frame.elements[e];
      EXPECT_EQ(elements.text[1][row], model.elements[e].id);
      expect_bitwise(numbers_of_row(elements, row),
                     concatenated({frame.time}, r.gamma, r.kappa, r.force, r.moment),
                     "elements.csv row " + std::to_string(row));
    }
    EXPECT_EQ(reactions.text[1][f], "line\nbreak");
    expect_bitwise(numbers_of_row(reactions, f),
                   concatenated({frame.time}, frame.reactions[0].force, frame.reactions[0].moment),
                   "reactions.csv row " + std::to_string(f));
    const model::JointResult& j = frame.joints[0];
    EXPECT_EQ(joints.text[1][f], hinge.id);
    expect_bitwise(numbers_of_row(joints, f),
                   concatenated({frame.time}, j.force, j.moment, Eigen::Vector2d(j.q, j.q_dot)),
                   "joints.csv row " + std::to_string(f));
    const model::Energy& w = frame.energy;
    expect_bitwise(numbers_of_row(energy, f),
                   {frame.time, w.kinetic, w.strain, w.external_work, w.total()},
                   "energy.csv row " + std::to_string(f));
  }
}

TEST_F(ResultTableTest, NumbersParseToTheBitsOfTheirShortestText) {
  const ResultTable table = read_result_table(
      file_with("time,node,a,b,c,d,e,f,g\n"
                "0.1,n,1e-300,5e-324,-0,-2.5e-7,1.7976931348623157e+308,nan,-inf\n"));
  ASSERT_EQ(table.rows, 1u);
  const auto value = [&table](const char* column) {
    return table.numbers[static_cast<std::size_t>(table.column(column))][0];
  };
  EXPECT_EQ(bits(value("time")), bits(0.1));
  EXPECT_EQ(bits(value("a")), bits(1e-300));
  EXPECT_EQ(bits(value("b")), bits(std::numeric_limits<double>::denorm_min()));
  EXPECT_EQ(bits(value("c")), bits(-0.0));
  EXPECT_EQ(bits(value("d")), bits(-2.5e-7));
  EXPECT_EQ(bits(value("e")), bits(std::numeric_limits<double>::max()));
  EXPECT_TRUE(std::isnan(value("f")));
  EXPECT_EQ(value("g"), -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(table.numbers[1].empty());  // the id column holds text only
  EXPECT_EQ(table.text[1], std::vector<std::string>{"n"});
}

TEST_F(ResultTableTest, QuotedIdsKeepCommasQuotesAndLineBreaks) {
  const ResultTable table =
      read_result_table(file_with("time,element,N1\n"
                                  "0,\"a,b\",1\n"
                                  "0,\"say \"\"hi\"\"\",2\n"
                                  "0,\"two\nlines\",3\n"
                                  "0,\"\",4\n"
                                  "0,plain,5"));  // no line end after the last row
  ASSERT_EQ(table.rows, 5u);
  EXPECT_EQ(table.text[1],
            (std::vector<std::string>{"a,b", "say \"hi\"", "two\nlines", "", "plain"}));
  EXPECT_EQ(table.numbers[2], (std::vector<double>{1, 2, 3, 4, 5}));
}

TEST_F(ResultTableTest, HeaderOnlyIsATableWithoutRows) {
  const ResultTable table = read_result_table(file_with("time,node,Fx\r\n"));
  EXPECT_EQ(table.columns, (std::vector<std::string>{"time", "node", "Fx"}));
  EXPECT_EQ(table.rows, 0u);
  EXPECT_EQ(table.numbers.size(), 3u);
}

TEST_F(ResultTableTest, WrongFieldCountNamesTheLine) {
  EXPECT_EQ(error_for("time,node,x\n0,a,1\n0,b\n"),
            prefix(3) + "2 fields; expected 3, one per column of the header");
  // a line break inside a quoted id counts: the bad row starts on line 4
  EXPECT_EQ(error_for("time,node,x\n0,\"a\nb\",1\n0,b,1,2\n"),
            prefix(4) + "4 fields; expected 3, one per column of the header");
  EXPECT_EQ(error_for("time,node,x\n0,a,1\n\n"),
            prefix(3) + "1 field; expected 3, one per column of the header");
}

TEST_F(ResultTableTest, BadNumberNamesTheLineAndColumn) {
  EXPECT_EQ(error_for("time,node,x\n0,a,1\n0,b,1.5x\n"),
            prefix(3) +
                "'1.5x' in column 'x' is not a number; expected a decimal number such as "
                "-1.5e-3, or nan, inf, -inf");
  EXPECT_EQ(error_for("time,node,x\n,a,1\n"),
            prefix(2) +
                "'' in column 'time' is not a number; expected a decimal number such as "
                "-1.5e-3, or nan, inf, -inf");
  EXPECT_EQ(error_for("time,node,x\n0,a,1e999\n"),
            prefix(2) +
                "'1e999' in column 'x' is out of the range of a double; expected a magnitude "
                "between 5e-324 and 1.7976931348623157e308");
}

TEST_F(ResultTableTest, BadQuotingAndHeadersNameTheLine) {
  EXPECT_EQ(error_for("time,node\n0,\"a\"b\n"),
            prefix(2) +
                "text after a quoted field's closing '\"'; expected ',' or the end of "
                "the line");
  EXPECT_EQ(error_for("time,node\n0,a\"b\n"),
            prefix(2) + "a '\"' inside an unquoted field; expected the whole field quoted");
  EXPECT_EQ(error_for("time,node\n0,\"a\n"),
            prefix(2) + "a quoted field without its closing '\"'; expected '\"'");
  EXPECT_EQ(error_for(""), prefix(1) + "an empty file; expected a header row of column names");
  EXPECT_EQ(error_for("time,,x\n"),
            prefix(1) + "column 2 of the header has no name; expected a column name");
  EXPECT_EQ(error_for("time,x,x\n"),
            prefix(1) + "column 'x' appears twice in the header; expected each column once");
}

TEST_F(ResultTableTest, MissingFileNamesThePath) {
  try {
    read_result_table(dir_ / "absent.csv");
    FAIL() << "no error";
  } catch (const std::runtime_error& error) {
    EXPECT_EQ(std::string(error.what()), "cannot open for reading '" +
                                             (dir_ / "absent.csv").string() +
                                             "': No such file or directory");
  }
}

}  // namespace
}  // namespace flexdyn::io
