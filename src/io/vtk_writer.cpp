#include "flexdyn/io/vtk_writer.hpp"

#include <fmt/format.h>

#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "output_files.hpp"

namespace flexdyn::io {
namespace {

namespace fs = std::filesystem;
using detail::append_text;
using detail::Buffer;
using detail::write_file_atomically;

constexpr std::string_view kVtkDirName = "vtk";
constexpr std::string_view kTmpSuffix = ".tmp";
constexpr std::uint8_t kVtkVertex = 1;  // VTK cell types (vtkCellType.h)
constexpr std::uint8_t kVtkLine = 3;
constexpr std::size_t kHeaderBytes = 8;  // header_type="UInt64"
using Clock = std::chrono::steady_clock;
/// results.pvd is rewritten whole: after every frame while it lists at most this many frames
/// (about 19 kB), then at most once per kCollectionInterval, so that a run of N frames writes
/// O(N) bytes of index instead of O(N^2) (10000 frames: 3.8 GB otherwise).
constexpr std::size_t kRewriteEveryFrame = 256;
constexpr std::chrono::milliseconds kCollectionInterval{500};

/// Raw bytes of one DataArray: the UInt64 little-endian byte count of the values, then the
/// values, little endian whatever the host's byte order (explicit shifts, no memcpy of words).
class ArrayBytes {
 public:
  explicit ArrayBytes(std::size_t value_bytes) {
    bytes_.reserve(kHeaderBytes + value_bytes);
    bytes_.resize(kHeaderBytes);
  }
  void put_u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) bytes_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void put_i64(std::int64_t v) { put_u64(static_cast<std::uint64_t>(v)); }
  void put_i32(std::int32_t v) {
    const auto u = static_cast<std::uint32_t>(v);
    for (int i = 0; i < 4; ++i) bytes_.push_back(static_cast<std::uint8_t>(u >> (8 * i)));
  }
  void put_u8(std::uint8_t v) { bytes_.push_back(v); }
  void put_f64(double v) { put_u64(std::bit_cast<std::uint64_t>(v)); }
  void put_chars(std::string_view s) { bytes_.insert(bytes_.end(), s.begin(), s.end()); }

  /// Fills in the header and returns header + values.
  const std::vector<std::uint8_t>& finish() {
    const std::uint64_t count = bytes_.size() - kHeaderBytes;
    for (std::size_t i = 0; i < kHeaderBytes; ++i) {
      bytes_[i] = static_cast<std::uint8_t>(count >> (8 * i));
    }
    return bytes_;
  }

