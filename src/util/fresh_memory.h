#pragma once
// Internal to the library: fresh memory, i.e. arrays a short process fills once. Fresh
// memory faulted in by 4 KiB pages costs far more than filling it, and by 2 MiB pages far
// less than by 4 KiB ones, so a one-shot render of a big model is bound by its page
// faults unless its big arrays get transparent huge pages.

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <vector>


namespace fastshade::detail {

// Asks for transparent huge pages (2 MiB) on the whole 2 MiB pages inside
// [p, p + bytes), which must not have been touched yet to profit. A hint only: without
// THP (or below 4 MiB) nothing happens. The head and tail of a block that malloc did not
// align stay on 4 KiB pages (the command's operator new aligns big blocks:
// tools/fastshade/huge_pages.cc).
inline void AdviseHugePages(void* p, size_t bytes) {
  constexpr uintptr_t kHuge = uintptr_t{2} << 20;
  // Below two huge pages the aligned part is at most one: not worth a system call.
  if (p == nullptr || bytes < 2 * kHuge) return;
  const uintptr_t lo = (reinterpret_cast<uintptr_t>(p) + kHuge - 1) & ~(kHuge - 1);
  const uintptr_t hi = (reinterpret_cast<uintptr_t>(p) + bytes) & ~(kHuge - 1);
  if (hi > lo) ::madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
}

// v.resize(n) for a vector about to be filled, with its fresh memory advised first: a
// big output array on small pages takes longer to fault in than to fill.
template <class T>
void ResizeFresh(std::vector<T>& v, size_t n, const T& value = T()) {
  v.clear();
  v.reserve(n);
  AdviseHugePages(v.data(), n * sizeof(T));
  v.resize(n, value);
}

// v.reserve(n), advising the fresh part when it allocates.
template <class T>
void ReserveFresh(std::vector<T>& v, size_t n) {
  if (n <= v.capacity()) return;
  v.reserve(n);
  AdviseHugePages(v.data(), n * sizeof(T));
}

}  // namespace fastshade::detail
