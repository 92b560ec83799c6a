#pragma once
// Internal to the library: every parallel loop of fastshade goes through this layer.
//
// Why a layer over oneTBB: Debian's oneTBB is not built with ThreadSanitizer, so under
// TSan the synchronization inside libtbb is invisible (a tbb::parallel_for's join is an
// acquire inside the library) and every result read after a loop is reported as a race.
// Built with FASTSHADE_STD_THREADS (the tsan preset), the loops run on std::thread
// instead: thread creation and join are pthread calls TSan fully intercepts, so it sees
// every synchronization between fastshade's own threads and reports only real races in
// our code. The default build uses oneTBB. See docs/ROBUSTNESS.md.
//
// The backend changes only which thread runs which index: no caller depends on the
// partition or on the thread, so the output is the same bytes with either backend and at
// every thread count. The std backend (detail::StdForRanges, detail::StdWithThreads) is
// compiled into every build, so the release tests check it too (tests/test_render.cc).

#include <algorithm>
#include <cstddef>
#include <utility>

#if !FASTSHADE_STD_THREADS
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif

namespace fastshade::parallel {

namespace detail {

// A non-owning reference to a callable void(size_t lo, size_t hi): the std backend's
// entry point is not a template, so <thread> stays out of this header.
class RangeFn {
 public:
  template <class F>
  explicit RangeFn(const F& f)
      : object_(&f),
        call_([](const void* o, size_t lo, size_t hi) { (*static_cast<const F*>(o))(lo, hi); }) {}
  void operator()(size_t lo, size_t hi) const { call_(object_, lo, hi); }

 private:
  const void* object_;
  void (*call_)(const void*, size_t, size_t);
};

// The std::thread backend. StdForRanges calls fn(lo, hi) for the pieces [lo, hi) of
// [begin, end), `grain` indices each (the last one shorter), handed out one at a time to
// the caller and StdMaxConcurrency() - 1 threads started for this loop and joined before
// it returns. The first exception a piece throws is rethrown after the join; the pieces
// not yet started are then skipped.
void StdForRanges(size_t begin, size_t end, size_t grain, RangeFn fn);
// The enclosing StdWithThreads' count on this thread (the helpers of a loop inherit it),
// else the CPUs this process may run on.
int StdMaxConcurrency();
// Sets this thread's count to max(threads, 1) until the object is destroyed.
class StdThreadLimit {
 public:
  explicit StdThreadLimit(int threads);
  ~StdThreadLimit();
  StdThreadLimit(const StdThreadLimit&) = delete;
  StdThreadLimit& operator=(const StdThreadLimit&) = delete;

 private:
  int previous_;
};

}  // namespace detail

// The threads a loop started here may use, the caller included: the enclosing
// WithThreads' count, else every core.
inline int MaxConcurrency() {
#if FASTSHADE_STD_THREADS
  return detail::StdMaxConcurrency();
#else
  return tbb::this_task_arena::max_concurrency();
#endif
}

// Runs fn() on the calling thread with the loops inside it limited to `threads` threads
// (a tbb::task_arena of that size by default).
template <class Fn>
void WithThreads(int threads, Fn&& fn) {
#if FASTSHADE_STD_THREADS
  const detail::StdThreadLimit limit(threads);
  std::forward<Fn>(fn)();
#else
  tbb::task_arena arena(std::max(threads, 1));
  arena.execute(std::forward<Fn>(fn));
#endif
}

// body(lo, hi) for subranges [lo, hi) covering [begin, end), in any order and on any of
// MaxConcurrency() threads; returns when every one is done. `grain` is the size worth a
// task (tbb::blocked_range's grain size: oneTBB may hand out larger subranges, the std
// backend hands out exactly `grain`); a body must not depend on the subranges.
template <class Body>
void ForRanges(size_t begin, size_t end, size_t grain, const Body& body) {
#if FASTSHADE_STD_THREADS
  detail::StdForRanges(begin, end, grain, detail::RangeFn(body));
#else
  tbb::parallel_for(tbb::blocked_range<size_t>(begin, end, std::max<size_t>(grain, 1)),
                    [&](const tbb::blocked_range<size_t>& r) { body(r.begin(), r.end()); });
#endif
}

// body(i) for every i in [begin, end), in any order and on any of MaxConcurrency()
// threads; returns when every one is done.
template <class Index, class Body>
void For(Index begin, Index end, const Body& body) {
#if FASTSHADE_STD_THREADS
  if (!(begin < end)) return;
  detail::StdForRanges(0, static_cast<size_t>(end - begin), 1,
                       detail::RangeFn([&](size_t lo, size_t hi) {
                         for (size_t i = lo; i < hi; ++i)
                           body(static_cast<Index>(begin + static_cast<Index>(i)));
                       }));
#else
  tbb::parallel_for(begin, end, body);
#endif
}

// Starts the default pool's worker threads and returns once they are asked for: the
// first parallel loop of a process otherwise starts them itself, on the thread that
// runs it, and waits while oneTBB loads libtbbmalloc, looks for libirml in some 25
// directories and creates its threads. Called on a thread of its own at program start,
// that overlaps the program's first sequential work (fastshade::StartWorkerThreads).
// Nothing to do for the std backend, which starts threads per loop.
void StartPool();

}  // namespace fastshade::parallel