 private:
  std::vector<std::uint8_t> bytes_;
};

/// RFC 4648 base64 with '=' padding, no line breaks.
void append_base64(Buffer& out, const std::vector<std::uint8_t>& bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const std::size_t n = bytes.size();
  out.reserve(out.size() + 4 * ((n + 2) / 3));
  std::size_t i = 0;
  for (; i + 3 <= n; i += 3) {
    const std::uint32_t w = (std::uint32_t{bytes[i]} << 16) | (std::uint32_t{bytes[i + 1]} << 8) |
                            std::uint32_t{bytes[i + 2]};
    const char quad[4] = {kAlphabet[(w >> 18) & 63], kAlphabet[(w >> 12) & 63],
                          kAlphabet[(w >> 6) & 63], kAlphabet[w & 63]};
    out.append(quad, quad + 4);
  }
  if (i < n) {
    const bool two = i + 1 < n;
    const std::uint32_t w =
        (std::uint32_t{bytes[i]} << 16) | (two ? std::uint32_t{bytes[i + 1]} << 8 : 0u);
    const char quad[4] = {kAlphabet[(w >> 18) & 63], kAlphabet[(w >> 12) & 63],
                          two ? kAlphabet[(w >> 6) & 63] : '=', '='};
    out.append(quad, quad + 4);
  }
}

/// Attributes of one DataArray element besides its data.
struct ArrayHeader {
  std::string_view type;  // Float64, Int64, Int32, UInt8, String
  std::string_view name;
  int components = 1;
  std::size_t tuples = 0;
  std::array<std::string_view, 4> component_names{};  // empty: none written
};

/// `<DataArray ...>BASE64</DataArray>` on one line, indented by `indent` spaces.
void append_data_array(Buffer& out, int indent, const ArrayHeader& h, ArrayBytes& bytes) {
  fmt::format_to(std::back_inserter(out), "{:{}}<DataArray type=\"{}\" Name=\"{}\"", "", indent,
                 h.type, h.name);
  if (h.components != 1) {
    fmt::format_to(std::back_inserter(out), " NumberOfComponents=\"{}\"", h.components);
  }
  for (int c = 0; c < h.components && c < static_cast<int>(h.component_names.size()); ++c) {
    if (!h.component_names[static_cast<std::size_t>(c)].empty()) {
      fmt::format_to(std::back_inserter(out), " ComponentName{}=\"{}\"", c,
                     h.component_names[static_cast<std::size_t>(c)]);
    }
  }
  fmt::format_to(std::back_inserter(out), " NumberOfTuples=\"{}\" format=\"binary\">", h.tuples);
  append_base64(out, bytes.finish());
  append_text(out, "</DataArray>\n");
}

/// The same, as a string kept for every frame (arrays that do not change with time).
std::string data_array_text(int indent, const ArrayHeader& h, ArrayBytes& bytes) {
  Buffer out;
  append_data_array(out, indent, h, bytes);
  return fmt::to_string(out);
}

/// Concatenated, NUL-terminated strings: VTK's binary layout of a String array. A NUL inside an
/// id (YAML cannot hold one, but a programmatic model could) becomes '?' so the count holds.
ArrayBytes string_array_bytes(const std::vector<std::string>& values) {
  std::size_t total = 0;
  for (const std::string& v : values) total += v.size() + 1;
  ArrayBytes bytes(total);
  for (std::string v : values) {
    for (char& c : v) {
      if (c == '\0') c = '?';
    }
    bytes.put_chars(v);
    bytes.put_u8(0);
  }
  return bytes;
}

/// Columns b1 b2 b3 of the rotation matrix of the Euler parameters q = (q0, v), normalized:
/// R = (q0^2 - v.v) I + 2 v v^T + 2 q0 [v]x. A zero or non-finite q gives NaN columns.
Eigen::Matrix3d rotation_of(const Eigen::Vector4d& q_raw) {
  const Eigen::Vector4d q = q_raw / q_raw.norm();
  const double q0 = q[0];
  const Eigen::Vector3d v = q.tail<3>();
  Eigen::Matrix3d v_cross;
  v_cross << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return (q0 * q0 - v.squaredNorm()) * Eigen::Matrix3d::Identity() + 2.0 * v * v.transpose() +
         2.0 * q0 * v_cross;
}

/// <stem>_<digits>.vtu or <stem>_<digits>.vtu.tmp: a frame file of this writer.
bool is_frame_file_name(std::string_view name, std::string_view stem) {
  if (!name.starts_with(stem) || name.size() <= stem.size() || name[stem.size()] != '_')
    return false;
  name.remove_prefix(stem.size() + 1);
  std::size_t digits = 0;
  while (digits < name.size() && name[digits] >= '0' && name[digits] <= '9') ++digits;
  if (digits == 0) return false;
  name.remove_prefix(digits);
  return name == ".vtu" || name == ".vtu.tmp";
}

void remove_stale_frames(const fs::path& vtk_dir, std::string_view stem) {
  std::error_code error;
  std::vector<fs::path> stale;
  for (fs::directory_iterator it(vtk_dir, error), end; !error && it != end; it.increment(error)) {
    if (is_frame_file_name(it->path().filename().string(), stem)) stale.push_back(it->path());
  }
  if (error) {
    throw std::runtime_error(
        fmt::format("cannot list directory '{}': {}", vtk_dir.string(), error.message()));
  }
  for (const fs::path& path : stale) {
    fs::remove(path, error);
    if (error) {
      throw std::runtime_error(
          fmt::format("cannot remove stale frame file '{}': {}", path.string(), error.message()));
    }
  }
}

/// "frame_000042.vtu": six digits keep `ls` and file dialogs in time order up to 10^6 frames;
/// beyond, the number just grows.
std::string frame_file_name(std::string_view stem, std::size_t k) {
  return fmt::format("{}_{:06d}.vtu", stem, k);
}

constexpr std::string_view kFileHead =
    "<?xml version=\"1.0\"?>\n"
    "<VTKFile type=\"{}\" version=\"1.0\" byte_order=\"LittleEndian\" "
    "header_type=\"UInt64\">\n";

}  // namespace

