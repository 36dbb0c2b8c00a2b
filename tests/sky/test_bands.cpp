// Band names per telescope (issue 27): the slots a configuration names, and their round trip.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "fbsched/sky/bands.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::sky {
namespace {

TEST(BandNames, TheLsstsSixByDefault) {
  const BandNames n;
  EXPECT_TRUE(n.is_lsst());
  EXPECT_EQ(n.count(), 6);
  EXPECT_EQ(n.list(""), "ugrizy");
  for (int b = 0; b < kNumBands; ++b) EXPECT_EQ(n.index(kBandNames[b]), b);
  EXPECT_EQ(BandNames::from({"u", "g", "r", "i", "z", "y"}), n);
}

TEST(BandNames, LsstLettersKeepTheirSlotsOthersTakeTheFreeOnes) {
  const BandNames gri = BandNames::from({"g", "r", "i"});
  EXPECT_EQ(gri.index('g'), 1);
  EXPECT_EQ(gri.index('r'), 2);
  EXPECT_EQ(gri.index('i'), 3);
  EXPECT_FALSE(gri.present(0));
  EXPECT_FALSE(gri.present(5));
  EXPECT_EQ(gri.count(), 3);
  const BandNames bvri = BandNames::from({"B", "V", "R", "I"});
  EXPECT_EQ(bvri.list(), "B, V, R, I");
  EXPECT_EQ(bvri.index('B'), 0);
  EXPECT_EQ(bvri.index('I'), 3);
  EXPECT_FALSE(bvri.is_lsst());
  // Case matters: R is not r.
  EXPECT_EQ(bvri.find('r'), -1);
  const BandNames mixed = BandNames::from({"B", "g", "u"});
  EXPECT_EQ(mixed.index('u'), 0);
  EXPECT_EQ(mixed.index('g'), 1);
  EXPECT_EQ(mixed.index('B'), 2);
}

TEST(BandNames, RefusesWhatTheFilterColumnCannotHold) {
  for (const std::vector<std::string>& bad : std::vector<std::vector<std::string>>{
           {}, {"g", "g"}, {"gr"}, {""}, {" "}, {"-"}, {"a", "b", "c", "d", "e", "f", "h"}}) {
    EXPECT_THROW(BandNames::from(bad), Error);
  }
  try {
    BandNames::from({"B", "V"}).index('U');
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown band 'U' (expected one of B, V)"), std::string::npos);
  }
}

// Property: any 1-6 distinct letters or digits give distinct present slots, each name found at its slot.
TEST(BandNames, RandomAlphabetsRoundTrip) {
  std::mt19937_64 g(27);
  const std::string pool = "ugrizyUBVRIJHKabcdefhjklmnopqstvwx0123456789";
  for (int trial = 0; trial < 500; ++trial) {
    std::string letters = pool;
    std::shuffle(letters.begin(), letters.end(), g);
    const int k = 1 + static_cast<int>(g() % kNumBands);
    std::vector<std::string> names;
    for (int i = 0; i < k; ++i) names.emplace_back(1, letters[i]);
    const BandNames n = BandNames::from(names);
    ASSERT_EQ(n.count(), k);
    std::vector<int> slots;
    for (const std::string& s : names) {
      const int b = n.index(s);
      EXPECT_EQ(n[b], s[0]);
      const auto lsst = std::find(kBandNames.begin(), kBandNames.end(), s[0]);
      if (lsst != kBandNames.end()) {
        EXPECT_EQ(b, lsst - kBandNames.begin());
      }
      slots.push_back(b);
    }
    std::sort(slots.begin(), slots.end());
    EXPECT_EQ(std::unique(slots.begin(), slots.end()), slots.end());
  }
}

}  // namespace
}  // namespace fbsched::sky
