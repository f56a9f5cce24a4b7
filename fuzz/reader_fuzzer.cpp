// libFuzzer entry point: any byte string must give a model or diagnostics, never a crash, a
// hang, a leak or an exception. Every diagnostic must name the file and carry a message.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "flexdyn/io/model_reader.hpp"
#include "flexdyn/model/model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const flexdyn::io::ReadResult result = flexdyn::io::read_model_string(text, "fuzz.yaml");
  if (result.model.has_value() == !result.errors.empty()) std::abort();
  for (const flexdyn::io::Diagnostic& d : result.errors) {
    if (d.message.empty() || d.file != "fuzz.yaml" || d.line < 0 || d.column < 0) std::abort();
    (void)flexdyn::io::format_diagnostic(d);
  }
  if (result.model) {
    // Exercise what the solvers will read first.
    const flexdyn::model::ModelSummary summary = flexdyn::model::summarize(*result.model);
    if (summary.nodes != static_cast<int>(result.model->nodes.size())) std::abort();
    for (const auto& load : result.model->loads) (void)load.scale(0.5);
    for (const auto& p : result.model->prescribed) {
      if (p.rotation) (void)p.rotation->angle(0.5);
    }
  }
  return 0;
}