struct VtkWriter::Impl {
  Impl(const model::Model& model, const fs::path& dir, const VtkSeries& series)
      : dir(dir),
        vtk_dir(dir / kVtkDirName),
        series(series),
        node_count(model.nodes.size()),
        element_count(model.elements.size()) {
    std::vector<bool> in_element(node_count, false);
    for (const model::Element& e : model.elements) {
      for (const int n : {e.node_i, e.node_j}) {
        if (n < 0 || static_cast<std::size_t>(n) >= node_count) {
          throw std::invalid_argument(fmt::format(
              "element '{}' names node index {}, but the model has {} nodes", e.id, n, node_count));
        }
        in_element[static_cast<std::size_t>(n)] = true;
      }
    }
    for (std::size_t n = 0; n < node_count; ++n) {
      if (!in_element[n]) lone_nodes.push_back(static_cast<std::int64_t>(n));
    }
    // a joint is drawn at its first node (its second when the first is the ground)
    for (const model::Joint& j : model.joints)
      joint_nodes.push_back(j.node_a != model::kGround ? j.node_a : j.node_b);
    joint_count = joint_nodes.size();
    cell_count = element_count + lone_nodes.size() + joint_count;
    build_constant_arrays(model);

    detail::create_output_directory(vtk_dir);
    remove_stale_frames(vtk_dir, series.stem);
    write_collection();
  }

  /// Arrays that are the same in every frame: ids, indices, the cells.
  void build_constant_arrays(const model::Model& model) {
    constexpr int kIndent = 8;  // inside <PointData>, <CellData>, <Cells>
    std::vector<std::string> node_ids;
    node_ids.reserve(node_count);
    for (const model::Node& node : model.nodes) node_ids.push_back(node.id);
    ArrayBytes node_id_bytes = string_array_bytes(node_ids);
    node_id_array = data_array_text(kIndent, {"String", "node_id", 1, node_count}, node_id_bytes);

    ArrayBytes node_index_bytes(4 * node_count);
    for (std::size_t n = 0; n < node_count; ++n) {
      node_index_bytes.put_i32(static_cast<std::int32_t>(n));
    }
    node_index_array =
        data_array_text(kIndent, {"Int32", "node_index", 1, node_count}, node_index_bytes);

    std::vector<std::string> element_ids;
    element_ids.reserve(cell_count);
    for (const model::Element& e : model.elements) element_ids.push_back(e.id);
    element_ids.resize(cell_count);  // "" for vertex cells
    ArrayBytes element_id_bytes = string_array_bytes(element_ids);
    element_id_array =
        data_array_text(kIndent, {"String", "element_id", 1, cell_count}, element_id_bytes);

    ArrayBytes element_index_bytes(4 * cell_count);
    for (std::size_t k = 0; k < cell_count; ++k) {
      element_index_bytes.put_i32(k < element_count ? static_cast<std::int32_t>(k) : -1);
    }
    element_index_array =
        data_array_text(kIndent, {"Int32", "element_index", 1, cell_count}, element_index_bytes);

    if (joint_count > 0) {
      std::vector<std::string> joint_ids(cell_count);  // "" for the other cells
      ArrayBytes type_bytes(4 * cell_count);
      for (std::size_t k = 0; k < cell_count; ++k) {
        const std::size_t j = k - (cell_count - joint_count);
        const bool joint = k >= cell_count - joint_count;
        if (joint) joint_ids[k] = model.joints[j].id;
        type_bytes.put_i32(joint ? static_cast<std::int32_t>(model.joints[j].type) : -1);
      }
      ArrayBytes id_bytes = string_array_bytes(joint_ids);
      joint_arrays = data_array_text(kIndent, {"String", "joint_id", 1, cell_count}, id_bytes) +
                     data_array_text(kIndent, {"Int32", "joint_type", 1, cell_count}, type_bytes);
    }

    const std::size_t point_refs = 2 * element_count + lone_nodes.size() + joint_count;
    ArrayBytes connectivity(8 * point_refs), offsets(8 * cell_count), types(cell_count);
    std::int64_t end = 0;
    for (const model::Element& e : model.elements) {
      connectivity.put_i64(e.node_i);
      connectivity.put_i64(e.node_j);
      offsets.put_i64(end += 2);
      types.put_u8(kVtkLine);
    }
    for (const std::int64_t n : lone_nodes) {
      connectivity.put_i64(n);
      offsets.put_i64(end += 1);
      types.put_u8(kVtkVertex);
    }
    for (const std::int64_t n : joint_nodes) {
      connectivity.put_i64(n);
      offsets.put_i64(end += 1);
      types.put_u8(kVtkVertex);
    }
    cells_arrays =
        data_array_text(kIndent, {"Int64", "connectivity", 1, point_refs}, connectivity) +
        data_array_text(kIndent, {"Int64", "offsets", 1, cell_count}, offsets) +
        data_array_text(kIndent, {"UInt8", "types", 1, cell_count}, types);
  }

