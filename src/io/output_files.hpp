#pragma once
// File helpers shared by the result writers (CSV, summary.json, VTK): output directories,
// error messages naming the file, and atomic replacement of whole files.

#include <fmt/format.h>

#include <Eigen/Core>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

namespace flexdyn::io::detail {

using Buffer = fmt::memory_buffer;

inline void append_text(Buffer& out, std::string_view text) {
  out.append(text.data(), text.data() + text.size());
}

/// Shortest text that parses back to the same double (fmt's "{}" for double, Dragonbox);
/// "nan" for every NaN (fmt would print "-nan" for a negative one), "inf", "-inf".
void append_number(Buffer& out, double value);

/// ",v0,v1,v2" (or more components) of a fixed-size Eigen vector.
template <typename Vector>
void append_components(Buffer& out, const Vector& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    out.push_back(',');
    append_number(out, v[i]);
  }
}

/// An id as one CSV field: as is, or quoted with inner quotes doubled (RFC 4180) if it holds a
/// comma, a double quote, CR or LF.
std::string csv_field(const std::string& id);

struct FileCloser {
  void operator()(std::FILE* file) const { std::fclose(file); }
};
using FileHandle = std::unique_ptr<std::FILE, FileCloser>;

/// "cannot <what> '<path>': <strerror(error)>".
std::runtime_error file_error(std::string_view what, const std::filesystem::path& path, int error);

/// Creates `dir` and its parents; throws naming the directory when that fails or when a
/// non-directory is in the way.
void create_output_directory(const std::filesystem::path& dir);

/// Writes `data` to path + ".tmp", flushes and closes it, then renames it over `path`: a
/// reader sees the previous file or the new one, never part of one.
void write_file_atomically(const std::filesystem::path& path, const Buffer& data);

}  // namespace flexdyn::io::detail
