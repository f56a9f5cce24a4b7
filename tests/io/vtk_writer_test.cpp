#include "flexdyn/io/vtk_writer.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/writer_test_helpers.hpp"
#include "support/joint_builders.hpp"

// The writer's files are read back here with a small strict XML parser and base64 decoder of the
// test's own (no shared code with the writer), and every value is compared bit for bit with the
// frame that was written.

namespace flexdyn::io {
namespace {

namespace fs = std::filesystem;
using model::Frame;
using model::Model;
using testing::bits;
using testing::slurp;

/// "frame_000042.vtu"
std::string frame_name(unsigned k) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06u.vtu", k);
  return name;
}

// ---------------------------------------------------------------------------------------------
// A strict parser for the XML subset the writer may use: one <?xml ...?> declaration, elements
// with double-quoted attributes, character data without entities or CDATA, whitespace between
// elements. Anything else (an entity, a mismatched end tag, a repeated attribute, trailing
// content) throws.

struct XmlElement {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attributes;
  std::vector<XmlElement> children;
  std::string text;  // character data directly inside, whitespace included

  std::optional<std::string> attribute(const std::string& key) const {
    for (const auto& [k, v] : attributes) {
      if (k == key) return v;
    }
    return std::nullopt;
  }
  std::string at(const std::string& key) const {
    const auto value = attribute(key);
    if (!value) throw std::runtime_error("<" + name + "> has no attribute " + key);
    return *value;
  }
  std::vector<const XmlElement*> all(const std::string& child_name) const {
    std::vector<const XmlElement*> found;
    for (const XmlElement& c : children) {
      if (c.name == child_name) found.push_back(&c);
    }
    return found;
  }
  const XmlElement& one(const std::string& child_name) const {
    const auto found = all(child_name);
    if (found.size() != 1) {
      throw std::runtime_error("<" + name + "> has " + std::to_string(found.size()) + " <" +
                               child_name + "> children, expected one");
    }
    return *found.front();
  }
};

class XmlParser {
 public:
  explicit XmlParser(std::string text) : s_(std::move(text)) {}

  XmlElement document() {
    expect("<?xml version=\"1.0\"?>");
    skip_space();
    XmlElement root = element();
    skip_space();
    if (i_ != s_.size()) fail("content after the root element");
    return root;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("XML: " + what + " at byte " + std::to_string(i_));
  }
  void expect(const std::string& literal) {
    if (s_.compare(i_, literal.size(), literal) != 0) fail("expected '" + literal + "'");
    i_ += literal.size();
  }
  void skip_space() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n')) ++i_;
  }
  std::string name() {
    const std::size_t start = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_')) {
      ++i_;
    }
    if (i_ == start) fail("expected a name");
    return s_.substr(start, i_ - start);
  }
  XmlElement element() {
    expect("<");
    XmlElement e;
    e.name = name();
    std::set<std::string> seen;
    while (true) {
      const std::size_t before = i_;
      skip_space();
      if (s_.compare(i_, 2, "/>") == 0) {
        i_ += 2;
        return e;
      }
      if (s_.compare(i_, 1, ">") == 0) {
        ++i_;
        break;
      }
      if (i_ == before) fail("expected a space before an attribute");
      std::string key = name();
      if (!seen.insert(key).second) fail("repeated attribute " + key);
      expect("=\"");
      const std::size_t end = s_.find('"', i_);
      if (end == std::string::npos) fail("unterminated attribute");
      std::string value = s_.substr(i_, end - i_);
      if (value.find_first_of("<&") != std::string::npos) fail("'<' or '&' in an attribute");
      i_ = end + 1;
      e.attributes.emplace_back(std::move(key), std::move(value));
    }
    while (true) {
      const std::size_t lt = s_.find('<', i_);
      if (lt == std::string::npos) fail("unterminated element " + e.name);
      const std::string chunk = s_.substr(i_, lt - i_);
      if (chunk.find_first_of("&>") != std::string::npos) fail("'&' or '>' in character data");
      e.text += chunk;
      i_ = lt;
      if (s_.compare(i_, 2, "</") == 0) {
        i_ += 2;
        if (name() != e.name) fail("end tag does not match <" + e.name + ">");
        expect(">");
        return e;
      }
      e.children.push_back(element());
    }
  }

  std::string s_;
  std::size_t i_ = 0;
};

