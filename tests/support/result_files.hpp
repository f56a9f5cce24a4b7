#pragma once
// Result files of a run read back as text (MODEL_FORMAT.md, Results), and the empty directories
// tests write them into.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace flexdyn::testing {

/// The whole file as text; empty if it cannot be read.
inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The cells of one CSV line (no quoting: ids without commas or quotes).
inline std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ',')) out.push_back(cell);
  return out;
}

/// `dir`, emptied or created (with its parents).
inline std::filesystem::path empty_directory(const std::filesystem::path& dir) {
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace flexdyn::testing
