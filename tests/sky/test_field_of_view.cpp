#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fbsched/astro/angles.hpp"
#include "fbsched/sky/field_of_view.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::sky {
namespace {

using astro::deg2rad;

FieldOfView rectangle(double w, double h) {
  FieldOfView f;
  f.shape = FovShape::rectangle;
  f.width_deg = w;
  f.height_deg = h;
  return f;
}

// The cells inside a rotated rectangle by brute force over the whole grid, with the textbook gnomonic
// formulas in angles (Calabretta & Greisen 2002, the TAN projection), independent of FieldOfView's vectors.
std::vector<int> brute_rectangle(const SkyGrid& g, double ra0, double dec0, double rot, double w_deg,
                                 double h_deg) {
  std::vector<int> out;
  const double tx = std::tan(deg2rad(0.5 * w_deg)), ty = std::tan(deg2rad(0.5 * h_deg));
  for (int c = 0; c < g.size(); ++c) {
    const double ra = g.ra_rad(c), dec = g.dec_rad(c);
    const double cos_c = std::sin(dec0) * std::sin(dec) + std::cos(dec0) * std::cos(dec) * std::cos(ra - ra0);
    if (cos_c <= 0.0) continue;
    const double xi = std::cos(dec) * std::sin(ra - ra0) / cos_c;
    const double eta =
        (std::cos(dec0) * std::sin(dec) - std::sin(dec0) * std::cos(dec) * std::cos(ra - ra0)) / cos_c;
    // The camera's +y axis at position angle rot east of north.
    const double x = xi * std::cos(rot) - eta * std::sin(rot), y = xi * std::sin(rot) + eta * std::cos(rot);
    if (std::fabs(x) <= tx && std::fabs(y) <= ty) out.push_back(c);
  }
  return out;
}

TEST(FieldOfView, CircleIsTheDiscQuery) {
  const SkyGrid g = SkyGrid::healpix(64);
  FieldOfView f;
  f.radius_deg = 1.75;
  std::vector<int> a, b;
  f.cells(g, 1.0, -0.5, 0.7, a);
  g.query_disc(1.0, -0.5, deg2rad(1.75), b);
  EXPECT_EQ(a, b);
  EXPECT_NEAR(f.area_deg2(), 9.62, 0.01);  // the LSST's 9.6 deg2
}

TEST(FieldOfView, RectangleCoversExactlyTheCellsInsideItRotated) {
  const SkyGrid g = SkyGrid::healpix(64);
  std::mt19937_64 rng(27);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const FieldOfView f = rectangle(7.5, 3.0);
  for (int k = 0; k < 40; ++k) {
    const double ra = astro::kTwoPi * u(rng), dec = std::asin(2.0 * u(rng) - 1.0),
                 rot = astro::kTwoPi * u(rng);
    std::vector<int> got;
    f.cells(g, ra, dec, rot, got);
    EXPECT_EQ(got, brute_rectangle(g, ra, dec, rot, 7.5, 3.0)) << "pointing " << k;
  }
  // As many cells as the area holds (HEALPix cells are equal-area), to the edge cells, on a finer grid.
  const SkyGrid fine = SkyGrid::healpix(256);
  for (int k = 0; k < 10; ++k) {
    std::vector<int> got;
    f.cells(fine, astro::kTwoPi * u(rng), std::asin(2.0 * u(rng) - 1.0), astro::kTwoPi * u(rng), got);
    EXPECT_NEAR(got.size() * 41252.96 / fine.size(), f.outline_area_deg2(), 0.05 * f.outline_area_deg2());
  }
  // Turned a quarter, a w x h field is the h x w one.
  std::vector<int> a, b;
  f.cells(g, 2.0, 0.3, 0.5 * astro::kPi, a);
  rectangle(3.0, 7.5).cells(g, 2.0, 0.3, 0.0, b);
  EXPECT_EQ(a, b);
}

TEST(FieldOfView, PolygonSquareEqualsTheRectangle) {
  const SkyGrid g = SkyGrid::healpix(64);
  FieldOfView p;
  p.shape = FovShape::polygon;
  p.vertices_deg = {{-2.0, -1.0}, {2.0, -1.0}, {2.0, 1.0}, {-2.0, 1.0}};
  p.validate();
  // The polygon's vertices are at tangents of 2 and 1 deg, as are the rectangle's half sides.
  std::vector<int> a, b;
  p.cells(g, 0.4, -0.9, 0.3, a);
  rectangle(4.0, 2.0).cells(g, 0.4, -0.9, 0.3, b);
  EXPECT_EQ(a, b);
  EXPECT_FALSE(a.empty());
  EXPECT_NEAR(p.outline_area_deg2(), rectangle(4.0, 2.0).outline_area_deg2(), 0.02);
}

TEST(FieldOfView, ZtfOutlineAndActiveArea) {
  // ZTF: a 7.5 x 7.3 deg outline with 47 deg2 of active CCD (Bellm et al. 2019).
  FieldOfView f = rectangle(7.5, 7.3);
  f.fill_factor = 47.0 / 54.75;
  EXPECT_NEAR(f.outline_area_deg2(), 54.75, 0.4);  // a small field is nearly flat
  EXPECT_NEAR(f.area_deg2(), 47.0, 0.4);
  EXPECT_NEAR(f.bounding_radius_deg(), 5.23, 0.02);
}

TEST(FieldOfView, BadShapesAreRefused) {
  EXPECT_THROW(rectangle(0.0, 1.0).validate(), Error);
  EXPECT_THROW(rectangle(1.0, 50.0).validate(), Error);
  FieldOfView p;
  p.shape = FovShape::polygon;
  p.vertices_deg = {{0.0, 0.0}, {1.0, 0.0}};
  EXPECT_THROW(p.validate(), Error);  // two vertices
  p.vertices_deg = {{1.0, 1.0}, {2.0, 1.0}, {2.0, 2.0}};
  EXPECT_THROW(p.validate(), Error);  // the pointing is outside
  FieldOfView c;
  c.fill_factor = 0.0;
  EXPECT_THROW(c.validate(), Error);
}

}  // namespace
}  // namespace fbsched::sky
