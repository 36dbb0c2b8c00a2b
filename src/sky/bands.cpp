#include "fbsched/sky/bands.hpp"

#include <fmt/format.h>

#include "fbsched/util/error.hpp"

namespace fbsched::sky {

Band band_from_name(const std::string& name) {
  if (name.size() == 1)
    for (int b = 0; b < kNumBands; ++b)
      if (kBandNames[b] == name[0]) return static_cast<Band>(b);
  throw Error(fmt::format("unknown band '{}' (expected one of u, g, r, i, z, y)", name));
}

}  // namespace fbsched::sky
