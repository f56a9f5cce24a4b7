#pragma once
// File helpers shared by the result writers (CSV, summary.json, VTK): output directories,
// error messages naming the file, and atomic replacement of whole files.

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string_view>

namespace flexdyn::io::detail {

using Buffer = fmt::memory_buffer;

inline void append_text(Buffer& out, std::string_view text) {
  out.append(text.data(), text.data() + text.size());
}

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
