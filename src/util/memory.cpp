#include "fbsched/util/memory.hpp"

#include <sys/mman.h>

#include <cstdint>

namespace fbsched::util {

void advise_huge_pages(void* data, std::size_t bytes) {
#ifdef MADV_HUGEPAGE
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const auto lo = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t first = (lo + kHuge - 1) & ~(kHuge - 1), last = (lo + bytes) & ~(kHuge - 1);
  if (data == nullptr || last <= first) return;
  // Advice only: an error (no THP in this kernel) leaves the pages as they were.
  (void)madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

}  // namespace fbsched::util
