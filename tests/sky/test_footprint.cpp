#include <gtest/gtest.h>

#include "fbsched/io/model_config.hpp"
#include "fbsched/sky/footprint.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::sky {
namespace {

using astro::deg2rad;

class DefaultFootprint : public ::testing::Test {
 protected:
  SkyGrid grid = SkyGrid::healpix(32);
  Footprint fp{grid, io::footprint_from(io::Config())};
  std::string region_at(double ra_deg, double dec_deg) const {
    const int r = fp.region_of(grid.cell_at(deg2rad(ra_deg), deg2rad(dec_deg)));
    return r == Footprint::kNone ? "none" : fp.region(r).name;
  }
};

TEST_F(DefaultFootprint, PaperRegions) {
  EXPECT_EQ(region_at(0.0, -30.0), "WFD");    // far from the plane
  EXPECT_EQ(region_at(0.0, -80.0), "SCP");    // dec < -62
  EXPECT_EQ(region_at(266.4, -28.9), "GP");   // galactic centre
  EXPECT_EQ(region_at(30.0, 12.0), "NES");    // ecliptic near dec +12 at RA 30 (beta ~ -0.3)
  EXPECT_EQ(region_at(180.0, 60.0), "none");  // far north, off the ecliptic
  EXPECT_EQ(region_at(120.0, 50.0), "none");  // north, 28 deg off the ecliptic
  // Every region has cells and the weights come from the configuration.
  for (int r = 0; r < fp.num_regions(); ++r) EXPECT_GT(fp.num_cells_in(r), 50) << fp.region(r).name;
  const int wfd_cell = grid.cell_at(0.0, deg2rad(-30.0));
  EXPECT_DOUBLE_EQ(fp.weight(wfd_cell, Band::r), 1.0);
  EXPECT_DOUBLE_EQ(fp.weight(wfd_cell, Band::u), 0.303);  // the Table 6 weights (config/defaults.yaml)
  // rubin's weights load from config/footprint_rubin.yaml.
  const sky::Footprint rubin(
      grid, io::footprint_from(io::Config::from_file(FBSCHED_SOURCE_DIR "/config/footprint_rubin.yaml")));
  EXPECT_DOUBLE_EQ(rubin.weight(wfd_cell, Band::u), 0.35);
  EXPECT_DOUBLE_EQ(rubin.weight(grid.cell_at(0.0, deg2rad(-80.0)), Band::y), 0.047);
  EXPECT_DOUBLE_EQ(fp.weight(grid.cell_at(deg2rad(180.0), deg2rad(60.0)), Band::r), 0.0);
}

TEST_F(DefaultFootprint, DeepDrillingFieldsCoverTheirFieldOfView) {
  ASSERT_EQ(fp.num_dd_fields(), 6);
  EXPECT_EQ(fp.dd_field(3).name, "COSMOS");
  for (int d = 0; d < fp.num_dd_fields(); ++d) {
    // 9.6 deg^2 over 3.36 deg^2 cells: a handful of cells, each within the field of view of the centre.
    EXPECT_GE(fp.dd_cells(d).size(), 1u);
    EXPECT_LE(fp.dd_cells(d).size(), 6u);
    for (int c : fp.dd_cells(d)) EXPECT_EQ(fp.dd_of(c), d);
  }
  EXPECT_EQ(fp.dd_of(grid.cell_at(0.0, deg2rad(-80.0))), Footprint::kNone);
}

TEST(Footprint, RejectsBadSpecs) {
  const SkyGrid grid = SkyGrid::healpix(16);
  FootprintSpec spec;
  RegionRule a;
  a.name = "A";
  a.dec_min_deg = 0.0;
  a.dec_max_deg = -10.0;
  spec.regions.push_back(a);
  EXPECT_THROW(Footprint(grid, spec), Error);  // an inverted range
  spec.regions[0].dec_min_deg = -10.0;
  spec.regions[0].dec_max_deg = 10.0;
  spec.regions.push_back(spec.regions[0]);
  EXPECT_NO_THROW(Footprint(grid, spec));  // one region, two rules
  spec.regions[1].weights[2] = 1.0;
  EXPECT_THROW(Footprint(grid, spec), Error);  // one region, other weights
  spec.regions.pop_back();
  spec.regions[0].ra_min_deg = 400.0;
  EXPECT_THROW(Footprint(grid, spec), Error);
  spec.regions[0].ra_min_deg = 0.0;
  spec.regions[0].gal_lat_centre_width_deg = 12.0;  // without its end width
  EXPECT_THROW(Footprint(grid, spec), Error);
  spec.regions[0].gal_lat_centre_width_deg = NAN;
  spec.regions[0].discs.push_back({10.0, 0.0, -1.0});
  EXPECT_THROW(Footprint(grid, spec), Error);
}

}  // namespace
}  // namespace fbsched::sky
