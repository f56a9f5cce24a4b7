#pragma once
// ParaView files of a run (MODEL_FORMAT.md, `output: {vtk: true}`): one VTK XML
// UnstructuredGrid file per output time, <dir>/vtk/frame_<k>.vtu (k = 0, 1, ... in write
// order, zero-padded to six digits: frame_000000.vtu), and one collection <dir>/results.pvd that
// indexes them by time (the load factor for a static analysis). Open results.pvd in ParaView.
// Layout, array names and file sizes: docs/visualization.md.
//
// Each .vtu file holds the whole structure, whatever output.nodes / output.elements select for
// the CSV files:
// - points: the current position of every model node, in model order (point k = model node k);
// - cells: first one VTK_LINE (type 3) per beam element, in model order, from node_i to node_j
//   (cell k = model element k); then one VTK_VERTEX (type 1) per node that belongs to no element
//   (a rigid body on its own), in node order, so that ParaView draws it; then one VTK_VERTEX
//   per joint, in model order, at its first node (its second when the first is the ground);
// - point data: node_id (String: the model's ids), node_index (Int32), displacement, velocity
//   (global), angular_velocity (node axes b1 b2 b3, like the CSV's wx wy wz), rotation (4
//   components q0 q1 q2 q3), b1, b2, b3 (the node's current axes: the columns of the rotation
//   matrix of the normalized q, global components);
// - cell data: element_id (String; "" for a vertex cell), element_index (Int32; -1 for a vertex
//   cell), and, when the frame holds element results, gamma, kappa, N, M (section-frame
//   components as in elements.csv; NaN on vertex cells, which have no section);
// - with joints, cell data joint_id (String; "" on the other cells), joint_type (Int32: 0 rigid,
//   1 spherical, 2 universal, 3 revolute, 4 prismatic, 5 cylindrical; -1 on the other cells),
//   joint_force and joint_moment (Float64 3-vectors, as in joints.csv) and joint_q (q, qdot),
//   NaN on the other cells;
// - point data of Frame::point_vectors (e.g. a mode shape), after the arrays above;
// - field data: TimeValue (the frame's time), which ParaView also reads without the .pvd.
// Encoding: every DataArray inline, format="binary": base64 of a UInt64 little-endian byte count
// followed by the little-endian values (header_type="UInt64"), one base64 stream per array as
// VTK's own writer makes it. Float64 for every real number, so values are bit-identical to the
// solver's; Int64 connectivity and offsets, UInt8 cell types. The files are well-formed XML.
//
// Write safety: each .vtu is built in memory and written to <name>.tmp, flushed, closed and
// renamed into place; results.pvd is rewritten the same way, so a reader (or a run that fails or
// is killed) sees a complete index of complete files. The index is rewritten after every frame
// while it lists at most 256 frames; beyond, at most twice a second (rewriting it whole is
// O(frames)), and by flush() or the destructor. A run killed outright may thus leave the last
// half second of frames out of results.pvd; their .vtu files are complete, and ParaView can open
// the frame_*.vtu series directly (each holds its TimeValue).

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>

#include "flexdyn/model/model.hpp"
#include "flexdyn/model/results.hpp"

namespace flexdyn::io {

/// The file names of one series: <dir>/vtk/<stem>_<k>.vtu indexed by <dir>/<collection>.
struct VtkSeries {
  std::string stem = "frame";
  std::string collection = "results.pvd";
};

class VtkWriter {
 public:
  /// Creates `dir`/vtk (and its parents), removes frame_<digits>.vtu files (and their .tmp)
  /// left in it by an earlier run, and writes a results.pvd with an empty collection.
  /// Connectivity and ids are copied: `model` need not outlive the writer.
  /// Throws std::runtime_error naming the path and the system's reason if a directory cannot be
  /// created or a file cannot be written; std::invalid_argument if an element names a node index
  /// out of range.
  VtkWriter(const model::Model& model, const std::filesystem::path& dir,
            const VtkSeries& series = {});
  ~VtkWriter();  // flush(), errors ignored
  VtkWriter(VtkWriter&&) noexcept;
  VtkWriter& operator=(VtkWriter&&) noexcept;
  VtkWriter(const VtkWriter&) = delete;
  VtkWriter& operator=(const VtkWriter&) = delete;

  /// Writes vtk/frame_<k>.vtu for this frame (k = the number of frames written before) and
  /// rewrites results.pvd to list every frame written so far, in write order, with its time
  /// (beyond 256 frames at most twice a second: see above).
  /// Throws std::invalid_argument, before anything is written, if frame.time is not finite, if
  /// frame.nodes does not hold one result per model node, or if frame.elements is neither empty
  /// nor one result per model element; std::runtime_error naming the file if writing fails.
  void write(const model::Frame& frame);

  /// Rewrites results.pvd if it does not list every frame written yet. The destructor does the
  /// same but cannot report a failure; call flush() at the end of a run to have it reported.
  /// Throws std::runtime_error naming the file if writing fails.
  void flush();

  const std::filesystem::path& dir() const { return dir_; }
  /// Number of frames written (the k of the next frame).
  std::size_t frame_count() const;

 private:
  struct Impl;
  std::filesystem::path dir_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace flexdyn::io