  void check(const model::Frame& frame) const {
    if (!std::isfinite(frame.time)) {
      throw std::invalid_argument(
          fmt::format("VTK output: frame time {} is not finite", frame.time));
    }
    if (frame.nodes.size() != node_count) {
      throw std::invalid_argument(
          fmt::format("VTK output: result frame at time {} has {} node results, the model has {} "
                      "nodes",
                      frame.time, frame.nodes.size(), node_count));
    }
    for (const model::PointVectors& extra : frame.point_vectors) {
      if (extra.values.size() != node_count) {
        throw std::invalid_argument(
            fmt::format("VTK output: point data '{}' at time {} has {} values, the model has {} "
                        "nodes",
                        extra.name, frame.time, extra.values.size(), node_count));
      }
    }
    if (!frame.elements.empty() && frame.elements.size() != element_count) {
      throw std::invalid_argument(
          fmt::format("VTK output: result frame at time {} has {} element results, the model "
                      "has {} elements",
                      frame.time, frame.elements.size(), element_count));
    }
  }

  /// A Float64 point-data array of `components` per node, taken from each node's result by
  /// `get` (which returns a fixed-size Eigen vector).
  template <typename Get>
  void append_node_array(Buffer& out, std::string_view name, int components,
                         std::array<std::string_view, 4> component_names, Get get) {
    ArrayBytes bytes(8 * static_cast<std::size_t>(components) * node_count);
    for (std::size_t n = 0; n < node_count; ++n) {
      const auto v = get(n);
      for (int c = 0; c < components; ++c) bytes.put_f64(v[c]);
    }
    append_data_array(out, 8, {"Float64", name, components, node_count, component_names}, bytes);
  }

  /// A Float64 cell-data 3-vector: the element's value on line cells, NaN on vertex cells.
  template <typename Get>
  void append_element_array(Buffer& out, const model::Frame& frame, std::string_view name,
                            std::array<std::string_view, 4> component_names, Get get) {
    constexpr double kNoSection = std::numeric_limits<double>::quiet_NaN();
    ArrayBytes bytes(24 * cell_count);
    for (const model::ElementResult& r : frame.elements) {
      const Eigen::Vector3d& v = get(r);
      for (int c = 0; c < 3; ++c) bytes.put_f64(v[c]);
    }
    for (std::size_t k = element_count; k < cell_count; ++k) {
      for (int c = 0; c < 3; ++c) bytes.put_f64(kNoSection);
    }
    append_data_array(out, 8, {"Float64", name, 3, cell_count, component_names}, bytes);
  }

