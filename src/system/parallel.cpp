#include "parallel.hpp"

#include <pthread.h>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace flexdyn::system::parallel {

namespace {

/// Pauses (~30 ns each) of a worker waiting for work before it sleeps, and of the caller
/// waiting for the last chunks before it yields: the loops of one right-hand side follow each
/// other within microseconds, and longer spinning would take the core from the caller's serial
/// work on a busy machine.
constexpr int kSpins = 1000;

inline void pause() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

/// Workers that take chunks of the calling thread's loops. A loop is published as one 64-bit
/// ticket, [generation (16 bits) | chunk (16) | items left (32)]; a thread claims the top `chunk`
/// items left by compare-and-swap. A claim succeeds only on the current loop's ticket, whose task
/// and context stay valid until every claimed chunk is done, so a worker that wakes late finds
/// nothing to claim and the caller never waits for a thread that has not started.
class Pool {
 public:
  explicit Pool(int workers) {
    threads_.reserve(workers);
    for (int k = 0; k < workers; ++k) threads_.emplace_back([this] { work(); });
  }
  ~Pool() {
    stop_.store(true);
    wake_.fetch_add(1);
    wake_sleepers();
    for (std::thread& t : threads_) t.join();
  }
  Pool(const Pool&) = delete;
  Pool& operator=(const Pool&) = delete;

  int workers() const { return static_cast<int>(threads_.size()); }

  void run(int count, int chunk, Task task, const void* context) {
    task_ = task;
    context_ = context;
    done_.store(0, std::memory_order_relaxed);
    generation_ = (generation_ + 1) & 0xffff;
    ticket_.store((std::uint64_t{generation_} << 48) | (std::uint64_t(chunk & 0xffff) << 32) |
                      std::uint32_t(count),
                  std::memory_order_release);
    wake_.fetch_add(1);
    // a worker counts itself sleeping before it checks wake_ (both sequentially consistent):
    // either it sees the new value and does not sleep, or it is counted here
    if (sleeping_.load() > 0) wake_sleepers();
    claim_chunks();
    for (int k = 0; done_.load(std::memory_order_acquire) < count; ++k) {
      if (k < kSpins)
        pause();
      else
        std::this_thread::yield();  // a worker in its chunk has been descheduled
    }
  }

 private:
  /// Claims and runs chunks until none is left: the items counted down from the top.
  void claim_chunks() {
    std::uint64_t t = ticket_.load(std::memory_order_acquire);
    for (;;) {
      const auto left = static_cast<std::uint32_t>(t);
      if (left == 0) return;
      const std::uint32_t take = std::min<std::uint32_t>(left, (t >> 32) & 0xffff);
      if (!ticket_.compare_exchange_weak(t, t - take, std::memory_order_acq_rel,
                                         std::memory_order_acquire))
        continue;
      // the claim holds the loop open: task_ and context_ are this ticket's
      task_(context_, static_cast<int>(left - take), static_cast<int>(left));
      done_.fetch_add(static_cast<int>(take), std::memory_order_release);
      t = ticket_.load(std::memory_order_acquire);
    }
  }

  void work() {
    unsigned seen = wake_.load();
    for (;;) {
      unsigned now = wake_.load();
      for (int k = 0; now == seen && k < kSpins; ++k) {
        pause();
        now = wake_.load();
      }
      if (now == seen) {
        // stop_ too: a worker that starts after the pool's end has begun saw its last wake_
        std::unique_lock lock(mutex_);
        sleeping_.fetch_add(1);
        awake_.wait(lock, [&] { return wake_.load() != seen || stop_.load(); });
        sleeping_.fetch_sub(1);
        now = wake_.load();
      }
      seen = now;
      if (stop_.load()) return;
      claim_chunks();
    }
  }

  void wake_sleepers() {
    { const std::lock_guard lock(mutex_); }  // a worker between its check and its wait has waited
    awake_.notify_all();
  }

  std::vector<std::thread> threads_;
  std::mutex mutex_;  // sleeping workers: awake_ (std::atomic::wait lost wake-ups in GCC 12)
  std::condition_variable awake_;
  std::atomic<std::uint64_t> ticket_{0};
  std::atomic<int> done_{0};
  std::atomic<unsigned> wake_{0};
  std::atomic<int> sleeping_{0};
  std::atomic<bool> stop_{false};
  Task task_ = nullptr;
  const void* context_ = nullptr;
  unsigned generation_ = 0;  // written by the calling thread only
};

/// The calling thread's pool; joined when the thread ends.
thread_local std::unique_ptr<Pool> t_pool;

/// A forked child has the calling thread but none of its workers: it starts a new pool (the
/// old one is left, its threads are not there to join).
void forget_pool_in_child() {
  (void)t_pool.release();
}

Pool& pool_of(int workers) {
  static std::once_flag registered;
  std::call_once(registered, [] { pthread_atfork(nullptr, nullptr, forget_pool_in_child); });
  if (!t_pool || t_pool->workers() != workers) {
    t_pool.reset();
    t_pool = std::make_unique<Pool>(workers);
  }
  return *t_pool;
}

}  // namespace

void run_chunks(int count, int chunk, Task task, const void* context) {
  pool_of(thread_count() - 1).run(count, chunk, task, context);
}

}  // namespace flexdyn::system::parallel