XmlElement parse_file(const fs::path& path) {
  return XmlParser(slurp(path)).document();
}

// ---------------------------------------------------------------------------------------------
// Strict base64 (RFC 4648): length a multiple of 4, only the alphabet, '=' only as the last one
// or two characters, zero pad bits.

std::vector<std::uint8_t> base64_decode(const std::string& text) {
  if (text.size() % 4 != 0) throw std::runtime_error("base64 length not a multiple of 4");
  const auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i < text.size(); i += 4) {
    const bool last = i + 4 == text.size();
    int pad = 0;
    if (last && text[i + 3] == '=') pad = text[i + 2] == '=' ? 2 : 1;
    std::uint32_t w = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = text[i + static_cast<std::size_t>(k)];
      int v = 0;
      if (k >= 4 - pad) {
        if (c != '=') throw std::runtime_error("bad base64 padding");
      } else {
        v = value(c);
        if (v < 0) throw std::runtime_error(std::string("bad base64 character '") + c + "'");
      }
      w = (w << 6) | static_cast<std::uint32_t>(v);
    }
    if ((pad == 1 && (w & 0xFF) != 0) || (pad == 2 && (w & 0xFFFF) != 0)) {
      throw std::runtime_error("non-zero base64 pad bits");
    }
    out.push_back(static_cast<std::uint8_t>(w >> 16));
    if (pad < 2) out.push_back(static_cast<std::uint8_t>(w >> 8));
    if (pad < 1) out.push_back(static_cast<std::uint8_t>(w));
  }
  return out;
}

std::uint64_t little_endian(const std::vector<std::uint8_t>& bytes, std::size_t at, int width) {
  std::uint64_t v = 0;
  for (int k = width - 1; k >= 0; --k) v = (v << 8) | bytes[at + static_cast<std::size_t>(k)];
  return v;
}

/// One decoded DataArray: its attributes checked, the header's byte count matched with the data.
struct DataArray {
  std::string type;
  std::string name;
  int components = 1;
  std::size_t tuples = 0;
  std::vector<std::string> component_names;
  std::vector<std::uint8_t> values;  // the bytes after the header

  std::size_t word() const {
    if (type == "Float64" || type == "Int64") return 8;
    if (type == "Int32") return 4;
    if (type == "UInt8" || type == "String") return 1;
    throw std::runtime_error("unexpected type " + type);
  }
  std::vector<double> f64() const {
    EXPECT_EQ(type, "Float64") << name;
    std::vector<double> v;
    for (std::size_t i = 0; i < values.size(); i += 8) {
      v.push_back(std::bit_cast<double>(little_endian(values, i, 8)));
    }
    return v;
  }
  std::vector<std::int64_t> ints() const {
    EXPECT_TRUE(type == "Int64" || type == "Int32" || type == "UInt8") << name;
    std::vector<std::int64_t> v;
    const std::size_t w = word();
    for (std::size_t i = 0; i < values.size(); i += w) {
      const std::uint64_t u = little_endian(values, i, static_cast<int>(w));
      if (type == "Int32") {
        v.push_back(static_cast<std::int32_t>(static_cast<std::uint32_t>(u)));
      } else {
        v.push_back(static_cast<std::int64_t>(u));
      }
    }
    return v;
  }
  std::vector<std::string> strings() const {
    EXPECT_EQ(type, "String") << name;
    std::vector<std::string> v;
    std::string current;
    for (const std::uint8_t b : values) {
      if (b == 0) {
        v.push_back(current);
        current.clear();
      } else {
        current += static_cast<char>(b);
      }
    }
    EXPECT_TRUE(current.empty()) << name << ": last string not NUL-terminated";
    return v;
  }
};

