// The explanation row's JSON arrays, written without building json values, against nlohmann::json's own
// dump() of the same arrays (what the row held before, and what every reader parses): the same text, byte
// for byte, over random and awkward values.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>

#include "fbsched/sim/simulator.hpp"

namespace fbsched::sim {
namespace {

std::string library_dump(const std::vector<float>& v) {
  nlohmann::json j = nlohmann::json::array();
  for (float x : v) j.push_back(std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr));
  return j.dump();
}

TEST(Explanations, ArraysAreWrittenAsTheJsonLibraryWrites) {
  std::mt19937_64 g(29);
  std::uniform_int_distribution<std::uint32_t> bits;
  std::uniform_real_distribution<float> unit(-3.0f, 3.0f);
  std::uniform_int_distribution<int> counts(-5, 100000);
  const float awkward[] = {0.0f,
                           -0.0f,
                           1.0f,
                           0.1f,
                           1e-5f,
                           1e16f,
                           123456.0f,
                           std::numeric_limits<float>::denorm_min(),
                           std::numeric_limits<float>::max(),
                           -std::numeric_limits<float>::min(),
                           std::numeric_limits<float>::quiet_NaN(),
                           std::numeric_limits<float>::infinity(),
                           -std::numeric_limits<float>::infinity()};
  for (int trial = 0; trial < 2000; ++trial) {
    scheduler::Decision d;
    d.kind = scheduler::DecisionKind::survey;
    d.cell = trial;
    const int n = trial % 9;
    for (int k = 0; k < n; ++k) {
      float x = 0.0f;
      switch (k % 3) {
        case 0:
          x = std::bit_cast<float>(bits(g));
          break;  // any bit pattern, NaNs included
        case 1:
          x = unit(g);
          break;
        default:
          x = awkward[bits(g) % std::size(awkward)];
      }
      d.explanation.chosen.phi.push_back(x);
      d.explanation.excluded.push_back(counts(g));
    }
    for (float& f : d.explanation.chosen.features)
      f = bits(g) % 4 == 0 ? awkward[bits(g) % std::size(awkward)] : 100.0f * unit(g);
    const ExplanationRow e = explanation_row(d, trial, sky::BandNames());
    ASSERT_EQ(e.phi, library_dump(d.explanation.chosen.phi)) << trial;
    const std::vector<float> features(d.explanation.chosen.features.begin(),
                                      d.explanation.chosen.features.end());
    ASSERT_EQ(e.features, library_dump(features)) << trial;
    ASSERT_EQ(e.excluded, nlohmann::json(d.explanation.excluded).dump()) << trial;
  }
}

}  // namespace
}  // namespace fbsched::sim
