// pipewalker/io/large_buffer.hpp — memory for large arrays that are filled, then refilled
// (a chunk's stacked steps, simulated in place).
//
// Two things an ordinary std::vector does that such arrays do not need:
//  - resize writes zeros that the next pass overwrites: LargeBufferAllocator default-initialises
//    (no zeros written);
//  - the first touch of fresh memory faults once per 4 KiB page, and on virtual machines a fault
//    costs about 10 us (a sweep of every trajectory faulted 15,000 times in the steps alone):
//    blocks of kLargeBlock bytes or more are in transparent huge pages (madvise MADV_HUGEPAGE),
//    one fault per 2 MiB: the heap's, once configure_heap advised it, else 2 MiB-aligned whole
//    pages advised for each block. Where the kernel has no transparent huge pages (or "never"),
//    the advice is ignored and they are ordinary memory.
#pragma once

#include <cstddef>
#include <new>
#include <utility>
#include <vector>

namespace pw {

inline constexpr std::size_t kLargeBlock = std::size_t(2) << 20;  // 2 MiB: one huge page

// `bytes` of memory (throws std::bad_alloc): from operator new below kLargeBlock, else from the
// heap configure_heap advised (or 2 MiB-aligned whole pages advised as huge, where it did not).
// free_large takes back what allocate_large gave, with the same `bytes`.
void* allocate_large(std::size_t bytes);
void free_large(void* p, std::size_t bytes) noexcept;

// The process's heap (glibc malloc), set once at the start of a program, before its threads:
//  - freed memory stays in the heap (no trimming below 512 MiB, blocks below 64 MiB from the
//    heap, not mmap): the MBs a chunk's trajectories take are allocated and freed every chunk,
//    and memory given back to the OS faults in again;
//  - the heap grows `reserve_bytes` at a time (M_TOP_PAD), and what it spans is advised as
//    transparent huge pages, as glibc.malloc.hugetlb=1 does (a tunable only the environment
//    sets): on a virtual machine a 4 KiB fault costs about 10 us, 2.4 ms a MiB of memory touched
//    for the first time, a huge page far less when the host backs it already.
// Does nothing where malloc is not glibc's brk heap (a sanitizer's allocator: the first block
// is not within the heap's end).
void configure_heap(std::size_t reserve_bytes = std::size_t(256) << 20);
// Advises as huge pages the heap the last call or configure_heap did not (the heap grew since):
// cheap, for a loop to call every round. Thread-safe.
void advise_heap_huge_pages();
// After configure_heap (else nothing), before the program's threads first allocate: every thread
// allocates from that one heap (M_ARENA_MAX 1), not an arena of its own that nobody advised, so
// what one thread frees another reuses. For a run whose workers allocate MBs a chunk (every
// trajectory compressed: 5,700 pages touched for the first time against 1,500); not for the
// others, whose many threads would then share one lock on a node of many cores.
void share_one_heap();

template <class T>
struct LargeBufferAllocator {
  using value_type = T;
  LargeBufferAllocator() = default;
  template <class U>
  LargeBufferAllocator(const LargeBufferAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    if (n > std::size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
    return static_cast<T*>(allocate_large(n * sizeof(T)));
  }
  void deallocate(T* p, std::size_t n) noexcept { free_large(p, n * sizeof(T)); }
  template <class U>
  void construct(U* p) noexcept {  // resize: new values unset
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... A>
  void construct(U* p, A&&... a) {
    ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
  }
  template <class U>
  bool operator==(const LargeBufferAllocator<U>&) const noexcept { return true; }
};

// A large array whose resize leaves new values unset, for arrays whose every value is written next.
template <class T>
using LargeBuffer = std::vector<T, LargeBufferAllocator<T>>;

}  // namespace pw