DataArray decode(const XmlElement& e) {
  EXPECT_EQ(e.name, "DataArray");
  EXPECT_TRUE(e.children.empty());
  DataArray a;
  a.type = e.at("type");
  a.name = e.at("Name");
  EXPECT_EQ(e.at("format"), "binary") << a.name;
  a.components = e.attribute("NumberOfComponents") ? std::stoi(e.at("NumberOfComponents")) : 1;
  a.tuples = std::stoul(e.at("NumberOfTuples"));
  for (int c = 0; c < a.components; ++c) {
    if (const auto n = e.attribute("ComponentName" + std::to_string(c))) {
      a.component_names.push_back(*n);
    }
  }
  const std::vector<std::uint8_t> bytes = base64_decode(e.text);  // no whitespace allowed
  EXPECT_GE(bytes.size(), 8u) << a.name;
  const std::uint64_t count = little_endian(bytes, 0, 8);
  EXPECT_EQ(count, bytes.size() - 8) << a.name << ": header byte count";
  a.values.assign(bytes.begin() + 8, bytes.end());
  if (a.type != "String") {
    EXPECT_EQ(a.values.size(), a.word() * static_cast<std::size_t>(a.components) * a.tuples)
        << a.name;
  }
  return a;
}

/// Arrays of a <PointData>, <CellData>, ... element by name, in file order.
std::vector<DataArray> arrays_of(const XmlElement& e) {
  std::vector<DataArray> out;
  for (const XmlElement& c : e.children) out.push_back(decode(c));
  return out;
}

const DataArray& named(const std::vector<DataArray>& arrays, const std::string& name) {
  for (const DataArray& a : arrays) {
    if (a.name == name) return a;
  }
  throw std::runtime_error("no array " + name);
}

std::vector<std::string> names_of(const std::vector<DataArray>& arrays) {
  std::vector<std::string> names;
  for (const DataArray& a : arrays) names.push_back(a.name);
  return names;
}

/// Expects `values` (tuples x n, row major) to hold `get(k)` bit for bit for every tuple k.
template <typename Get>
void expect_bitwise(const DataArray& a, std::size_t tuples, int n, Get get) {
  ASSERT_EQ(a.components, n) << a.name;
  ASSERT_EQ(a.tuples, tuples) << a.name;
  const std::vector<double> v = a.f64();
  ASSERT_EQ(v.size(), tuples * static_cast<std::size_t>(n)) << a.name;
  for (std::size_t k = 0; k < tuples; ++k) {
    const auto expected = get(k);
    for (int c = 0; c < n; ++c) {
      EXPECT_EQ(bits(v[k * static_cast<std::size_t>(n) + static_cast<std::size_t>(c)]),
                bits(expected[c]))
          << a.name << " tuple " << k << " component " << c;
    }
  }
}

// ---------------------------------------------------------------------------------------------

/// Doubles that are easy to mangle: not representable in decimal, extreme, subnormal, -0, NaN.
const std::vector<double> kAwkward = testing::awkward_doubles(
    {-7.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 0.0});

class VtkWriterTest : public testing::OutputDirectoryTest {
 protected:
  VtkWriterTest() : OutputDirectoryTest("flexdyn_vtk_writer_") {}

  /// A member of two elements (nodes 0-1-2), a rigid body on its own (node 3, in no element),
  /// ids with characters that XML would need escaped (they live in binary arrays only).
  static Model small_model() {
    return testing::two_element_model({"1", "m/1", "tip <&\"'>", "body"});
  }

