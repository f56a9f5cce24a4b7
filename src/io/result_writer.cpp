#include "flexdyn/io/result_writer.hpp"

#include <fmt/format.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iterator>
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
using detail::file_error;
using detail::FileHandle;

constexpr std::string_view kNodesHeader =
    "time,node,x,y,z,ux,uy,uz,vx,vy,vz,q0,q1,q2,q3,wx,wy,wz\n";
constexpr std::string_view kElementsHeader =
    "time,element,gamma1,gamma2,gamma3,kappa1,kappa2,kappa3,N1,N2,N3,M1,M2,M3\n";
constexpr std::string_view kReactionsHeader = "time,node,Fx,Fy,Fz,Mx,My,Mz\n";
constexpr std::string_view kEnergyHeader = "time,kinetic,strain,external_work,total\n";
constexpr std::string_view kJointsHeader = "time,joint,Fx,Fy,Fz,Mx,My,Mz,q,qdot\n";
constexpr std::string_view kJointsName = "joints.csv";
constexpr std::string_view kSummaryName = "summary.json";
constexpr std::string_view kSummaryTmpName = "summary.json.tmp";

using detail::append_components;
using detail::append_number;
using detail::csv_field;

/// Length of the valid UTF-8 sequence (RFC 3629: no overlong forms, no surrogates, at most
/// U+10FFFF) at the start of `s` whose first byte is >= 0x80; 0 if it is not valid.
std::size_t utf8_sequence_length(std::string_view s) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(s[i]); };
  const unsigned char lead = byte(0);
  std::size_t length = 0;
  unsigned char second_min = 0x80, second_max = 0xBF;
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    if (lead == 0xE0) second_min = 0xA0;  // overlong
    if (lead == 0xED) second_max = 0x9F;  // surrogates
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    if (lead == 0xF0) second_min = 0x90;  // overlong
    if (lead == 0xF4) second_max = 0x8F;  // above U+10FFFF
  } else {
    return 0;
  }
  if (s.size() < length) return 0;
  if (byte(1) < second_min || byte(1) > second_max) return 0;
  for (std::size_t i = 2; i < length; ++i) {
    if (byte(i) < 0x80 || byte(i) > 0xBF) return 0;
  }
  return length;
}

/// A JSON string literal: quote, backslash and control characters escaped (\n \r \t, others
/// as \u00xx); valid UTF-8 passes through; every byte that is not valid UTF-8 becomes \ufffd.
void append_json_string(Buffer& out, std::string_view s) {
  out.push_back('"');
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c >= 0x80) {
      const std::size_t length = utf8_sequence_length(s.substr(i));
      if (length == 0) {
        append_text(out, "\\ufffd");
        ++i;
      } else {
        append_text(out, s.substr(i, length));
        i += length;
      }
      continue;
    }
    switch (c) {
      case '"':
        append_text(out, "\\\"");
        break;
      case '\\':
        append_text(out, "\\\\");
        break;
      case '\n':
        append_text(out, "\\n");
        break;
      case '\r':
        append_text(out, "\\r");
        break;
      case '\t':
        append_text(out, "\\t");
        break;
      default:
        if (c < 0x20) {
          fmt::format_to(std::back_inserter(out), "\\u{:04x}", static_cast<unsigned>(c));
        } else {
          out.push_back(static_cast<char>(c));
        }
    }
    ++i;
  }
  out.push_back('"');
}

/// A JSON number: an integral value within +-2^53 without decimal point ("21"), other finite
/// values in shortest round-trip form, null for NaN and infinities (JSON has neither).
void append_json_number(Buffer& out, double value) {
  constexpr double kMaxExactInteger = 9007199254740992.0;  // 2^53: every integer up to it exact
  if (!std::isfinite(value)) {
    append_text(out, "null");
  } else if (value == std::trunc(value) && std::abs(value) <= kMaxExactInteger) {
    fmt::format_to(std::back_inserter(out), "{}", static_cast<long long>(value));
  } else {
    fmt::format_to(std::back_inserter(out), "{}", value);
  }
}

/// One result file, created (or truncated) on construction.
class OutputFile {
 public:
  explicit OutputFile(fs::path path) : path_(std::move(path)) {
    errno = 0;
    file_.reset(std::fopen(path_.c_str(), "wb"));
    if (!file_) throw file_error("open for writing", path_, errno);
  }

  void append(const Buffer& buffer) {
    if (buffer.size() == 0) return;
    errno = 0;
    if (std::fwrite(buffer.data(), 1, buffer.size(), file_.get()) != buffer.size()) {
      throw file_error("write", path_, errno);
    }
  }

  void append(std::string_view text) {
    Buffer buffer;
    append_text(buffer, text);
    append(buffer);
  }

  void flush() {
    errno = 0;
    if (std::fflush(file_.get()) != 0) throw file_error("write", path_, errno);
  }

