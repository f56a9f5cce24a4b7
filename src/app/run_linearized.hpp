#pragma once
// `flexdyn run` of the linearized analyses: modal (frequencies and modes, Campbell diagrams of
// spinning models) and buckling (docs/modal.md).

#include <chrono>

#include "flexdyn/io/result_writer.hpp"
#include "flexdyn/io/vtk_writer.hpp"
#include "flexdyn/model/model.hpp"
#include "flexdyn/model/results.hpp"
#include "run.hpp"

namespace flexdyn::app {

using Clock = std::chrono::steady_clock;

/// Wall time since `start`, seconds.
inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

int run_modal(const model::Model& m, const RunOptions& options, io::ResultWriter& writer,
              io::VtkWriter* vtk, model::RunSummary& summary, Clock::time_point start);

int run_buckling(const model::Model& m, const RunOptions& options, io::ResultWriter& writer,
                 io::VtkWriter* vtk, model::RunSummary& summary, Clock::time_point start);

}  // namespace flexdyn::app