  /// Awkward values everywhere but in q, which is a random rotation (not normalized exactly,
  /// and with either sign) so that b1 b2 b3 can be checked.
  static Frame frame_for(const Model& model, double time, unsigned seed) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    std::size_t counter = seed;
    const auto next = [&] {
      const double v = kAwkward[counter % kAwkward.size()];
      ++counter;
      return counter % 3 == 0 ? v : v * (1.0 + uniform(random));
    };
    const auto vec3 = [&] { return Eigen::Vector3d(next(), next(), next()); };
    const auto quaternion = [&] {
      return Eigen::Vector4d(uniform(random), uniform(random), uniform(random), uniform(random));
    };
    Frame frame = testing::filled_frame(model, time, vec3, quaternion);
    frame.energy.kinetic = next();
    return frame;
  }

  /// Every check of one .vtu against the frame and model it was written from.
  static void expect_vtu_matches(const fs::path& path, const Model& model, const Frame& frame) {
    SCOPED_TRACE(path.string());
    const XmlElement root = parse_file(path);
    EXPECT_EQ(root.name, "VTKFile");
    EXPECT_EQ(root.at("type"), "UnstructuredGrid");
    EXPECT_EQ(root.at("version"), "1.0");
    EXPECT_EQ(root.at("byte_order"), "LittleEndian");
    EXPECT_EQ(root.at("header_type"), "UInt64");
    ASSERT_EQ(root.children.size(), 1u);
    const XmlElement& grid = root.one("UnstructuredGrid");

    const std::vector<DataArray> field = arrays_of(grid.one("FieldData"));
    ASSERT_EQ(field.size(), 1u);
    ASSERT_EQ(field[0].name, "TimeValue");
    ASSERT_EQ(field[0].tuples, 1u);
    EXPECT_EQ(bits(field[0].f64().at(0)), bits(frame.time));

    const XmlElement& piece = grid.one("Piece");
    const std::size_t nodes = model.nodes.size();
    const std::size_t elements = model.elements.size();
    std::vector<std::int64_t> lone;
    for (std::size_t n = 0; n < nodes; ++n) {
      bool used = false;
      for (const auto& e : model.elements) {
        used = used || e.node_i == static_cast<int>(n) || e.node_j == static_cast<int>(n);
      }
      if (!used) lone.push_back(static_cast<std::int64_t>(n));
    }
    const std::size_t cells = elements + lone.size();
    EXPECT_EQ(piece.at("NumberOfPoints"), std::to_string(nodes));
    EXPECT_EQ(piece.at("NumberOfCells"), std::to_string(cells));
    ASSERT_EQ(piece.children.size(), 4u);
    EXPECT_EQ(piece.children[0].name, "PointData");
    EXPECT_EQ(piece.children[1].name, "CellData");

    // points and cells
    const std::vector<DataArray> points = arrays_of(piece.one("Points"));
    ASSERT_EQ(points.size(), 1u);
    expect_bitwise(points[0], nodes, 3, [&](std::size_t n) { return frame.nodes[n].position; });
    const std::vector<DataArray> cell_arrays = arrays_of(piece.one("Cells"));
    EXPECT_EQ(names_of(cell_arrays),
              (std::vector<std::string>{"connectivity", "offsets", "types"}));
    std::vector<std::int64_t> connectivity, offsets, types;
    for (const auto& e : model.elements) {
      connectivity.push_back(e.node_i);
      connectivity.push_back(e.node_j);
      offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
      types.push_back(3);  // VTK_LINE
    }
    for (const std::int64_t n : lone) {
      connectivity.push_back(n);
      offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
      types.push_back(1);  // VTK_VERTEX
    }
    EXPECT_EQ(named(cell_arrays, "connectivity").type, "Int64");
    EXPECT_EQ(named(cell_arrays, "connectivity").ints(), connectivity);
    EXPECT_EQ(named(cell_arrays, "offsets").type, "Int64");
    EXPECT_EQ(named(cell_arrays, "offsets").ints(), offsets);
    EXPECT_EQ(named(cell_arrays, "types").type, "UInt8");
    EXPECT_EQ(named(cell_arrays, "types").ints(), types);

    // point data
    const std::vector<DataArray> point_data = arrays_of(piece.one("PointData"));
    EXPECT_EQ(names_of(point_data),
              (std::vector<std::string>{"node_id", "node_index", "displacement", "velocity",
                                        "angular_velocity", "rotation", "b1", "b2", "b3"}));
    std::vector<std::string> ids;
    std::vector<std::int64_t> indices;
    for (std::size_t n = 0; n < nodes; ++n) {
      ids.push_back(model.nodes[n].id);
      indices.push_back(static_cast<std::int64_t>(n));
    }
    EXPECT_EQ(named(point_data, "node_id").tuples, nodes);
    EXPECT_EQ(named(point_data, "node_id").strings(), ids);
    EXPECT_EQ(named(point_data, "node_index").type, "Int32");
    EXPECT_EQ(named(point_data, "node_index").ints(), indices);
    const auto& r = frame.nodes;
    expect_bitwise(named(point_data, "displacement"), nodes, 3,
                   [&](std::size_t n) { return r[n].displacement; });
    expect_bitwise(named(point_data, "velocity"), nodes, 3,
                   [&](std::size_t n) { return r[n].velocity; });
    expect_bitwise(named(point_data, "angular_velocity"), nodes, 3,
                   [&](std::size_t n) { return r[n].angular_velocity; });
    expect_bitwise(named(point_data, "rotation"), nodes, 4, [&](std::size_t n) { return r[n].q; });
    EXPECT_EQ(named(point_data, "displacement").component_names,
              (std::vector<std::string>{"ux", "uy", "uz"}));
    EXPECT_EQ(named(point_data, "rotation").component_names,
              (std::vector<std::string>{"q0", "q1", "q2", "q3"}));
    // b1 b2 b3: columns of the rotation matrix of q (Eigen's quaternion as the reference)
    constexpr double kAxesTolerance = 8 * std::numeric_limits<double>::epsilon();  // O(1) entries
    for (int k = 0; k < 3; ++k) {
      const DataArray& b = named(point_data, "b" + std::to_string(k + 1));
      ASSERT_EQ(b.components, 3);
      const std::vector<double> v = b.f64();
      for (std::size_t n = 0; n < nodes; ++n) {
        const Eigen::Vector4d& q = r[n].q;
        const Eigen::Matrix3d R =
            Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
        for (int c = 0; c < 3; ++c) {
          EXPECT_NEAR(v[3 * n + static_cast<std::size_t>(c)], R(c, k), kAxesTolerance)
              << b.name << " node " << n;
        }
      }
    }

    // cell data
    const std::vector<DataArray> cell_data = arrays_of(piece.one("CellData"));
    std::vector<std::string> element_ids;
    std::vector<std::int64_t> element_indices;
    for (std::size_t k = 0; k < cells; ++k) {
      element_ids.push_back(k < elements ? model.elements[k].id : "");
      element_indices.push_back(k < elements ? static_cast<std::int64_t>(k) : -1);
    }
    EXPECT_EQ(named(cell_data, "element_id").strings(), element_ids);
    EXPECT_EQ(named(cell_data, "element_index").ints(), element_indices);
    if (frame.elements.empty()) {
      EXPECT_EQ(names_of(cell_data), (std::vector<std::string>{"element_id", "element_index"}));
      return;
    }
    EXPECT_EQ(names_of(cell_data), (std::vector<std::string>{"element_id", "element_index", "gamma",
                                                             "kappa", "N", "M"}));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const auto cell_value = [&](std::size_t k, Eigen::Vector3d model::ElementResult::*member) {
      return k < elements ? frame.elements[k].*member : Eigen::Vector3d(nan, nan, nan);
    };
    using R = model::ElementResult;
    expect_bitwise(named(cell_data, "gamma"), cells, 3,
                   [&](std::size_t k) { return cell_value(k, &R::gamma); });
    expect_bitwise(named(cell_data, "kappa"), cells, 3,
                   [&](std::size_t k) { return cell_value(k, &R::kappa); });
    expect_bitwise(named(cell_data, "N"), cells, 3,
                   [&](std::size_t k) { return cell_value(k, &R::force); });
    expect_bitwise(named(cell_data, "M"), cells, 3,
                   [&](std::size_t k) { return cell_value(k, &R::moment); });
    EXPECT_EQ(named(cell_data, "M").component_names, (std::vector<std::string>{"M1", "M2", "M3"}));
  }

  /// (timestep, file) of every DataSet of results.pvd, checking the collection's structure.
  std::vector<std::pair<double, std::string>> collection() const {
    const XmlElement root = parse_file(dir_ / "results.pvd");
    EXPECT_EQ(root.name, "VTKFile");
    EXPECT_EQ(root.at("type"), "Collection");
    std::vector<std::pair<double, std::string>> entries;
    for (const XmlElement* d : root.one("Collection").all("DataSet")) {
      EXPECT_EQ(d->at("part"), "0");
      const std::string t = d->at("timestep");
      std::size_t used = 0;
      const double time = std::stod(t, &used);
      EXPECT_EQ(used, t.size()) << t;
      entries.emplace_back(time, d->at("file"));
    }
    EXPECT_EQ(root.one("Collection").children.size(), entries.size());
    return entries;
  }

  /// Names in dir/vtk.
  std::set<std::string> vtk_files() const {
    std::set<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_ / "vtk")) {
      names.insert(entry.path().filename().string());
    }
    return names;
  }
};

