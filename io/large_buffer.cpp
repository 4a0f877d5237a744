#include "io/large_buffer.hpp"

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <mutex>

namespace pw {

namespace {
std::size_t whole_pages(std::size_t bytes) { return (bytes + kLargeBlock - 1) / kLargeBlock * kLargeBlock; }

std::mutex g_heap_mutex;
std::uintptr_t g_heap_advised = 0;  // the heap is advised up to here (0: not configured)

std::atomic<bool> g_heap_configured{false};  // configure_heap advised the heap

std::uintptr_t heap_end() { return reinterpret_cast<std::uintptr_t>(::sbrk(0)); }
}  // namespace

void* allocate_large(std::size_t bytes) {
  if (bytes < kLargeBlock) return ::operator new(bytes);
  // In a heap configure_heap advised, as it comes (blocks side by side share their huge pages);
  // else 2 MiB-aligned whole pages advised here. Both from the heap (kept there between chunks),
  // so memory the heap hands out again keeps its huge pages.
  if (g_heap_configured.load(std::memory_order_relaxed)) {
    void* p = std::malloc(bytes);
    if (!p) throw std::bad_alloc();
    return p;
  }
  const std::size_t n = whole_pages(bytes);
  void* p = std::aligned_alloc(kLargeBlock, n);
  if (!p) throw std::bad_alloc();
  ::madvise(p, n, MADV_HUGEPAGE);  // advice only: no huge pages is no error
  return p;
}

void free_large(void* p, std::size_t bytes) noexcept {
  if (!p) return;
  if (bytes < kLargeBlock)
    ::operator delete(p);
  else
    std::free(p);
}

void advise_heap_huge_pages() {
  std::lock_guard lock(g_heap_mutex);
  if (g_heap_advised == 0) return;
  const std::uintptr_t end = heap_end() / kLargeBlock * kLargeBlock;  // whole huge pages
  if (end <= g_heap_advised) return;
  ::madvise(reinterpret_cast<void*>(g_heap_advised), end - g_heap_advised, MADV_HUGEPAGE);  // advice only
  g_heap_advised = end;
}

void configure_heap(std::size_t reserve_bytes) {
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  mallopt(M_TOP_PAD, int(reserve_bytes));
  // A block larger than the heap's top makes it grow by reserve_bytes more; the heap from that
  // block on is advised (its start, faulted in already, keeps its pages).
  constexpr std::size_t kProbe = std::size_t(1) << 20;
  void* p = std::malloc(kProbe);
  if (!p) return;
  const std::uintptr_t a = reinterpret_cast<std::uintptr_t>(p), end = heap_end();
  if (a + kProbe <= end && end - a <= reserve_bytes + 2 * kProbe + kLargeBlock) {  // glibc's brk heap
    {
      std::lock_guard lock(g_heap_mutex);
      g_heap_advised = (a + kLargeBlock - 1) / kLargeBlock * kLargeBlock;
    }
    advise_heap_huge_pages();
    g_heap_configured.store(true, std::memory_order_relaxed);
  }
  std::free(p);
}

void share_one_heap() {
  if (g_heap_configured.load(std::memory_order_relaxed)) mallopt(M_ARENA_MAX, 1);
}

}  // namespace pw
