// io/large_buffer: the heap configure_heap and share_one_heap set up (one heap for every thread,
// advised as transparent huge pages, grown and advised again), read back from /proc/self/smaps. A binary of
// its own: configure_heap sets the malloc of the whole process.
#include "io/large_buffer.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

namespace pw {
namespace {

// The VmFlags of the mapping holding `p` (empty if none does).
std::string vm_flags_at(const void* p) {
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    unsigned long lo = 0, hi = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> lo >> dash >> hi && dash == '-' && line.find(':') > line.find(' ')) {
      inside = lo <= a && a < hi;
      continue;
    }
    if (inside && line.rfind("VmFlags:", 0) == 0) return line.substr(8) + " ";
  }
  return "";
}

bool has_huge_page_advice(const void* p) { return vm_flags_at(p).find(" hg ") != std::string::npos; }

TEST(Heap, OneHeapForEveryThreadAdvisedAsHugePagesAndAdvisedAgainWhenItGrows) {
  if (!std::filesystem::exists("/sys/kernel/mm/transparent_hugepage/enabled"))
    GTEST_SKIP() << "this kernel has no transparent huge pages (/sys/kernel/mm/transparent_hugepage)";
  constexpr std::size_t kMiB = std::size_t(1) << 20;
  configure_heap(16 * kMiB);
  share_one_heap();
  // a block of the main thread: in the advised heap
  auto* a = static_cast<unsigned char*>(std::malloc(8 * kMiB));
  ASSERT_NE(a, nullptr);
  std::memset(a, 1, 8 * kMiB);
  EXPECT_TRUE(has_huge_page_advice(a + 4 * kMiB)) << vm_flags_at(a + 4 * kMiB);
  EXPECT_LE(reinterpret_cast<std::uintptr_t>(a + 8 * kMiB), reinterpret_cast<std::uintptr_t>(::sbrk(0)));
  // another thread's block: the same heap (no arena of its own)
  unsigned char* b = nullptr;
  std::thread([&] {
    b = static_cast<unsigned char*>(std::malloc(4 * kMiB));
    if (b) std::memset(b, 2, 4 * kMiB);
  }).join();
  ASSERT_NE(b, nullptr);
  EXPECT_LE(reinterpret_cast<std::uintptr_t>(b + 4 * kMiB), reinterpret_cast<std::uintptr_t>(::sbrk(0)));
  EXPECT_TRUE(has_huge_page_advice(b + 2 * kMiB)) << vm_flags_at(b + 2 * kMiB);
  // beyond the reserve: the heap grows, and the next advice covers the new part
  auto* c = static_cast<unsigned char*>(std::malloc(40 * kMiB));
  ASSERT_NE(c, nullptr);
  EXPECT_LE(reinterpret_cast<std::uintptr_t>(c + 40 * kMiB), reinterpret_cast<std::uintptr_t>(::sbrk(0)))
      << "a 40 MiB block from the heap, not mmap";
  EXPECT_FALSE(has_huge_page_advice(c + 30 * kMiB)) << "not advised before advise_heap_huge_pages";
  advise_heap_huge_pages();
  EXPECT_TRUE(has_huge_page_advice(c + 30 * kMiB)) << vm_flags_at(c + 30 * kMiB);
  std::memset(c, 3, 40 * kMiB);
  EXPECT_EQ(a[0], 1);
  EXPECT_EQ(b[0], 2);
  // a large buffer: from the advised heap as it comes (not 2 MiB-aligned blocks of its own)
  LargeBuffer<double> big(std::size_t(3) << 20);  // 24 MiB, values unset
  std::fill(big.begin(), big.end(), 1.5);
  EXPECT_LE(reinterpret_cast<std::uintptr_t>(big.data() + big.size()), reinterpret_cast<std::uintptr_t>(::sbrk(0)));
  advise_heap_huge_pages();
  EXPECT_TRUE(has_huge_page_advice(big.data() + big.size() / 2)) << vm_flags_at(big.data() + big.size() / 2);
  std::free(c);
  std::free(b);
  std::free(a);
}

}  // namespace
}  // namespace pw
