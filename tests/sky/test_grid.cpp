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

// A nightly spun grid (rubin's field tessellation, turned each night): a cell is observed at the turned
// centre whose cell holds its own centre. Over many nights the coverage of a 1.75 deg field of view is then
// even between the cells' centres, which a 0.7 deg disc around fixed centres 1.8 deg apart is not.
TEST(SkyGrid, ATurnedGridEvensTheCoverageBetweenTheCentres) {
  const SkyGrid g = SkyGrid::healpix(32);
  const astro::Mat3 identity{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  for (int c = 0; c < g.size(); c += 97)
    EXPECT_LT(astro::separation(g.turned_centre(c, identity), g.unit(c)), 1e-12);

  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // Every pointing is a centre of the turned grid, within a cell of the cell's own centre.
  const astro::Mat3 r = astro::uniform_rotation(u(rng), u(rng), u(rng));
  for (int c = 0; c < g.size(); c += 13) {
    const astro::Vec3 p = g.turned_centre(c, r);
    const astro::Vec3 back = astro::mul_transpose(r, p);
    double lon = 0.0, lat = 0.0;
    astro::to_spherical(back, &lon, &lat);
    EXPECT_LT(astro::separation(back, g.unit(g.cell_at(lon, lat))), 1e-9);
    EXPECT_LT(astro::separation(p, g.unit(c)), deg2rad(2.0));  // nside 32's largest cell radius is 1.90 deg
  }

  // Sample points within 2 deg of (30, -30): the cells' centres there and points between them. Each night
  // every cell within 6 deg is visited once; a point's coverage is the mean number of those visits whose
  // field of view holds it. Even coverage is the field's area over a cell's, 2 pi (1 - cos 1.75 deg) / (4 pi
  // / N).
  const double fov = deg2rad(1.75);
  const std::vector<int> cells = g.query_disc(deg2rad(30), deg2rad(-30), deg2rad(6.0));
  std::vector<astro::Vec3> points;
  for (int c : g.query_disc(deg2rad(30), deg2rad(-30), deg2rad(2.0))) points.push_back(g.unit(c));
  const std::size_t centres = points.size();
  while (points.size() < centres + 300) {
    const astro::Vec3 v =
        astro::unit_vector(deg2rad(30) + deg2rad(4) * (u(rng) - 0.5) / std::cos(deg2rad(30)),
                           deg2rad(-30) + deg2rad(4) * (u(rng) - 0.5));
    if (astro::separation(v, astro::unit_vector(deg2rad(30), deg2rad(-30))) <= deg2rad(2.0))
      points.push_back(v);
  }
  const double even = (1.0 - std::cos(fov)) / 2.0 * g.size();
  constexpr int kNights = 3000;
  std::vector<double> spun(points.size(), 0.0), disc(points.size(), 0.0);
  for (int night = 0; night < kNights; ++night) {
    const astro::Mat3 rot = astro::uniform_rotation(u(rng), u(rng), u(rng));
    for (int c : cells) {
      const astro::Vec3 p = g.turned_centre(c, rot);
      // The disc of 0.7 deg around the centre, uniform in area (the default dither_mode).
      const double rr = deg2rad(0.7) * std::sqrt(u(rng)), pa = 2.0 * astro::kPi * u(rng);
      const double dec = g.dec_rad(c) + rr * std::cos(pa);
      const astro::Vec3 q = astro::unit_vector(g.ra_rad(c) + rr * std::sin(pa) / std::cos(dec), dec);
      for (std::size_t i = 0; i < points.size(); ++i) {
        spun[i] += astro::separation(points[i], p) <= fov;
        disc[i] += astro::separation(points[i], q) <= fov;
      }
    }
  }
  // Per point, coverage over even; the centres' mean and the others', and the root-mean-square departure.
  auto summary = [&](const std::vector<double>& count, double& at_centres, double& between, double& rms) {
    at_centres = between = rms = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double f = count[i] / kNights / even;
      (i < centres ? at_centres : between) += f;
      rms += (f - 1.0) * (f - 1.0);
    }
    at_centres /= static_cast<double>(centres);
    between /= static_cast<double>(points.size() - centres);
    rms = std::sqrt(rms / static_cast<double>(points.size()));
  };
  double spun_centres, spun_between, spun_rms, disc_centres, disc_between, disc_rms;
  summary(spun, spun_centres, spun_between, spun_rms);
  summary(disc, disc_centres, disc_between, disc_rms);
  // Measured: spun 0.962 at the centres, 1.001 between, 1.6 percent rms; the disc 0.881, 1.005, 8.5 percent
  // (the counting noise of 3,000 nights is 0.5 percent). The spun offsets are the cell's shape spread over
  // every orientation, not the cell itself, so a little of the grid's pattern is left.
  EXPECT_GT(spun_centres, 0.95 * spun_between);
  EXPECT_LT(spun_rms, 0.025);
  EXPECT_LT(disc_centres, 0.92 * disc_between);
  EXPECT_GT(disc_rms, 0.06);
}

}  // namespace
}  // namespace fbsched::sky
