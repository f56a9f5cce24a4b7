#include "flexdyn/io/modal_writer.hpp"

#include <cerrno>
#include <stdexcept>
#include <string>

#include "output_files.hpp"

namespace flexdyn::io {

namespace {

using detail::append_components;
using detail::append_number;
using detail::append_text;
using detail::Buffer;
using detail::FileHandle;

constexpr std::string_view kModesHeader = "rate,mode,frequency,omega,damping_ratio\n";
constexpr std::string_view kBucklingHeader = "mode,load_factor\n";
constexpr std::string_view kShapesHeader = "rate,mode,node,ux,uy,uz,rx,ry,rz\n";

FileHandle open_with_header(const std::filesystem::path& path, std::string_view header) {
  FileHandle f(std::fopen(path.c_str(), "wb"));
  if (!f) throw detail::file_error("open", path, errno);
  if (std::fwrite(header.data(), 1, header.size(), f.get()) != header.size() ||
      std::fflush(f.get()) != 0)
    throw detail::file_error("write", path, errno);
  return f;
}

void write_buffer(std::FILE* f, const Buffer& b, const std::filesystem::path& path) {
  if (std::fwrite(b.data(), 1, b.size(), f) != b.size() || std::fflush(f) != 0)
    throw detail::file_error("write", path, errno);
}

}  // namespace

struct ModalWriter::Impl {
  std::filesystem::path modes_path, shapes_path;
  FileHandle modes, shapes;
  std::vector<int> nodes;  // selected, in output order
  std::vector<std::string> ids;

  void write_shape(double rate, int mode, const std::vector<Vector6>& shape) {
    if (shape.size() != ids.size())
      throw std::invalid_argument("mode shape: one 6-vector per model node expected");
    Buffer b;
    for (const int n : nodes) {
      append_number(b, rate);
      b.push_back(',');
      append_number(b, mode);
      b.push_back(',');
      append_text(b, ids[n]);
      append_components(b, shape[n]);
      b.push_back('\n');
    }
    write_buffer(shapes.get(), b, shapes_path);
  }
};

ModalWriter::ModalWriter(const model::Model& model, const std::filesystem::path& dir)
    : impl_(std::make_unique<Impl>()) {
  detail::create_output_directory(dir);
  impl_->modes_path = dir / "modes.csv";
  impl_->shapes_path = dir / "mode_shapes.csv";
  const bool buckling = model.analysis.type == model::AnalysisType::kBuckling;
  impl_->modes = open_with_header(impl_->modes_path, buckling ? kBucklingHeader : kModesHeader);
  impl_->shapes = open_with_header(impl_->shapes_path, kShapesHeader);
  for (const model::Node& n : model.nodes) impl_->ids.push_back(detail::csv_field(n.id));
  if (model.output.nodes) {
    impl_->nodes = *model.output.nodes;
  } else {
    for (int n = 0; n < static_cast<int>(model.nodes.size()); ++n) impl_->nodes.push_back(n);
  }
}

ModalWriter::~ModalWriter() = default;

void ModalWriter::write_mode(double rate, int mode, double frequency, double omega,
                             double damping_ratio, const std::vector<Vector6>& shape) {
  Buffer b;
  append_number(b, rate);
  b.push_back(',');
  append_number(b, mode);
  append_components(b, Eigen::Vector3d(frequency, omega, damping_ratio));
  b.push_back('\n');
  write_buffer(impl_->modes.get(), b, impl_->modes_path);
  impl_->write_shape(rate, mode, shape);
}

void ModalWriter::write_buckling_mode(int mode, double load_factor,
                                      const std::vector<Vector6>& shape) {
  Buffer b;
  append_number(b, mode);
  b.push_back(',');
  append_number(b, load_factor);
  b.push_back('\n');
  write_buffer(impl_->modes.get(), b, impl_->modes_path);
  impl_->write_shape(0.0, mode, shape);
}

}  // namespace flexdyn::io
