#include "fbsched/sky/bands.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

#include "fbsched/util/error.hpp"

namespace fbsched::sky {

Band band_from_name(const std::string& name) {
  if (name.size() == 1)
    for (int b = 0; b < kNumBands; ++b)
      if (kBandNames[b] == name[0]) return static_cast<Band>(b);
  throw Error(fmt::format("unknown band '{}' (expected one of u, g, r, i, z, y)", name));
}

BandNames BandNames::from(const std::vector<std::string>& names) {
  if (names.empty() || names.size() > static_cast<std::size_t>(kNumBands))
    throw Error(fmt::format("band_names has {} names (1 to {})", names.size(), kNumBands));
  BandNames out;
  out.letters_.fill('\0');
  for (const std::string& n : names) {
    if (n.size() != 1 || !std::isalnum(static_cast<unsigned char>(n[0])))
      throw Error(fmt::format(
          "band_names: '{:.20}' is not one letter or digit (the OpSim filter column holds one)", n));
    if (std::count(names.begin(), names.end(), n) > 1)
      throw Error(fmt::format("band_names: '{}' is given twice", n));
  }
  // An LSST letter keeps the LSST's slot, so that g r i is the same survey as the LSST's bands restricted to
  // g r i; the other names take the free slots in their order.
  for (const std::string& n : names)
    for (int b = 0; b < kNumBands; ++b)
      if (kBandNames[b] == n[0]) out.letters_[b] = n[0];
  int slot = 0;
  for (const std::string& n : names) {
    if (out.find(n[0]) >= 0) continue;
    while (out.letters_[slot] != '\0') ++slot;
    out.letters_[slot] = n[0];
  }
  return out;
}

int BandNames::count() const {
  int n = 0;
  for (char c : letters_) n += c != '\0';
  return n;
}

int BandNames::find(char name) const {
  if (name == '\0') return -1;
  for (int b = 0; b < kNumBands; ++b)
    if (letters_[b] == name) return b;
  return -1;
}

int BandNames::index(char name) const {
  const int b = find(name);
  if (b < 0) throw Error(fmt::format("unknown band '{}' (expected one of {})", name, list()));
  return b;
}

int BandNames::index(const std::string& name) const {
  if (name.size() != 1) throw Error(fmt::format("unknown band '{:.20}' (expected one of {})", name, list()));
  return index(name[0]);
}

std::string BandNames::list(const std::string& sep) const {
  std::string s;
  for (char c : letters_)
    if (c != '\0') {
      if (!s.empty()) s += sep;
      s += c;
    }
  return s;
}

}  // namespace fbsched::sky
