// The report's projections (issue 17): the alt/az polar plot (zenith at the centre, north up, east to the
// left as the sky is seen looking up) and the Mollweide sky map (RA increasing to the left).
#include <gtest/gtest.h>

#include <cmath>

#include "fbsched/report/plot.hpp"

using namespace fbsched::report;

TEST(Projections, PolarZenithAtTheCentreNorthUpEastLeft) {
  for (double az : {0.0, 77.0, 300.0}) {
    const PolarXY z = polar_xy(90.0, az);
    EXPECT_NEAR(z.x, 0.0, 1e-15);
    EXPECT_NEAR(z.y, 0.0, 1e-15);
  }
  const PolarXY east30 = polar_xy(30.0, 90.0);  // altitude 30 deg due east: two thirds out, to the left
  EXPECT_NEAR(east30.x, -2.0 / 3.0, 1e-12);
  EXPECT_NEAR(east30.y, 0.0, 1e-12);
  const PolarXY north = polar_xy(0.0, 0.0);  // the north horizon: the top of the circle
  EXPECT_NEAR(north.x, 0.0, 1e-12);
  EXPECT_NEAR(north.y, 1.0, 1e-12);
  const PolarXY south45 = polar_xy(45.0, 180.0);
  EXPECT_NEAR(south45.x, 0.0, 1e-12);
  EXPECT_NEAR(south45.y, -0.5, 1e-12);
  const PolarXY west60 = polar_xy(60.0, 270.0);
  EXPECT_NEAR(west60.x, 1.0 / 3.0, 1e-12);
}

TEST(Projections, MollweideRaIncreasesToTheLeft) {
  const double pi = 3.14159265358979323846, d = pi / 180.0;
  const MollweideXY c = mollweide_xy(0.0, 0.0);
  EXPECT_NEAR(c.x, 0.0, 1e-15);
  EXPECT_NEAR(c.y, 0.0, 1e-15);
  EXPECT_LT(mollweide_xy(90 * d, 0).x, 0.0);  // RA 90 deg left of the centre
  EXPECT_GT(mollweide_xy(270 * d, 0).x, 0.0);
  EXPECT_NEAR(std::fabs(mollweide_xy(179.999999 * d, 0).x), 2.0 * std::sqrt(2.0), 1e-6);  // the limb
  EXPECT_NEAR(mollweide_xy(0, 90 * d).y, std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(mollweide_xy(0, -90 * d).y, -std::sqrt(2.0), 1e-9);
  // Equal area: the band between the equator and Dec 30 deg holds a quarter of the hemisphere's area,
  // sin(30 deg) = 0.5 of it, so its y is where the ellipse's segment area is half the half-ellipse's.
  const double y30 = mollweide_xy(0, 30 * d).y, t = std::asin(y30 / std::sqrt(2.0));
  EXPECT_NEAR((2 * t + std::sin(2 * t)) / pi, 0.5, 1e-9);
}
