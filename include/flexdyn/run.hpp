#pragma once
// Running a validated model as `flexdyn run` does (MODEL_FORMAT.md, Results): the one entry
// point of the command line, the C++ library and the Python module.

#include <atomic>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "flexdyn/model/model.hpp"

namespace flexdyn {

inline constexpr int kExitOk = 0;
inline constexpr int kExitSolverFailed = 1;
inline constexpr int kExitBadInput = 2;
/// A run stopped by an interrupt (Ctrl-C): 128 + SIGINT, as a shell reports it.
inline constexpr int kExitInterrupted = 130;

/// Where a run is, for progress displays.
struct RunProgress {
  double time = 0.0;      // simulated time (dynamic) or load factor (static)
  double fraction = 0.0;  // of the analysis done, 0..1
  long steps = 0;         // integrator or load steps so far
  double elapsed = 0.0;   // wall seconds since the start
};

struct RunOptions {
  std::string out_dir;      // --out; empty: output.dir, else <stem>_out beside the model
  bool quiet = false;       // --quiet
  bool progress = false;    // a progress line on stderr (a terminal only)
  std::optional<bool> vtk;  // overrides output.vtk when set
  /// --threads: threads of the element and node loops, >= 1 (a smaller value is bad input);
  /// unset: the environment's FLEXDYN_THREADS, else every core. The results are the same bits
  /// for any count (README, "Command line").
  std::optional<int> threads;
  /// Called after steps (at most every 200 ms in dynamics, every load step in statics).
  std::function<void(const RunProgress&)> on_progress;
  /// When it turns true the run stops cleanly after the current step: the rows so far are
  /// written, summary.json says failed and why, and the exit code is kExitInterrupted.
  const std::atomic<bool>* interrupt = nullptr;
};

/// The result directory: --out as given (relative to the working directory); else output.dir
/// relative to the model file's directory; else <model stem>_out beside the model file.
std::filesystem::path result_directory(const model::Model& model, const std::string& out_dir);

struct RunOutcome {
  int exit_code = kExitOk;    // kExitOk, kExitSolverFailed, kExitBadInput or kExitInterrupted
  std::filesystem::path dir;  // where the result files are
  std::string message;        // the summary's message (the reason on failure)
};

/// While it lives, SIGINT (Ctrl-C) and SIGTERM set flag() instead of ending the process, so
/// that a run stops cleanly after its current step; a second SIGINT ends the process as usual.
/// The previous handlers come back when it is destroyed. One at a time, on the main thread.
class InterruptOnSignal {
 public:
  InterruptOnSignal();
  ~InterruptOnSignal();
  InterruptOnSignal(const InterruptOnSignal&) = delete;
  InterruptOnSignal& operator=(const InterruptOnSignal&) = delete;
  const std::atomic<bool>* flag() const;
  bool triggered() const { return flag()->load(); }
  /// Sets the flag as a signal would (a caller's own reason to stop the run).
  void request();
};

/// The checks of a valid model that need its assembled system, made by `flexdyn check` and
/// `run` (exit 2): a dynamic model's free components without inertia. Each "SOURCE: message";
/// empty when there is none.
std::vector<std::string> model_problems(const model::Model& model);

/// The thread count of a run: `requested` when set, else FLEXDYN_THREADS when set, else every
/// core. std::invalid_argument (naming --threads or FLEXDYN_THREADS and what is expected) for a
/// count below 1 or a variable that is not a positive integer.
int resolve_thread_count(std::optional<int> requested);

/// Solves and writes the results into their directory; never throws for solver failures. A bad
/// thread count is bad input (kExitBadInput, nothing written).
RunOutcome run(const model::Model& model, const RunOptions& options);

}  // namespace flexdyn