TEST_F(VtkWriterTest, TwoFramesReadBackBitForBit) {
  const Model model = small_model();
  const Frame first = frame_for(model, 0.0, 1);
  const Frame second = frame_for(model, 0.1, 7);  // 0.1: a time whose text must round-trip
  {
    VtkWriter writer(model, dir_);
    EXPECT_EQ(writer.frame_count(), 0u);
    EXPECT_TRUE(collection().empty());
    writer.write(first);
    writer.write(second);
    EXPECT_EQ(writer.frame_count(), 2u);
    EXPECT_EQ(writer.dir(), dir_);
  }
  EXPECT_EQ(vtk_files(), (std::set<std::string>{"frame_000000.vtu", "frame_000001.vtu"}));
  expect_vtu_matches(dir_ / "vtk" / "frame_000000.vtu", model, first);
  expect_vtu_matches(dir_ / "vtk" / "frame_000001.vtu", model, second);

  const auto entries = collection();
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(bits(entries[0].first), bits(0.0));
  EXPECT_EQ(entries[0].second, "vtk/frame_000000.vtu");
  EXPECT_EQ(bits(entries[1].first), bits(0.1));
  EXPECT_EQ(entries[1].second, "vtk/frame_000001.vtu");
  for (const auto& [time, file] : entries) EXPECT_TRUE(fs::is_regular_file(dir_ / file)) << file;
  EXPECT_FALSE(fs::exists(dir_ / "results.pvd.tmp"));
}

