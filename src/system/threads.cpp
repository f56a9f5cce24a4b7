#include "flexdyn/system/threads.hpp"

#include <sched.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <stdexcept>
#include <thread>

namespace flexdyn::system {

namespace {

/// The calling thread's count; 0: not set, every core. Per thread, so that two analyses run
/// from two threads keep their own.
thread_local int t_threads = 0;

/// Chunks carry their size in 16 bits (src/system/parallel.cpp); far more threads than any
/// machine's cores only oversubscribe it.
constexpr int kMaxThreads = 1024;

}  // namespace

int thread_count() {
  return t_threads > 0 ? t_threads : available_cores();
}

void set_thread_count(int threads) {
  if (threads < 1 || threads > kMaxThreads)
    throw std::invalid_argument("thread count " + std::to_string(threads) +
                                "; expected a positive integer up to " +
                                std::to_string(kMaxThreads));
  t_threads = threads;
}

int available_cores() {
  // the cores this process may run on (taskset, cgroups' cpusets), else all of the machine's
  static const int cores = [] {
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
    return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  }();
  return cores;
}

int parse_thread_count(const std::string& text, const std::string& source) {
  int value = 0;
  const char* first = text.data();
  const char* last = first + text.size();
  // digits only: from_chars would take a leading '-', and " 2" or "+2" are not what is meant
  const bool digits_only = !text.empty() && std::isdigit(static_cast<unsigned char>(text[0]));
  const auto [end, error] = std::from_chars(first, last, value);
  if (!digits_only || error != std::errc() || end != last || value < 1 || value > kMaxThreads)
    throw std::invalid_argument(source + " '" + text +
                                "' is not a thread count; expected a positive integer (1, 2, "
                                "...; at most " +
                                std::to_string(kMaxThreads) + ")");
  return value;
}

}  // namespace flexdyn::system
