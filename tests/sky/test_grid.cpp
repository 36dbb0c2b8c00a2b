#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <random>

#include "common/scratch.hpp"
#include "fbsched/sky/grid.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::sky {
namespace {

using astro::deg2rad;

TEST(SkyGrid, HealpixPixelRoundTripAtEveryResolution) {
  for (int nside : {16, 32, 64, 128}) {
    const SkyGrid g = SkyGrid::healpix(nside);
    ASSERT_EQ(g.size(), 12 * nside * nside);
    for (int c = 0; c < g.size(); c += 7) EXPECT_EQ(g.cell_at(g.ra_rad(c), g.dec_rad(c)), c);
    // Random directions fall in a cell whose centre is within a pixel size.
    std::mt19937_64 rng(nside);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double pixel = std::sqrt(4.0 * astro::kPi / g.size());
    for (int i = 0; i < 500; ++i) {
      const double ra = astro::kTwoPi * u(rng), dec = std::asin(2.0 * u(rng) - 1.0);
      const int c = g.cell_at(ra, dec);
      EXPECT_LT(astro::separation(ra, dec, g.ra_rad(c), g.dec_rad(c)), 1.5 * pixel);
    }
  }
}

TEST(SkyGrid, CircleQueryEqualsBruteForce) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int nside : {16, 32, 64}) {
    const SkyGrid g = SkyGrid::healpix(nside);
    for (int i = 0; i < 50; ++i) {
      const double ra = astro::kTwoPi * u(rng), dec = std::asin(2.0 * u(rng) - 1.0);
      const double r = deg2rad(1.75);
      std::vector<int> want;
      for (int c = 0; c < g.size(); ++c)
        if (astro::separation(astro::unit_vector(ra, dec), g.unit(c)) <= r) want.push_back(c);
      std::vector<int> got = g.query_disc(ra, dec, r);
      std::sort(got.begin(), got.end());
      EXPECT_EQ(got, want) << "nside " << nside << " ra " << ra << " dec " << dec;
    }
  }
}

TEST(SkyGrid, GalacticAndEclipticCoordinates) {
  const SkyGrid g =
      SkyGrid::fields({1, 2, 3}, {266.40499, 192.85948, 270.0}, {-28.93617, 27.12825, 66.56071});
  // Sgr A* region: the galactic centre (l, b) ~ (0, 0); the north galactic pole b = 90 (ICRS
  // 192.859, 27.128).
  EXPECT_NEAR(std::remainder(astro::rad2deg(g.gal_l_rad(0)), 360.0), 0.0, 0.01);
  EXPECT_NEAR(astro::rad2deg(g.gal_b_rad(0)), 0.0, 0.01);
  EXPECT_NEAR(astro::rad2deg(g.gal_b_rad(1)), 90.0, 0.01);
  // The north ecliptic pole of J2000 is at RA 270, Dec 66.5607.
  EXPECT_NEAR(astro::rad2deg(g.ecl_lat_rad(2)), 90.0, 0.01);
}

TEST(SkyGrid, FieldListFromCsvAndErrors) {
  const std::string path = fbsched::test::scratch("fields.csv");
  {
    std::ofstream f(path);
    f << "id,ra_deg,dec_deg\n10,0,-30\n11,3,-30\n12,180,20\n";
  }
  const SkyGrid g = SkyGrid::fields_from_csv(path);
  ASSERT_EQ(g.size(), 3);
  EXPECT_EQ(g.id(2), 12);
  EXPECT_EQ(g.query_disc(0.0, deg2rad(-30.0), deg2rad(3.5)), (std::vector<int>{0, 1}));
  EXPECT_EQ(g.cell_at(deg2rad(179.0), deg2rad(19.0)), 2);
  EXPECT_THROW(SkyGrid::fields_from_csv("/nonexistent.csv"), Error);
  // Found by fuzz_csv: an id too large for an integer (undefined behaviour when cast), a fractional id, an
  // infinite RA.
  for (const char* bad : {"id,ra_deg,dec_deg\n3e115,0,-30\n", "id,ra_deg,dec_deg\n1.5,0,-30\n",
                          "id,ra_deg,dec_deg\n1,inf,-30\n"}) {
    std::ofstream(path) << bad;
    EXPECT_THROW(SkyGrid::fields_from_csv(path), Error) << bad;
  }
  {
    std::ofstream f(path);
    f << "id,ra_deg\n10,0\n";
  }
  EXPECT_THROW(SkyGrid::fields_from_csv(path), Error);
  {
    std::ofstream f(path);
    f << "id,ra_deg,dec_deg\n10,0,-95\n";
  }
  EXPECT_THROW(SkyGrid::fields_from_csv(path), Error);
  // Issue 27: a duplicate id, a point off the sphere, an empty list.
  for (const char* bad : {"id,ra_deg,dec_deg\n7,0,-30\n8,10,-30\n7,20,-30\n", "id,ra_deg,dec_deg\n1,0,91\n",
                          "id,ra_deg,dec_deg\n"}) {
    std::ofstream(path) << bad;
    try {
      SkyGrid::fields_from_csv(path);
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(SkyGrid::healpix(33), Error);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace fbsched::sky