TEST_F(VtkWriterTest, CollectionIsCompleteAfterEveryFrame) {
  const Model model = small_model();
  VtkWriter writer(model, dir_);
  const std::vector<double> times = {0.0, 1e-3, 0.25, 1.0 / 3.0, 2.5e6};
  for (std::size_t k = 0; k < times.size(); ++k) {
    writer.write(frame_for(model, times[k], static_cast<unsigned>(k)));
    const auto entries = collection();
    ASSERT_EQ(entries.size(), k + 1);
    for (std::size_t j = 0; j <= k; ++j) {
      EXPECT_EQ(bits(entries[j].first), bits(times[j]));
      EXPECT_TRUE(fs::is_regular_file(dir_ / entries[j].second));
    }
  }
}

TEST_F(VtkWriterTest, LongRunIndexIsCompleteAfterFlushAndDestruction) {
  // Beyond 256 frames the index is rewritten at most twice a second; flush() and the
  // destructor complete it.
  const Model model = small_model();
  const Frame frame = frame_for(model, 0.0, 1);
  constexpr std::size_t kFrames = 259;
  {
    VtkWriter writer(model, dir_);
    for (std::size_t k = 0; k < kFrames; ++k) {
      Frame f = frame;
      f.time = static_cast<double>(k);
      writer.write(f);
      if (k < 256) {
        ASSERT_EQ(collection().size(), k + 1) << "rewritten after every frame";
      }
    }
    EXPECT_GE(collection().size(), 256u);
    writer.flush();
    EXPECT_EQ(collection().size(), kFrames);
    for (std::size_t k = kFrames; k < kFrames + 3; ++k) {
      Frame f = frame;
      f.time = static_cast<double>(k);
      writer.write(f);
    }
  }
  const auto entries = collection();
  ASSERT_EQ(entries.size(), kFrames + 3);
  for (std::size_t k = 0; k < entries.size(); ++k) {
    EXPECT_EQ(entries[k].first, static_cast<double>(k));
    EXPECT_EQ(entries[k].second, "vtk/" + frame_name(static_cast<unsigned>(k)));
  }
  expect_vtu_matches(dir_ / entries.back().second, model, [&] {
    Frame f = frame;
    f.time = static_cast<double>(kFrames + 2);
    return f;
  }());
}

