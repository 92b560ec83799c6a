// The command's operator new: blocks of 256 KiB and more come from their own mappings,
// aligned to 2 MiB and rounded up to whole 2 MiB pages, with MADV_HUGEPAGE; smaller ones
// from malloc as usual. (From 256 KiB, one 2 MiB page is cheaper to fault in than the
// block's 64 or more small pages; the cost is resident memory, at most 2 MiB a block.)
// Why: `fastshade render` is a short process, and every big array it has (the model
// file's mesh, the weld's tables, the renderer's vertex streams, setup records and bins)
// is fresh memory touched once. Faulting in fresh memory by 4 KiB pages costs many times
// what it costs by 2 MiB pages; glibc's malloc puts big blocks at addresses 2 MiB pages
// cannot cover whole, so even with transparent huge pages the head and tail of each
// block, up to 4 MiB, would be faulted in by 4 KiB pages. Nothing changes the
// output: memory is only placed differently. The library does not do this (replacing
// operator new is the program's choice, not a library's); it advises the fresh buffers
// it owns (detail::ResizeFresh). Under ASan and TSan their own allocators stay in charge.

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define FASTSHADE_SANITIZED_ALLOCATOR 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define FASTSHADE_SANITIZED_ALLOCATOR 1
#endif

#if !defined(FASTSHADE_SANITIZED_ALLOCATOR)

#include <sys/mman.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>

namespace {

constexpr size_t kHugePage = size_t{2} << 20;
constexpr size_t kBigFrom = size_t{256} << 10;

// The live big blocks: start address and mapped length. A delete looks here only for
// 2 MiB-aligned pointers (malloc's are 16 bytes past a chunk header, so almost never),
// scanning at most kSlots entries; a full table sends new blocks to malloc instead.
constexpr size_t kSlots = 1024;
struct BigBlock {
  std::atomic<uintptr_t> start{0};
  size_t length = 0;
};
BigBlock gBlocks[kSlots];

void* NewBig(size_t size) {
  const size_t length = (size + kHugePage - 1) & ~(kHugePage - 1);
  void* mapped = ::mmap(nullptr, length + kHugePage, PROT_READ | PROT_WRITE,
                        MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (mapped == MAP_FAILED) return nullptr;
  const auto base = reinterpret_cast<uintptr_t>(mapped);
  const uintptr_t start = (base + kHugePage - 1) & ~(kHugePage - 1);
  // Trim the slack on both sides, so that the block is whole 2 MiB pages.
  if (start > base) ::munmap(mapped, start - base);
  if (base + kHugePage > start) ::munmap(reinterpret_cast<void*>(start + length), base + kHugePage - start);
  ::madvise(reinterpret_cast<void*>(start), length, MADV_HUGEPAGE);
  for (BigBlock& block : gBlocks) {
    uintptr_t expected = 0;
    if (block.start.load(std::memory_order_relaxed) == 0 &&
        block.start.compare_exchange_strong(expected, start, std::memory_order_acq_rel)) {
      block.length = length;
      return reinterpret_cast<void*>(start);
    }
  }
  ::munmap(reinterpret_cast<void*>(start), length);
  return nullptr;
}

// True when p was a big block (now unmapped).
bool DeleteBig(void* p) {
  const auto start = reinterpret_cast<uintptr_t>(p);
  if ((start & (kHugePage - 1)) != 0) return false;
  for (BigBlock& block : gBlocks) {
    if (block.start.load(std::memory_order_acquire) == start) {
      const size_t length = block.length;
      block.start.store(0, std::memory_order_release);
      ::munmap(p, length);
      return true;
    }
  }
  return false;
}

void* Allocate(size_t size) noexcept {
  if (size >= kBigFrom) {
    if (void* p = NewBig(size)) return p;
  }
  return std::malloc(size == 0 ? 1 : size);
}

void Release(void* p) noexcept {
  if (p != nullptr && !DeleteBig(p)) std::free(p);
}

}  // namespace

void* operator new(size_t size) {
  if (void* p = Allocate(size)) return p;
  throw std::bad_alloc();
}
void* operator new[](size_t size) {
  if (void* p = Allocate(size)) return p;
  throw std::bad_alloc();
}
void* operator new(size_t size, const std::nothrow_t&) noexcept { return Allocate(size); }
void* operator new[](size_t size, const std::nothrow_t&) noexcept { return Allocate(size); }
void operator delete(void* p) noexcept { Release(p); }
void operator delete[](void* p) noexcept { Release(p); }
void operator delete(void* p, size_t) noexcept { Release(p); }
void operator delete[](void* p, size_t) noexcept { Release(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { Release(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { Release(p); }

#endif
