#!/usr/bin/env bash
# The sanitizer runs of CI (docs/ROBUSTNESS.md):
#   bash scripts/sanitize.sh asan   # the whole test suite under ASan+UBSan (preset asan)
#   bash scripts/sanitize.sh tsan   # the multithreaded tests under TSan (preset tsan: the
#                                   # parallel loops on std::thread, which TSan fully sees)
#   bash scripts/sanitize.sh        # both
# Build directories: build/asan and build/tsan (override with ASAN_BUILD_DIR, TSAN_BUILD_DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
what="${1:-all}"
jobs="$(nproc)"

if [ "$what" = asan ] || [ "$what" = all ]; then
  dir="${ASAN_BUILD_DIR:-build/asan}"
  cmake --preset asan -B "$dir" >/dev/null
  cmake --build "$dir" -j"$jobs"
  # LeakSanitizer stays on: the test processes must not leak.
  ASAN_OPTIONS="abort_on_error=1:detect_stack_use_after_return=1" UBSAN_OPTIONS="print_stacktrace=1" \
    ctest --test-dir "$dir" --output-on-failure -j"$jobs"
fi

if [ "$what" = tsan ] || [ "$what" = all ]; then
  dir="${TSAN_BUILD_DIR:-build/tsan}"
  cmake --preset tsan -B "$dir" >/dev/null
  # The preset's FASTSHADE_STD_THREADS runs every parallel loop on std::thread: oneTBB
  # from Debian is not instrumented, and TSan would report every result read after a
  # tbb::parallel_for (docs/ROBUSTNESS.md). Refuse a build without it.
  grep -q '^FASTSHADE_STD_THREADS:BOOL=ON$' "$dir/CMakeCache.txt" ||
    { echo "sanitize.sh tsan: $dir is not configured with FASTSHADE_STD_THREADS=ON" >&2; exit 1; }
  # Only what the TSan run needs: the library and the multithreaded tests.
  cmake --build "$dir" -j"$jobs" --target test_parallel test_render test_methods test_robustness test_loaders \
    test_phong_methods test_highlights
  export TSAN_OPTIONS="suppressions=$PWD/tests/tsan.supp halt_on_error=1 second_deadlock_stack=1 report_signal_unsafe=0"
  # test_parallel: the loop layer itself (every index once, limits, exceptions, nesting);
  # test_render: the whole pipeline at the default thread count; test_methods: every method
  # of the registry under every option set at 1, 2, 3 and 8 threads (the same bytes), and
  # its fallbacks; test_robustness: the hard cases at 2 threads;
  # test_loaders: the parallel weld and smoothing of the binary STL reader and
  # ComputeSmoothNormals (1 to 64 chunks); test_phong_methods and test_highlights: the
  # Phong methods' per-tile cells and the highlight splitting at 2 threads, with their
  # thread-count tests.
  "$dir/tests/test_parallel"
  "$dir/tests/test_render"
  "$dir/tests/test_methods" --gtest_filter='MethodThreads.*:Registry.*'
  "$dir/tests/test_robustness" --gtest_filter='Robustness.*:Limits.*'
  "$dir/tests/test_loaders" --gtest_filter='BinaryStl.*:WeldCorners.*:ComputeSmoothNormals.*'
  "$dir/tests/test_phong_methods"
  "$dir/tests/test_highlights"
fi