TEST_F(VtkWriterTest, FrameWithoutElementResultsHasIdsOnlyInCellData) {
  const Model model = small_model();
  Frame frame = frame_for(model, 0.5, 3);
  frame.elements.clear();  // output `elements: none`
  VtkWriter writer(model, dir_);
  writer.write(frame);
  expect_vtu_matches(dir_ / "vtk" / "frame_000000.vtu", model, frame);
}

TEST_F(VtkWriterTest, RigidBodyWithoutElementsIsOneVertexCell) {
  Model model;
  model::Node body;
  body.id = "hub";
  model.nodes.push_back(body);
  const Frame frame = frame_for(model, 2.0, 11);
  VtkWriter writer(model, dir_);
  writer.write(frame);
  expect_vtu_matches(dir_ / "vtk" / "frame_000000.vtu", model, frame);
}

TEST_F(VtkWriterTest, JointsAreVertexCellsWithTheirResults) {
  Model model = small_model();
  model.joints = {
      // the pivot, from the ground, is drawn at its second node
      flexdyn::testing::make_joint("hinge", model::JointType::kRevolute, 2, 3, {0, 0, 0}),
      flexdyn::testing::make_joint("pivot", model::JointType::kSpherical, model::kGround, 0,
                                   {0, 0, 0})};
  Frame frame = frame_for(model, 1.5, 5);
  frame.joints.resize(2);
  frame.joints[0].force = {1.5, -2.25, 3.0};
  frame.joints[0].moment = {0.125, 0.0, -7.5};
  frame.joints[0].q = 0.75;
  frame.joints[0].q_dot = -1.25;
  frame.joints[1].force = {-4.0, 5.5, 0.5};
  VtkWriter writer(model, dir_);
  writer.write(frame);
  const XmlElement root = parse_file(dir_ / "vtk" / "frame_000000.vtu");
  const XmlElement& piece = root.one("UnstructuredGrid").one("Piece");
  // two lines, the lone body's vertex, then one vertex per joint
  EXPECT_EQ(piece.at("NumberOfCells"), "5");
  const std::vector<DataArray> cells = arrays_of(piece.one("Cells"));
  EXPECT_EQ(named(cells, "types").ints(), (std::vector<std::int64_t>{3, 3, 1, 1, 1}));
  EXPECT_EQ(named(cells, "connectivity").ints(), (std::vector<std::int64_t>{0, 1, 1, 2, 3, 2, 0}));
  const std::vector<DataArray> data = arrays_of(piece.one("CellData"));
  EXPECT_EQ(named(data, "joint_id").strings(),
            (std::vector<std::string>{"", "", "", "hinge", "pivot"}));
  EXPECT_EQ(named(data, "joint_type").ints(), (std::vector<std::int64_t>{-1, -1, -1, 3, 1}));
  const std::vector<double> force = named(data, "joint_force").f64();
  ASSERT_EQ(force.size(), 15u);
  for (int k = 0; k < 9; ++k) EXPECT_TRUE(std::isnan(force[k])) << k;
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(bits(force[9 + c]), bits(frame.joints[0].force[c]));
    EXPECT_EQ(bits(force[12 + c]), bits(frame.joints[1].force[c]));
  }
  const std::vector<double> moment = named(data, "joint_moment").f64();
  EXPECT_EQ(bits(moment[11]), bits(-7.5));
  const std::vector<double> q = named(data, "joint_q").f64();
  ASSERT_EQ(q.size(), 10u);
  EXPECT_EQ(q[6], 0.75);
  EXPECT_EQ(q[7], -1.25);
  EXPECT_EQ(q[8], 0.0);  // spherical: no coordinate
  // the element arrays know no section on joint cells
  EXPECT_TRUE(std::isnan(named(data, "gamma").f64().at(3 * 3)));
}

