#pragma once
// Result files of the linearized analyses (MODEL_FORMAT.md): modes.csv and mode_shapes.csv,
// with the CSV conventions of result_writer.hpp (shortest round-trip numbers, ids quoted when
// needed, every row flushed as it is written).
//   modal:    modes.csv rate,mode,frequency,omega,damping_ratio
//   buckling: modes.csv mode,load_factor
//   both:     mode_shapes.csv rate,mode,node,ux,uy,uz,rx,ry,rz (rate 0 for buckling), the nodes
//             that output.nodes selects (all by default)

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <vector>

#include "flexdyn/model/model.hpp"

namespace flexdyn::io {

using Vector6 = Eigen::Matrix<double, 6, 1>;

class ModalWriter {
 public:
  /// Creates `dir` and both files with their header rows. Throws std::runtime_error naming the
  /// path when a file cannot be opened.
  ModalWriter(const model::Model& model, const std::filesystem::path& dir);
  ~ModalWriter();
  ModalWriter(const ModalWriter&) = delete;
  ModalWriter& operator=(const ModalWriter&) = delete;

  /// One mode of a modal analysis: its row of modes.csv and its shape (one 6-vector per model
  /// node, ux uy uz global, rx ry rz in the node axes).
  void write_mode(double rate, int mode, double frequency, double omega, double damping_ratio,
                  const std::vector<Vector6>& shape);
  /// One mode of a buckling analysis.
  void write_buckling_mode(int mode, double load_factor, const std::vector<Vector6>& shape);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace flexdyn::io