  /// Closes the file, reporting what the implicit close of the destructor would ignore.
  void close() {
    errno = 0;
    if (std::fclose(file_.release()) != 0) throw file_error("write", path_, errno);
  }

 private:
  fs::path path_;
  FileHandle file_;
};

std::vector<int> selection(const std::optional<std::vector<int>>& selected, std::size_t count,
                           std::string_view kind) {
  if (!selected) {
    std::vector<int> all(count);
    for (std::size_t i = 0; i < count; ++i) all[i] = static_cast<int>(i);
    return all;
  }
  for (const int index : *selected) {
    if (index < 0 || static_cast<std::size_t>(index) >= count) {
      throw std::invalid_argument(fmt::format(
          "output selects {} index {}, but the model has {} {}s", kind, index, count, kind));
    }
  }
  return *selected;
}

}  // namespace

struct ResultWriter::Impl {
  /// `dir` exists; the selections are valid indices.
  Impl(const model::Model& model, const fs::path& dir, std::vector<int> selected_nodes,
       std::vector<int> selected_elements)
      : node_selection(std::move(selected_nodes)),
        element_selection(std::move(selected_elements)),
        node_count(model.nodes.size()),
        element_count(model.elements.size()),
        nodes(dir / "nodes.csv"),
        elements(dir / "elements.csv"),
        reactions(dir / "reactions.csv"),
        energy(dir / "energy.csv") {
    for (const model::Joint& joint : model.joints) joint_ids.push_back(csv_field(joint.id));
    node_ids.reserve(model.nodes.size());
    for (const model::Node& node : model.nodes) node_ids.push_back(csv_field(node.id));
    element_ids.reserve(model.elements.size());
    for (const model::Element& element : model.elements) {
      element_ids.push_back(csv_field(element.id));
    }
    // A summary left by an earlier run would describe that run, not this one.
    std::error_code ignored;
    fs::remove(dir / kSummaryName, ignored);
    fs::remove(dir / kSummaryTmpName, ignored);
    if (joint_ids.empty()) {
      fs::remove(dir / kJointsName, ignored);  // nor would an earlier model's joints
    } else {
      joints = std::make_unique<OutputFile>(dir / kJointsName);
      joints->append(kJointsHeader);
    }

    nodes.append(kNodesHeader);
    elements.append(kElementsHeader);
    reactions.append(kReactionsHeader);
    energy.append(kEnergyHeader);
    flush();
  }

  void check(const model::Frame& frame) const {
    if (!node_selection.empty() || !frame.nodes.empty()) {
      if (frame.nodes.size() != node_count) {
        throw std::invalid_argument(
            fmt::format("result frame at time {} has {} node results, the "
                        "model has {} nodes",
                        frame.time, frame.nodes.size(), node_count));
      }
    }
    if (!element_selection.empty() || !frame.elements.empty()) {
      if (frame.elements.size() != element_count) {
        throw std::invalid_argument(
            fmt::format("result frame at time {} has {} element results, the model has {} "
                        "elements",
                        frame.time, frame.elements.size(), element_count));
      }
    }
    if (joints && frame.joints.size() != joint_ids.size()) {
      throw std::invalid_argument(
          fmt::format("result frame at time {} has {} joint results, the model has {} joints",
                      frame.time, frame.joints.size(), joint_ids.size()));
    }
    for (const model::Reaction& reaction : frame.reactions) {
      if (reaction.node < 0 || static_cast<std::size_t>(reaction.node) >= node_count) {
        throw std::invalid_argument(
            fmt::format("result frame at time {} has a reaction at node index {}, the model has "
                        "{} nodes",
                        frame.time, reaction.node, node_count));
      }
    }
  }

  /// "time," followed by the id field: the start of every row.
  void begin_row(std::string_view id) {
    append_text(buffer, time_text);
    buffer.push_back(',');
    append_text(buffer, id);
  }