TEST_F(VtkWriterTest, LargerModelReadsBack) {
  // Enough values that every base64 tail case (0, 1, 2 bytes left) and long lines occur.
  Model model;
  for (int n = 0; n < 101; ++n) {
    model::Node node;
    node.id = "b/" + std::to_string(n);
    model.nodes.push_back(node);
  }
  for (int e = 0; e < 100; ++e) {
    model::Element element;
    element.id = "b:" + std::to_string(e + 1);
    element.node_i = e;
    element.node_j = e + 1;
    model.elements.push_back(element);
  }
  VtkWriter writer(model, dir_);
  for (unsigned k = 0; k < 3; ++k) {
    const Frame frame = frame_for(model, 0.01 * k, k);
    writer.write(frame);
    expect_vtu_matches(dir_ / "vtk" / frame_name(k), model, frame);
  }
}

TEST_F(VtkWriterTest, NewWriterRemovesStaleFramesOnly) {
  const Model model = small_model();
  {
    VtkWriter writer(model, dir_);
    for (unsigned k = 0; k < 3; ++k) writer.write(frame_for(model, k, k));
  }
  std::ofstream(dir_ / "vtk" / "notes.txt") << "keep\n";
  std::ofstream(dir_ / "vtk" / "frame_x.vtu") << "keep\n";
  std::ofstream(dir_ / "vtk" / "frame_000007.vtu.tmp") << "stale\n";
  VtkWriter writer(model, dir_);
  EXPECT_TRUE(collection().empty());
  EXPECT_EQ(vtk_files(), (std::set<std::string>{"notes.txt", "frame_x.vtu"}));
  writer.write(frame_for(model, 0.0, 4));
  EXPECT_EQ(collection().size(), 1u);
  EXPECT_EQ(vtk_files(), (std::set<std::string>{"notes.txt", "frame_x.vtu", "frame_000000.vtu"}));
}

TEST_F(VtkWriterTest, MismatchedFrameIsRejectedBeforeWriting) {
  const Model model = small_model();
  VtkWriter writer(model, dir_);
  writer.write(frame_for(model, 0.0, 1));

  Frame too_few_nodes = frame_for(model, 1.0, 2);
  too_few_nodes.nodes.pop_back();
  EXPECT_THROW(writer.write(too_few_nodes), std::invalid_argument);
  Frame no_nodes = frame_for(model, 1.0, 2);
  no_nodes.nodes.clear();
  EXPECT_THROW(writer.write(no_nodes), std::invalid_argument);
  Frame extra_element = frame_for(model, 1.0, 2);
  extra_element.elements.emplace_back();
  EXPECT_THROW(writer.write(extra_element), std::invalid_argument);
  for (const double t :
       {std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(writer.write(frame_for(model, t, 2)), std::invalid_argument);
  }
  try {
    writer.write(too_few_nodes);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("3 node results, the model has 4 nodes"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(writer.frame_count(), 1u);
  EXPECT_EQ(collection().size(), 1u);
  EXPECT_EQ(vtk_files(), (std::set<std::string>{"frame_000000.vtu"}));
}

TEST_F(VtkWriterTest, BadModelOrDirectoryThrows) {
  Model model = small_model();
  model.elements[1].node_j = 4;
  try {
    VtkWriter writer(model, dir_);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("element 'm:2' names node index 4"), std::string::npos)
        << e.what();
  }

  fs::create_directories(dir_);
  std::ofstream(dir_ / "plain_file") << "x";
  try {
    VtkWriter writer(small_model(), dir_ / "plain_file");
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("plain_file"), std::string::npos) << e.what();
  }
}

TEST_F(VtkWriterTest, MovedWriterKeepsWriting) {
  const Model model = small_model();
  VtkWriter first(model, dir_);
  first.write(frame_for(model, 0.0, 1));
  VtkWriter second = std::move(first);
  second.write(frame_for(model, 1.0, 2));
  EXPECT_EQ(second.frame_count(), 2u);
  EXPECT_EQ(collection().size(), 2u);
}

}  // namespace
}  // namespace flexdyn::io
