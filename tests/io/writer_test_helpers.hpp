#pragma once
// Helpers of the result writer tests (CSV and summary.json, ParaView): a directory of its own
// per test, the small model and the frames written, and the files read back byte for byte.

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <random>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "flexdyn/model/model.hpp"
#include "flexdyn/model/results.hpp"

namespace flexdyn::io::testing {

/// A test with a directory of its own, <tmp>/<prefix><test name>_<random>: absent when the test
/// starts (the writer under test creates it), removed when it ends.
class OutputDirectoryTest : public ::testing::Test {
 protected:
  explicit OutputDirectoryTest(std::string prefix) : prefix_(std::move(prefix)) {}

  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::random_device random;
    dir_ = std::filesystem::temp_directory_path() /
           (prefix_ + std::string(info->name()) + "_" + std::to_string(random()));
    std::filesystem::remove_all(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }

  std::filesystem::path dir_;

 private:
  std::string prefix_;
};

/// Doubles whose text form is easy to get wrong (not exactly representable, extreme exponents,
/// subnormal, negative zero, many digits), followed by `more`.
inline std::vector<double> awkward_doubles(std::initializer_list<double> more) {
  std::vector<double> values = {0.1,
                                1.0 / 3.0,
                                1e-300,
                                -0.0,
                                5e-324,
                                1.7976931348623157e308,
                                -2.2250738585072014e-308,
                                123456789.12345679};
  values.insert(values.end(), more);
  return values;
}

/// Nodes with the given ids (positions at the origin), element m:1 from node 0 to node 1 and
/// m:2 from node 1 to node 2; further nodes are in no element.
inline model::Model two_element_model(std::initializer_list<const char*> node_ids) {
  model::Model model;
  for (const char* id : node_ids) {
    model::Node node;
    node.id = id;
    model.nodes.push_back(node);
  }
  model.elements.resize(2);
  model.elements[0].id = "m:1";
  model.elements[0].node_i = 0;
  model.elements[0].node_j = 1;
  model.elements[1].id = "m:2";
  model.elements[1].node_i = 1;
  model.elements[1].node_j = 2;
  return model;
}

/// A frame at `time` of the size of `model`, every vector from `vec3()` and every q from
/// `quaternion()`, drawn node by node (position, displacement, velocity, q, angular velocity),
/// then element by element (gamma, kappa, force, moment). No reactions; zero energy.
template <class Vec3Source, class QuaternionSource>
model::Frame filled_frame(const model::Model& model, double time, Vec3Source&& vec3,
                          QuaternionSource&& quaternion) {
  model::Frame frame;
  frame.time = time;
  for (std::size_t n = 0; n < model.nodes.size(); ++n) {
    model::NodeResult r;
    r.position = vec3();
    r.displacement = vec3();
    r.velocity = vec3();
    r.q = quaternion();
    r.angular_velocity = vec3();
    frame.nodes.push_back(r);
  }
  for (std::size_t e = 0; e < model.elements.size(); ++e) {
    model::ElementResult r;
    r.gamma = vec3();
    r.kappa = vec3();
    r.force = vec3();
    r.moment = vec3();
    frame.elements.push_back(r);
  }
  return frame;
}

inline std::uint64_t bits(double value) {
  return std::bit_cast<std::uint64_t>(value);
}

/// Whole file as bytes (a test failure if it cannot be opened).
inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << path;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace flexdyn::io::testing