  void write(const model::Frame& frame) {
    check(frame);
    Buffer time_buffer;
    append_number(time_buffer, frame.time);
    time_text.assign(time_buffer.data(), time_buffer.size());

    buffer.clear();
    for (const int n : node_selection) {
      const model::NodeResult& r = frame.nodes[static_cast<std::size_t>(n)];
      begin_row(node_ids[static_cast<std::size_t>(n)]);
      append_components(buffer, r.position);
      append_components(buffer, r.displacement);
      append_components(buffer, r.velocity);
      append_components(buffer, r.q);
      append_components(buffer, r.angular_velocity);
      buffer.push_back('\n');
    }
    nodes.append(buffer);

    buffer.clear();
    for (const int e : element_selection) {
      const model::ElementResult& r = frame.elements[static_cast<std::size_t>(e)];
      begin_row(element_ids[static_cast<std::size_t>(e)]);
      append_components(buffer, r.gamma);
      append_components(buffer, r.kappa);
      append_components(buffer, r.force);
      append_components(buffer, r.moment);
      buffer.push_back('\n');
    }
    elements.append(buffer);

    buffer.clear();
    for (const model::Reaction& r : frame.reactions) {
      begin_row(node_ids[static_cast<std::size_t>(r.node)]);
      append_components(buffer, r.force);
      append_components(buffer, r.moment);
      buffer.push_back('\n');
    }
    reactions.append(buffer);

    if (joints) {
      buffer.clear();
      for (std::size_t j = 0; j < joint_ids.size(); ++j) {
        const model::JointResult& r = frame.joints[j];
        begin_row(joint_ids[j]);
        append_components(buffer, r.force);
        append_components(buffer, r.moment);
        for (const double value : {r.q, r.q_dot}) {
          buffer.push_back(',');
          append_number(buffer, value);
        }
        buffer.push_back('\n');
      }
      joints->append(buffer);
    }

    buffer.clear();
    append_text(buffer, time_text);
    const model::Energy& energy_values = frame.energy;
    for (const double value : {energy_values.kinetic, energy_values.strain,
                               energy_values.external_work, energy_values.total()}) {
      buffer.push_back(',');
      append_number(buffer, value);
    }
    buffer.push_back('\n');
    energy.append(buffer);

    flush();
  }

  void flush() {
    nodes.flush();
    elements.flush();
    reactions.flush();
    energy.flush();
    if (joints) joints->flush();
  }

  std::vector<int> node_selection;
  std::vector<int> element_selection;
  std::size_t node_count = 0;
  std::size_t element_count = 0;
  std::vector<std::string> node_ids;     // CSV fields, every model node
  std::vector<std::string> element_ids;  // CSV fields, every model element
  std::vector<std::string> joint_ids;    // CSV fields, every model joint
  OutputFile nodes;
  OutputFile elements;
  OutputFile reactions;
  OutputFile energy;
  std::unique_ptr<OutputFile> joints;  // joints.csv, for a model with joints
  Buffer buffer;                       // reused for every file and frame
  std::string time_text;               // the time column of the frame being written
};

ResultWriter::ResultWriter(const model::Model& model, const std::filesystem::path& dir)
    : dir_(dir) {
  // Selections first: a bad one leaves no directory behind.
  std::vector<int> nodes = selection(model.output.nodes, model.nodes.size(), "node");
  std::vector<int> elements = selection(model.output.elements, model.elements.size(), "element");
  detail::create_output_directory(dir_);
  impl_ = std::make_unique<Impl>(model, dir_, std::move(nodes), std::move(elements));
}

ResultWriter::~ResultWriter() = default;
ResultWriter::ResultWriter(ResultWriter&&) noexcept = default;
ResultWriter& ResultWriter::operator=(ResultWriter&&) noexcept = default;

void ResultWriter::write(const model::Frame& frame) {
  impl_->write(frame);
}

void ResultWriter::write_summary(const model::RunSummary& summary) {
  static constexpr std::array<std::string_view, 7> kFixedKeys = {
      "status", "message", "analysis", "nodes", "elements", "dofs", "wall_seconds"};
  std::vector<std::string> names;
  for (const auto& t : summary.texts) names.push_back(t.first);
  for (const auto& st : summary.statistics) names.push_back(st.first);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string& key = names[i];
    bool repeated = false;
    for (const std::string_view fixed : kFixedKeys) repeated = repeated || key == fixed;
    for (std::size_t j = 0; j < i; ++j) repeated = repeated || key == names[j];
    if (repeated) {
      throw std::invalid_argument(
          fmt::format("run summary statistic '{}' repeats a key of summary.json", key));
    }
  }

  Buffer out;
  const auto key = [&out](std::string_view name) {
    append_text(out, "  ");
    append_json_string(out, name);
    append_text(out, ": ");
  };
  append_text(out, "{\n");
  key("status");
  append_text(out, summary.ok ? "\"ok\"" : "\"failed\"");
  append_text(out, ",\n");
  key("message");
  append_json_string(out, summary.message);
  append_text(out, ",\n");
  key("analysis");
  append_json_string(out, summary.analysis);
  append_text(out, ",\n");
  key("nodes");
  fmt::format_to(std::back_inserter(out), "{},\n", summary.nodes);
  key("elements");
  fmt::format_to(std::back_inserter(out), "{},\n", summary.elements);
  key("dofs");
  fmt::format_to(std::back_inserter(out), "{},\n", summary.dofs);
  for (const auto& [name, text] : summary.texts) {
    key(name);
    append_json_string(out, text);
    append_text(out, ",\n");
  }
  for (const auto& [name, value] : summary.statistics) {
    key(name);
    append_json_number(out, value);
    append_text(out, ",\n");
  }
  key("wall_seconds");
  append_json_number(out, summary.wall_seconds);
  append_text(out, "\n}\n");

  detail::write_file_atomically(dir_ / kSummaryName, out);
}

}  // namespace flexdyn::io
