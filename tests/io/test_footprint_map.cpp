// Footprints as HEALPix maps (issue 25): a map written from a rule footprint reads back as the same
// footprint, through FITS (HEALPix C++'s reader) and CSV, at the grid's nside exactly and at a finer nside
// up to the cells its boundary crosses.
#include <gtest/gtest.h>

#include <filesystem>

#include "common/scratch.hpp"
#include "fbsched/io/footprint_map.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/io/too_events.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::io {
namespace {

sky::FootprintSpec baseline() {
  return footprint_from(Config::from_file(FBSCHED_SOURCE_DIR "/config/footprint_baseline.yaml"));
}

void expect_same_weights(const sky::Footprint& a, const sky::Footprint& b, int cells) {
  for (int c = 0; c < cells; ++c)
    for (int k = 0; k < sky::kNumBands; ++k)
      ASSERT_DOUBLE_EQ(a.weight(c, static_cast<sky::Band>(k)), b.weight(c, static_cast<sky::Band>(k)))
          << "cell " << c << " band " << k;
}

TEST(FootprintMap, AMapWrittenFromRulesReadsBackAsTheSameFootprint) {
  const sky::SkyGrid grid = sky::SkyGrid::healpix(32);
  const sky::Footprint rules(grid, baseline());
  for (const char* name : {"fp.fits", "fp.csv"}) {
    const std::string path = test::scratch(name);
    write_footprint_map(path, rules, grid);
    sky::FootprintSpec spec = baseline();
    spec.map = read_footprint_map(path);
    EXPECT_EQ(spec.map.nside, 32) << name;
    const sky::Footprint from_map(grid, spec);
    expect_same_weights(rules, from_map, grid.size());
    for (int c = 0; c < grid.size(); ++c) ASSERT_EQ(rules.region_of(c), from_map.region_of(c));
  }
}

TEST(FootprintMap, AFinerMapIsAveragedOntoTheGrid) {
  const sky::SkyGrid fine = sky::SkyGrid::healpix(64), grid = sky::SkyGrid::healpix(32);
  const std::string path = test::scratch("fine.fits");
  write_footprint_map(path, sky::Footprint(fine, baseline()), fine);
  sky::FootprintSpec spec = baseline();
  spec.map = read_footprint_map(path);
  EXPECT_EQ(spec.map.nside, 64);
  const sky::Footprint rules(grid, baseline()), from_map(grid, spec);
  // Inside a region the four sub-pixels agree with the cell; only cells a boundary crosses take a mean.
  int same = 0;
  for (int c = 0; c < grid.size(); ++c)
    same += rules.weight(c, sky::Band::r) == from_map.weight(c, sky::Band::r);
  EXPECT_GT(same, grid.size() * 85 / 100);
  // And a coarser map (nside 16) gives each cell the value of the pixel it lies in.
  const sky::SkyGrid coarse = sky::SkyGrid::healpix(16);
  const std::string cpath = test::scratch("coarse.csv");
  write_footprint_map(cpath, sky::Footprint(coarse, baseline()), coarse);
  spec.map = read_footprint_map(cpath);
  const sky::Footprint up(grid, spec);
  const sky::Footprint coarse_fp(coarse, baseline());
  for (int c = 0; c < grid.size(); ++c)
    ASSERT_DOUBLE_EQ(up.weight(c, sky::Band::g),
                     coarse_fp.weight(coarse.cell_at(grid.ra_rad(c), grid.dec_rad(c)), sky::Band::g));
}

// A probability map (issue 26) through FITS: the first column of a HEALPix table, as a flat LIGO/Virgo/KAGRA
// sky map keeps PROB; here the u weights of a footprint map, read back pixel for pixel, and its credible
// region the pixels of highest probability.
TEST(ProbabilityMap, TheFirstColumnOfAHealpixFitsTable) {
  const sky::SkyGrid grid = sky::SkyGrid::healpix(16);
  const sky::Footprint rules(grid, baseline());
  const std::string path = test::scratch("prob.fits");
  write_footprint_map(path, rules, grid);
  const ProbabilityMap m = read_probability_map(path);
  ASSERT_EQ(m.nside, 16);
  ASSERT_EQ(m.prob.size(), static_cast<std::size_t>(grid.size()));
  for (int c = 0; c < grid.size(); ++c) ASSERT_DOUBLE_EQ(m.prob[c], rules.weight(c, sky::Band::u)) << c;
  const CredibleRegion r = read_credible_region(path, 0.5);
  ASSERT_FALSE(r.pixels.empty());
  double top = 0.0;
  for (double p : m.prob) top = std::max(top, p);
  EXPECT_DOUBLE_EQ(m.prob[r.pixels.front()], top);
  EXPECT_THROW(read_probability_map(test::scratch("none.fits")), Error);
}

TEST(FootprintMap, RefusesWhatIsNotAMap) {
  const std::string bad = test::scratch("bad.csv");
  FILE* f = std::fopen(bad.c_str(), "w");
  std::fputs("hpid,u,g,r,i,z,y\n", f);
  for (int p = 0; p < 12; ++p) std::fprintf(f, "%d,1,1,1,1,1,%s\n", p == 5 ? 3 : p, "1");
  std::fclose(f);
  try {
    read_footprint_map(bad);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pixel 3 given twice"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_footprint_map(test::scratch("none.fits")), Error);
}

}  // namespace
}  // namespace fbsched::io