  /// A Float64 cell-data array of the joints' results: NaN on the other cells, and on the joint
  /// cells when the frame has no joint results.
  template <typename Get>
  void append_joint_array(Buffer& out, const model::Frame& frame, std::string_view name,
                          int components, std::array<std::string_view, 4> component_names,
                          Get get) {
    constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
    ArrayBytes bytes(8 * static_cast<std::size_t>(components) * cell_count);
    const std::size_t first = cell_count - joint_count;
    for (std::size_t k = 0; k < cell_count; ++k) {
      const bool value = k >= first && frame.joints.size() == joint_count;
      const Eigen::Vector3d v = value ? get(frame.joints[k - first]) : Eigen::Vector3d::Zero();
      for (int c = 0; c < components; ++c) bytes.put_f64(value ? v[c] : kNone);
    }
    append_data_array(out, 8, {"Float64", name, components, cell_count, component_names}, bytes);
  }

  void write(const model::Frame& frame) {
    check(frame);
    std::vector<Eigen::Matrix3d> axes(node_count);
    for (std::size_t n = 0; n < node_count; ++n) axes[n] = rotation_of(frame.nodes[n].q);
    const auto node = [&frame](std::size_t n) -> const model::NodeResult& {
      return frame.nodes[n];
    };

    Buffer& out = vtu;
    out.clear();
    fmt::format_to(std::back_inserter(out), fmt::runtime(kFileHead), "UnstructuredGrid");
    append_text(out, "  <UnstructuredGrid>\n    <FieldData>\n");
    ArrayBytes time_bytes(8);
    time_bytes.put_f64(frame.time);
    append_data_array(out, 6, {"Float64", "TimeValue", 1, 1}, time_bytes);
    append_text(out, "    </FieldData>\n");
    fmt::format_to(std::back_inserter(out),
                   "    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", node_count,
                   cell_count);

    append_text(out, "      <PointData>\n");
    append_text(out, node_id_array);
    append_text(out, node_index_array);
    append_node_array(out, "displacement", 3, {"ux", "uy", "uz"},
                      [&](std::size_t n) { return node(n).displacement; });
    append_node_array(out, "velocity", 3, {"vx", "vy", "vz"},
                      [&](std::size_t n) { return node(n).velocity; });
    append_node_array(out, "angular_velocity", 3, {"wx", "wy", "wz"},
                      [&](std::size_t n) { return node(n).angular_velocity; });
    append_node_array(out, "rotation", 4, {"q0", "q1", "q2", "q3"},
                      [&](std::size_t n) { return node(n).q; });
    append_node_array(out, "b1", 3, {},
                      [&](std::size_t n) -> Eigen::Vector3d { return axes[n].col(0); });
    append_node_array(out, "b2", 3, {},
                      [&](std::size_t n) -> Eigen::Vector3d { return axes[n].col(1); });
    append_node_array(out, "b3", 3, {},
                      [&](std::size_t n) -> Eigen::Vector3d { return axes[n].col(2); });
    for (const model::PointVectors& extra : frame.point_vectors) {
      append_node_array(out, extra.name, 3, {},
                        [&](std::size_t n) -> Eigen::Vector3d { return extra.values[n]; });
    }
    append_text(out, "      </PointData>\n");

    append_text(out, "      <CellData>\n");
    append_text(out, element_id_array);
    append_text(out, element_index_array);
    if (!frame.elements.empty()) {
      using R = model::ElementResult;
      append_element_array(out, frame, "gamma", {"gamma1", "gamma2", "gamma3"},
                           [](const R& r) -> const Eigen::Vector3d& { return r.gamma; });
      append_element_array(out, frame, "kappa", {"kappa1", "kappa2", "kappa3"},
                           [](const R& r) -> const Eigen::Vector3d& { return r.kappa; });
      append_element_array(out, frame, "N", {"N1", "N2", "N3"},
                           [](const R& r) -> const Eigen::Vector3d& { return r.force; });
      append_element_array(out, frame, "M", {"M1", "M2", "M3"},
                           [](const R& r) -> const Eigen::Vector3d& { return r.moment; });
    }
    if (joint_count > 0) {
      using J = model::JointResult;
      append_text(out, joint_arrays);
      append_joint_array(out, frame, "joint_force", 3, {"Fx", "Fy", "Fz"},
                         [](const J& r) -> Eigen::Vector3d { return r.force; });
      append_joint_array(out, frame, "joint_moment", 3, {"Mx", "My", "Mz"},
                         [](const J& r) -> Eigen::Vector3d { return r.moment; });
      append_joint_array(out, frame, "joint_q", 2, {"q", "qdot"},
                         [](const J& r) { return Eigen::Vector3d(r.q, r.q_dot, 0.0); });
    }
    append_text(out, "      </CellData>\n");

    append_text(out, "      <Points>\n");
    append_node_array(out, "Points", 3, {}, [&](std::size_t n) { return node(n).position; });
    append_text(out, "      </Points>\n");
    append_text(out, "      <Cells>\n");
    append_text(out, cells_arrays);
    append_text(out, "      </Cells>\n");
    append_text(out, "    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");

    const std::string name = frame_file_name(series.stem, entries.size());
    write_file_atomically(vtk_dir / name, out);
    Buffer entry;
    fmt::format_to(std::back_inserter(entry),
                   "    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}/{}\"/>\n",
                   frame.time, kVtkDirName, name);
    entries.push_back(fmt::to_string(entry));
    if (entries.size() <= kRewriteEveryFrame ||
        Clock::now() - collection_written >= kCollectionInterval) {
      write_collection();
    }
  }

