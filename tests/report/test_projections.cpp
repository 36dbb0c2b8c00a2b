// The report's projections (issue 17): the alt/az polar plot (zenith at the centre, north up, east to the
// left as the sky is seen looking up) and the Mollweide sky map (RA increasing to the left).
#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>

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

// The zoomed map of a small footprint (issue 27): gnomonic around the tangent point, east (RA increasing) to
// the left and north up, read back from the picture it draws.
namespace {
struct Pixel {
  int r, g, b;
};
Pixel pixel_at(const std::string& png, int x, int y) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(png.c_str());
  EXPECT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS) << png;
  cairo_surface_flush(s);
  const unsigned char* px = cairo_image_surface_get_data(s) + y * cairo_image_surface_get_stride(s) + 4 * x;
  const Pixel p{px[2], px[1], px[0]};
  cairo_surface_destroy(s);
  return p;
}
}  // namespace

TEST(Projections, ZoomMapPutsEastLeftAndNorthUp) {
  const double d = 3.14159265358979323846 / 180.0;
  const std::string dir = ::testing::TempDir();
  ZoomView v;
  v.ra0_rad = 100 * d;
  v.dec0_rad = -40 * d;
  v.half_width_deg = 10.0;
  v.step_deg = graticule_step_deg(20.0);
  EXPECT_EQ(v.step_deg, 5.0);
  const int width = 400, margin_l = 64, top = 30, map_w = width - 88;
  // Where a point offset (dra, ddec) from the centre (small angles) lands in the picture.
  auto at = [&](double xi_deg, double eta_deg) {
    const double edge = std::tan(10 * d);
    return std::pair<int, int>{static_cast<int>(margin_l + (1.0 - std::tan(xi_deg * d) / edge) * 0.5 * map_w),
                               static_cast<int>(top + (1.0 - std::tan(eta_deg * d) / edge) * 0.5 * map_w)};
  };
  const auto constant = [](double, double) { return 0; };
  // East of the centre bright (1), west dark (0).
  const std::string east = dir + "/zoom_east.png";
  zoom_map(
      east, "east", "", [&](double ra, double) { return std::sin(ra - v.ra0_rad) > 0 ? 1.0 : 0.0; }, constant,
      0.0, 1.0, v, width);
  const auto [ex, ey] = at(2.5, 2.5);
  const auto [wx, wy] = at(-2.5, 2.5);
  EXPECT_GT(pixel_at(east, ex, ey).r, 200);  // left of the centre: east
  EXPECT_LT(pixel_at(east, wx, wy).r, 120);
  // North of the centre bright.
  const std::string north = dir + "/zoom_north.png";
  zoom_map(
      north, "north", "", [&](double, double dec) { return dec > v.dec0_rad ? 1.0 : 0.0; }, constant, 0.0,
      1.0, v, width);
  const auto [nx, ny] = at(2.5, 2.5);
  const auto [sx, sy] = at(2.5, -2.5);
  EXPECT_GT(pixel_at(north, nx, ny).r, 200);
  EXPECT_LT(pixel_at(north, sx, sy).r, 120);
  // Beyond the field: refused.
  v.half_width_deg = 85.0;
  EXPECT_THROW(zoom_map(
                   dir + "/bad.png", "", "", [](double, double) { return 0.0; }, constant, 0, 1, v, width),
               std::exception);
}
