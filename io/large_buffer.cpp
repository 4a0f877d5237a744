#include "io/large_buffer.hpp"

#include <sys/mman.h>

#include <cstdlib>

namespace pw {

namespace {
std::size_t whole_pages(std::size_t bytes) { return (bytes + kLargeBlock - 1) / kLargeBlock * kLargeBlock; }
}  // namespace

void* allocate_large(std::size_t bytes) {
  if (bytes < kLargeBlock) return ::operator new(bytes);
  const std::size_t n = whole_pages(bytes);
  // From the heap (kept there between chunks: cli/main.cpp's mallopt), advised once: memory the
  // heap hands out again keeps its huge pages.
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

}  // namespace pw
