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

// The Rubin baseline's shape (config/footprint_baseline.yaml; rubin_scheduler sky_area.py Phase3AreaMap).
class BaselineFootprint : public ::testing::Test {
 protected:
  SkyGrid grid = SkyGrid::healpix(64);
  Footprint fp{
      grid, io::footprint_from(io::Config::from_file(FBSCHED_SOURCE_DIR "/config/footprint_baseline.yaml"))};
  std::string region_at(double ra_deg, double dec_deg) const {
    const int r = fp.region_of(grid.cell_at(deg2rad(ra_deg), deg2rad(dec_deg)));
    return r == Footprint::kNone ? "none" : fp.region(r).name;
  }
  double area_deg2(const std::string& region) const {
    return fp.num_cells_in(fp.region_index(region)) * 41252.96 / grid.size();
  }
};

TEST_F(BaselineFootprint, RegionsWhereRubinsMapHasThem) {
  EXPECT_EQ(region_at(80.89, -69.76), "MC");    // the LMC's centre
  EXPECT_EQ(region_at(13.19, -72.83), "MC");    // the SMC's
  EXPECT_EQ(region_at(45.0, -71.0), "MC");      // the bridge between them
  EXPECT_EQ(region_at(187.7, 12.4), "WFD");     // M87: WFD comes first, as in rubin's map
  EXPECT_EQ(region_at(186.75, 18.0), "Virgo");  // the cluster's part north of WFD's +15
  EXPECT_EQ(region_at(266.4, -28.9), "bulge");  // the Galactic centre
  EXPECT_EQ(region_at(0.0, -30.0), "WFD");      // far from the plane
  EXPECT_EQ(region_at(180.0, 12.0), "WFD");     // north of the galactic plane (b +70) WFD reaches +15
  EXPECT_EQ(region_at(0.0, 12.0), "none");      // south of it (b -48) only +3 (adjust_halves), beta +11
  EXPECT_EQ(region_at(60.0, 15.0), "NES");      // the ecliptic north of WFD (beta -5)
  EXPECT_EQ(region_at(150.0, 20.0), "NES");     // and further east (beta +6)
  EXPECT_EQ(region_at(300.0, -75.0), "SCP");    // the pole cap, dec below -60
  EXPECT_EQ(region_at(180.0, 60.0), "none");    // far north, off the ecliptic
  // NES stops 45 deg of galactic longitude from the centre: the ecliptic at RA 270 (l ~ 7) is not NES.
  EXPECT_NE(region_at(270.0, -23.4), "NES");
  // The published low-dust WFD area, about 17,800 deg2 (REFERENCE.md section 12); the dust stand-in is a
  // latitude cut chosen for it (the file says so), so this checks the rules, not a result.
  EXPECT_NEAR(area_deg2("WFD"), 17800.0, 150.0);
  EXPECT_NEAR(area_deg2("MC"), 385.0, 40.0);            // pi (6^2 + 4^2) deg2 = 163 deg2 plus the bridge
  EXPECT_NEAR(area_deg2("Virgo"), 240.5 * 0.35, 40.0);  // pi 8.75^2, less what WFD took first
  const int wfd = grid.cell_at(0.0, deg2rad(-30.0));
  EXPECT_DOUBLE_EQ(fp.weight(wfd, Band::u), 0.35);
  EXPECT_DOUBLE_EQ(fp.weight(grid.cell_at(deg2rad(80.89), deg2rad(-69.76)), Band::r), 1.1);
}

TEST(RegionRule, RangesThroughZeroDiscsAndTheNarrowingBulge) {
  RegionRule r;
  r.ra_min_deg = 350.0;  // RA 350 to 10, through 0
  r.ra_max_deg = 10.0;
  EXPECT_TRUE(r.contains({355.0, 0.0, 100.0, 50.0, 0.0}));
  EXPECT_TRUE(r.contains({5.0, 0.0, 100.0, 50.0, 0.0}));
  EXPECT_FALSE(r.contains({20.0, 0.0, 100.0, 50.0, 0.0}));
  RegionRule b;  // rubin's bulge diamond: l 335 to 25, |b| < 12 at l = 0 falling to 4 at the ends
  b.gal_lon_min_deg = 335.0;
  b.gal_lon_max_deg = 25.0;
  b.gal_lat_centre_width_deg = 12.0;
  b.gal_lat_end_width_deg = 4.0;
  auto at = [](double l, double lat) { return CellCoordinates{0.0, 0.0, l, lat, 0.0}; };
  EXPECT_TRUE(b.contains(at(0.0, 11.9)));
  EXPECT_FALSE(b.contains(at(0.0, 12.1)));
  EXPECT_TRUE(b.contains(at(12.5, -7.9)));  // half way: 8 deg
  EXPECT_FALSE(b.contains(at(12.5, -8.1)));
  EXPECT_TRUE(b.contains(at(347.5, 7.9)));  // the same on the other side of l = 0
  EXPECT_FALSE(b.contains(at(30.0, 1.0)));  // outside the longitude range
  RegionRule d;
  d.discs = {{10.0, -30.0, 2.0}, {359.5, 0.0, 1.0}};
  EXPECT_TRUE(d.contains({11.5, -30.5, 0.0, 0.0, 0.0}));  // 1.4 deg from the first centre
  EXPECT_TRUE(d.contains({0.3, 0.0, 0.0, 0.0, 0.0}));     // 0.8 deg from the second, across RA 0
  EXPECT_FALSE(d.contains({7.0, -30.0, 0.0, 0.0, 0.0}));  // 2.6 deg from the first
  EXPECT_FALSE(d.contains({1.0, 0.0, 0.0, 0.0, 0.0}));    // 1.5 deg from the second
}

TEST(Footprint, SeveralRulesMakeOneRegion) {
  const SkyGrid grid = SkyGrid::healpix(16);
  FootprintSpec spec;
  RegionRule north, south;
  north.name = south.name = "A";
  north.dec_min_deg = 30.0;
  south.dec_max_deg = -30.0;
  north.weights.fill(1.0);
  south.weights.fill(1.0);
  spec.regions = {north, south};
  const Footprint fp(grid, spec);
  ASSERT_EQ(fp.num_regions(), 1);
  EXPECT_EQ(fp.region_of(grid.cell_at(0.0, deg2rad(60.0))), 0);
  EXPECT_EQ(fp.region_of(grid.cell_at(0.0, deg2rad(-60.0))), 0);
  EXPECT_EQ(fp.region_of(grid.cell_at(0.0, 0.0)), Footprint::kNone);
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
