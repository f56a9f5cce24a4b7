#include "output_files.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <system_error>

namespace flexdyn::io::detail {

namespace fs = std::filesystem;

void append_number(Buffer& out, double value) {
  if (std::isnan(value)) {
    append_text(out, "nan");
    return;
  }
  fmt::format_to(std::back_inserter(out), "{}", value);
}

std::string csv_field(const std::string& id) {
  if (id.find_first_of(",\"\r\n") == std::string::npos) return id;
  std::string field = "\"";
  for (const char c : id) {
    if (c == '"') field += '"';
    field += c;
  }
  field += '"';
  return field;
}

std::runtime_error file_error(std::string_view what, const fs::path& path, int error) {
  return std::runtime_error(
      fmt::format("cannot {} '{}': {}", what, path.string(), std::strerror(error)));
}

void create_output_directory(const fs::path& dir) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (!error && !fs::is_directory(dir, error)) {
    error = std::make_error_code(std::errc::not_a_directory);
  }
  if (error) {
    throw std::runtime_error(
        fmt::format("cannot create output directory '{}': {}", dir.string(), error.message()));
  }
}

void write_file_atomically(const fs::path& path, const Buffer& data) {
  fs::path tmp = path;
  tmp += ".tmp";
  const auto fail = [&](std::string_view what, int error) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    return file_error(what, tmp, error);
  };
  {
    errno = 0;
    FileHandle file(std::fopen(tmp.c_str(), "wb"));
    if (!file) throw file_error("open for writing", tmp, errno);
    errno = 0;
    if (std::fwrite(data.data(), 1, data.size(), file.get()) != data.size()) {
      throw fail("write", errno);
    }
    errno = 0;
    if (std::fflush(file.get()) != 0) throw fail("write", errno);
    errno = 0;
    if (std::fclose(file.release()) != 0) throw fail("write", errno);
  }
  std::error_code error;
  fs::rename(tmp, path, error);
  if (error) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw std::runtime_error(fmt::format("cannot rename '{}' to '{}': {}", tmp.string(),
                                         path.string(), error.message()));
  }
}

}  // namespace flexdyn::io::detail
