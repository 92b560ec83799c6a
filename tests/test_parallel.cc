// The parallel loops (src/util/parallel.h): the layer in whatever backend this build
// uses, and the std::thread backend directly, so the release suite checks the backend
// the TSan build renders with (docs/ROBUSTNESS.md).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "util/parallel.h"

namespace fastshade::parallel {
namespace {

using detail::RangeFn;
using detail::StdForRanges;
using detail::StdMaxConcurrency;
using detail::StdThreadLimit;

// Each index once: every slot is written by one piece only (TSan would report two).
TEST(StdBackend, EveryIndexOnceInPiecesOfTheGrain) {
  for (int threads : {1, 2, 3, 8}) {
    const StdThreadLimit limit(threads);
    for (size_t n : {0, 1, 7, 64, 1000}) {
      for (size_t grain : {0, 1, 3, 64, 5000}) {
        std::vector<int> seen(n + 10, 0);
        StdForRanges(10, 10 + n, grain, RangeFn([&](size_t lo, size_t hi) {
                       const size_t g = std::max<size_t>(grain, 1);
                       EXPECT_EQ((lo - 10) % g, 0u);
                       EXPECT_TRUE(hi - lo == g || hi == 10 + n) << lo << " " << hi;
                       for (size_t i = lo; i < hi; ++i) ++seen[i];
                     }));
        for (size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], i >= 10 ? 1 : 0) << i;
      }
    }
  }
}

TEST(StdBackend, ThreadLimitIsScopedAndInheritedByHelpers) {
  const int all = StdMaxConcurrency();
  EXPECT_GE(all, 1);
  {
    const StdThreadLimit three(3);
    EXPECT_EQ(StdMaxConcurrency(), 3);
    std::atomic<int> wrong{0};
    StdForRanges(0, 100, 1, RangeFn([&](size_t, size_t) {
                   if (StdMaxConcurrency() != 3) ++wrong;
                 }));
    EXPECT_EQ(wrong.load(), 0);
    {
      const StdThreadLimit zero(0);
      EXPECT_EQ(StdMaxConcurrency(), 1);
    }
    EXPECT_EQ(StdMaxConcurrency(), 3);
  }
  EXPECT_EQ(StdMaxConcurrency(), all);
}

// With a limit of 2 the loop really runs on two threads: piece 0 waits (bounded) until a
// second thread, whichever took piece 0, has taken a piece too.
TEST(StdBackend, UsesTheHelperThreads) {
  const StdThreadLimit two(2);
  std::mutex mutex;
  std::set<std::thread::id> ids;
  auto seen = [&] {
    const std::lock_guard<std::mutex> lock(mutex);
    return ids.size();
  };
  StdForRanges(0, 64, 1, RangeFn([&](size_t lo, size_t) {
                 {
                   const std::lock_guard<std::mutex> lock(mutex);
                   ids.insert(std::this_thread::get_id());
                 }
                 if (lo == 0) {
                   const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
                   while (seen() < 2 && std::chrono::steady_clock::now() < deadline) std::this_thread::yield();
                 }
               }));
  EXPECT_EQ(ids.size(), 2u);
}

TEST(StdBackend, FirstExceptionIsRethrownAfterTheJoin) {
  const StdThreadLimit four(4);
  std::atomic<int> done{0};
  EXPECT_THROW(StdForRanges(0, 1000, 1, RangeFn([&](size_t lo, size_t) {
                              if (lo == 5) throw std::runtime_error("piece 5");
                              ++done;
                            })),
               std::runtime_error);
  EXPECT_LT(done.load(), 1000);
  // The loop's threads are gone and the next loop works.
  std::atomic<int> count{0};
  StdForRanges(0, 100, 1, RangeFn([&](size_t, size_t) { ++count; }));
  EXPECT_EQ(count.load(), 100);
}

TEST(StdBackend, NestedLoops) {
  const StdThreadLimit two(2);
  std::vector<std::vector<int>> seen(8, std::vector<int>(50, 0));
  StdForRanges(0, 8, 1, RangeFn([&](size_t i, size_t) {
                 StdForRanges(0, 50, 4, RangeFn([&](size_t lo, size_t hi) {
                                for (size_t j = lo; j < hi; ++j) ++seen[i][j];
                              }));
               }));
  for (const auto& row : seen)
    for (int s : row) EXPECT_EQ(s, 1);
}

// The layer as this build uses it (oneTBB, or std::thread in the tsan preset).
TEST(Parallel, ForAndForRangesCoverEveryIndexOnce) {
  for (int threads : {1, 2, 3}) {
    WithThreads(threads, [&] {
      EXPECT_EQ(MaxConcurrency(), threads);
      std::vector<int> seen(5000, 0);
      For(0, 5000, [&](int i) { ++seen[size_t(i)]; });
      ForRanges(0, 5000, 64, [&](size_t lo, size_t hi) {
        for (size_t i = lo; i < hi; ++i) ++seen[i];
      });
      for (int s : seen) EXPECT_EQ(s, 2);
      For(size_t{3}, size_t{3}, [&](size_t) { ADD_FAILURE() << "empty range"; });
    });
  }
}

}  // namespace
}  // namespace fastshade::parallel
