// The std::thread backend of the parallel loops (parallel.h), for ThreadSanitizer builds.
// It favours being obviously correct over speed: a loop starts its helper threads and
// joins them before it returns, so its only synchronization is pthread_create and
// pthread_join (both seen by TSan), and the index counter is the only shared state.
#include "util/parallel.h"

#include <sched.h>

#include <atomic>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace fastshade::parallel::detail {

namespace {

// 0: no StdWithThreads around this thread's current code.
thread_local int tLimit = 0;

// What oneTBB takes as its default too: the CPUs in this process's affinity mask.
int ProcessCpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

}  // namespace

int StdMaxConcurrency() {
  static const int cpus = ProcessCpus();
  return tLimit > 0 ? tLimit : cpus;
}

StdThreadLimit::StdThreadLimit(int threads) : previous_(tLimit) { tLimit = std::max(threads, 1); }
StdThreadLimit::~StdThreadLimit() { tLimit = previous_; }

void StdForRanges(size_t begin, size_t end, size_t grain, RangeFn fn) {
  if (begin >= end) return;
  grain = std::max<size_t>(grain, 1);
  const size_t pieces = (end - begin - 1) / grain + 1;
  const size_t threads = std::min(static_cast<size_t>(StdMaxConcurrency()), pieces);

  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex errorMutex;
  std::exception_ptr error;
  // Relaxed is enough: the data the pieces read and write is ordered by thread start and
  // join; the counter only has to give each piece out once.
  auto work = [&] {
    while (!failed.load(std::memory_order_relaxed)) {
      const size_t p = next.fetch_add(1, std::memory_order_relaxed);
      if (p >= pieces) return;
      const size_t lo = begin + p * grain;
      const size_t hi = lo + std::min(grain, end - lo);
      try {
        fn(lo, hi);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(errorMutex);
        if (!error) error = std::current_exception();
        failed.store(true, std::memory_order_relaxed);
      }
    }
  };

  const int limit = tLimit;  // nested loops in the helpers see the same count
  std::vector<std::thread> helpers;
  helpers.reserve(threads - 1);
  try {
    for (size_t t = 1; t < threads; ++t) {
      helpers.emplace_back([&work, limit] {
        tLimit = limit;
        work();
      });
    }
  } catch (const std::system_error&) {
    // No more threads to be had: the ones started and the caller do the work.
  }
  work();
  for (std::thread& helper : helpers) helper.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace fastshade::parallel::detail

namespace fastshade::parallel {

void StartPool() {
#if !FASTSHADE_STD_THREADS
  // A loop with an iteration for every thread the pool may have: entering it initializes
  // the scheduler and requests the workers.
  For(0, MaxConcurrency(), [](int) {});
#endif
}

}  // namespace fastshade::parallel
