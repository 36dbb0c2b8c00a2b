#include "fbsched/util/limits.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include "fbsched/util/error.hpp"

namespace fbsched::limits {

std::uint64_t simulation_bytes(std::size_t cells, int nights, int explain_top_k) {
  const double scale = static_cast<double>(cells) / 12288.0;  // nside 32
  const double base = 150e6 * scale;
  // A night holds ~700 visits; each visit row and its explanation (phi, features, exclusions) take ~300 B
  // in memory when the summary reads them back; --explain adds ~60 B per kept candidate.
  const double per_night = 700.0 * (300.0 + 60.0 * explain_top_k);
  return static_cast<std::uint64_t>(base + per_night * nights);
}

std::uint64_t physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && size > 0 ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(size) : 0;
}

void check_memory(std::uint64_t needed, const char* what) {
  const std::uint64_t have = physical_memory_bytes();
  if (have != 0 && needed > have)
    throw Error(fmt::format("{} would need about {:.1f} GiB of memory; this machine has {:.1f} GiB", what,
                            static_cast<double>(needed) / (1 << 30), static_cast<double>(have) / (1 << 30)));
}

}  // namespace fbsched::limits