  /// results.pvd listing every entry, rewritten whole (atomically).
  void write_collection() {
    Buffer out;
    fmt::format_to(std::back_inserter(out), fmt::runtime(kFileHead), "Collection");
    append_text(out, "  <Collection>\n");
    for (const std::string& e : entries) append_text(out, e);
    append_text(out, "  </Collection>\n</VTKFile>\n");
    write_file_atomically(dir / series.collection, out);
    listed = entries.size();
    collection_written = Clock::now();
  }

  void flush() {
    if (listed != entries.size()) write_collection();
  }

  ~Impl() {
    try {
      flush();
    } catch (...) {  // a destructor must not throw; flush() reports the same error when called
    }
  }

  fs::path dir;
  fs::path vtk_dir;
  VtkSeries series;
  std::size_t node_count = 0;
  std::size_t element_count = 0;
  std::vector<std::int64_t> lone_nodes;  // node indices in no element: VTK_VERTEX cells
  std::size_t cell_count = 0;
  std::string node_id_array, node_index_array, element_id_array, element_index_array;
  std::string cells_arrays;               // connectivity, offsets, types
  std::string joint_arrays;               // joint_id, joint_type (cell data), with joints
  std::vector<std::int64_t> joint_nodes;  // the point of each joint's vertex cell
  std::size_t joint_count = 0;
  std::vector<std::string> entries;  // <DataSet .../> lines of results.pvd
  std::size_t listed = 0;            // entries in results.pvd on disk
  Clock::time_point collection_written;
  Buffer vtu;  // reused for every frame
};

VtkWriter::VtkWriter(const model::Model& model, const std::filesystem::path& dir,
                     const VtkSeries& series)
    : dir_(dir), impl_(std::make_unique<Impl>(model, dir, series)) {}

VtkWriter::~VtkWriter() = default;
VtkWriter::VtkWriter(VtkWriter&&) noexcept = default;
VtkWriter& VtkWriter::operator=(VtkWriter&&) noexcept = default;

void VtkWriter::write(const model::Frame& frame) {
  impl_->write(frame);
}

void VtkWriter::flush() {
  impl_->flush();
}

std::size_t VtkWriter::frame_count() const {
  return impl_->entries.size();
}

}  // namespace flexdyn::io
