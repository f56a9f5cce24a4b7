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

/// Workers that take chunks of the calling thread's loops. A loop of `count` items is cut into
/// one contiguous part per thread (the caller's is part 0); each part is one 64-bit word,
/// [next item (32 bits) | end (32)], from which a thread claims the next `chunk` items by
/// compare-and-swap. A thread works through its own part first and then takes what is left of
/// the others', so a thread the system does not schedule delays nobody, and on a quiet machine
/// each thread keeps the same items from loop to loop: an element's forces and its nodes' sums
/// stay in the cache of the core that computed them. Handing them from core to core instead
/// (every chunk to whichever thread came first) cost a third of the two-thread speed-up
/// (docs/performance.md, "Threads"). A claim succeeds only on a word of the current loop (a
/// finished loop's words have no item left), whose task and context stay valid until every
/// claimed chunk is done, so a worker that wakes late finds nothing to claim and the caller
/// never waits for a thread that has not started.
class Pool {
 public:
  explicit Pool(int workers) : parts_(static_cast<std::size_t>(workers) + 1) {
    threads_.reserve(workers);
    for (int k = 0; k < workers; ++k) threads_.emplace_back([this, k] { work(k + 1); });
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
    chunk_.store(chunk, std::memory_order_relaxed);
    done_.store(0, std::memory_order_relaxed);
    const auto parts = static_cast<std::uint64_t>(parts_.size());
    for (std::uint64_t p = 0; p < parts; ++p) {
      const std::uint64_t begin = p * static_cast<std::uint64_t>(count) / parts;
      const std::uint64_t end = (p + 1) * static_cast<std::uint64_t>(count) / parts;
      parts_[p].word.store((begin << 32) | end, std::memory_order_release);
    }
    wake_.fetch_add(1);
    // a worker counts itself sleeping before it checks wake_ (both sequentially consistent):
    // either it sees the new value and does not sleep, or it is counted here
    if (sleeping_.load() > 0) wake_sleepers();
    claim_chunks(0);
    for (int k = 0; done_.load(std::memory_order_acquire) < count; ++k) {
      if (k < kSpins)
        pause();
      else
        std::this_thread::yield();  // a worker in its chunk has been descheduled
    }
  }

 private:
  struct alignas(64) Part {  // a cache line each: claims on one part do not slow the others
    std::atomic<std::uint64_t> word{0};
  };

  /// Claims and runs chunks until none is left: the thread's own part `home`, then the others.
  void claim_chunks(int home) {
    const auto parts = static_cast<int>(parts_.size());
    for (int q = 0; q < parts; ++q) {
      std::atomic<std::uint64_t>& word = parts_[static_cast<std::size_t>((home + q) % parts)].word;
      std::uint64_t w = word.load(std::memory_order_acquire);
      for (;;) {
        const auto next = static_cast<std::uint32_t>(w >> 32);
        const auto end = static_cast<std::uint32_t>(w);
        if (next >= end) break;
        const auto chunk = static_cast<std::uint32_t>(chunk_.load(std::memory_order_relaxed));
        const std::uint32_t take = std::min(end - next, chunk);
        if (!word.compare_exchange_weak(w, w + (std::uint64_t{take} << 32),
                                        std::memory_order_acq_rel, std::memory_order_acquire))
          continue;
        // the claim holds the loop open: task_ and context_ are this word's loop's
        task_(context_, static_cast<int>(next), static_cast<int>(next + take));
        done_.fetch_add(static_cast<int>(take), std::memory_order_release);
        w = word.load(std::memory_order_acquire);
      }
    }
  }

  void work(int home) {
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
      claim_chunks(home);
    }
  }

  void wake_sleepers() {
    { const std::lock_guard lock(mutex_); }  // a worker between its check and its wait has waited
    awake_.notify_all();
  }

  std::vector<Part> parts_;  // one per thread, the caller's first
  std::vector<std::thread> threads_;
  std::mutex mutex_;  // sleeping workers: awake_ (std::atomic::wait lost wake-ups in GCC 12)
  std::condition_variable awake_;
  std::atomic<int> chunk_{1};
  std::atomic<int> done_{0};
  std::atomic<unsigned> wake_{0};
  std::atomic<int> sleeping_{0};
  std::atomic<bool> stop_{false};
  Task task_ = nullptr;
  const void* context_ = nullptr;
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
