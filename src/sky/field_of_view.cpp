#include "fbsched/sky/field_of_view.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "fbsched/astro/angles.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::sky {

namespace {

// The plane's vertices (tangents), counter-clockwise or not: the crossing test does not care.
std::vector<std::array<double, 2>> plane_vertices(const FieldOfView& f) {
  std::vector<std::array<double, 2>> v;
  if (f.shape == FovShape::rectangle) {
    const double x = std::tan(astro::deg2rad(0.5 * f.width_deg)),
                 y = std::tan(astro::deg2rad(0.5 * f.height_deg));
    v = {{-x, -y}, {x, -y}, {x, y}, {-x, y}};
  } else if (f.shape == FovShape::polygon) {
    for (const auto& p : f.vertices_deg)
      v.push_back({std::tan(astro::deg2rad(p[0])), std::tan(astro::deg2rad(p[1]))});
  }
  return v;
}

// Even-odd ray crossing (W. R. Franklin's pnpoly).
bool inside_polygon(const std::vector<std::array<double, 2>>& v, double x, double y) {
  bool in = false;
  for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++)
    if ((v[i][1] > y) != (v[j][1] > y) &&
        x < (v[j][0] - v[i][0]) * (y - v[i][1]) / (v[j][1] - v[i][1]) + v[i][0])
      in = !in;
  return in;
}

}  // namespace

void FieldOfView::validate() const {
  if (!(fill_factor > 0.0 && fill_factor <= 1.0))
    throw Error(fmt::format("camera fill_factor {} is out of range (0, 1]", fill_factor));
  switch (shape) {
    case FovShape::circle:
      if (!(radius_deg > 0.0 && radius_deg <= 45.0))
        throw Error(fmt::format("field of view radius {} deg is out of range (0, 45]", radius_deg));
      return;
    case FovShape::rectangle:
      if (!(width_deg > 0.0 && width_deg <= 45.0) || !(height_deg > 0.0 && height_deg <= 45.0))
        throw Error(fmt::format("camera rectangle {} x {} deg: each side must be in (0, 45] deg", width_deg,
                                height_deg));
      return;
    case FovShape::polygon: {
      if (vertices_deg.size() < 3)
        throw Error(fmt::format("camera polygon has {} vertices (at least 3)", vertices_deg.size()));
      for (const auto& p : vertices_deg)
        if (!(std::fabs(p[0]) <= 30.0 && std::fabs(p[1]) <= 30.0))
          throw Error(
              fmt::format("camera polygon vertex ({}, {}) deg is beyond 30 deg of the pointing", p[0], p[1]));
      if (!contains_plane(0.0, 0.0)) throw Error("camera polygon does not contain its own pointing (0, 0)");
      if (!(outline_area_deg2() > 0.0)) throw Error("camera polygon has no area");
      return;
    }
  }
}

double FieldOfView::bounding_radius_deg() const {
  if (shape == FovShape::circle) return radius_deg;
  double rho = 0.0;
  for (const auto& p : plane_vertices(*this)) rho = std::max(rho, std::hypot(p[0], p[1]));
  return astro::rad2deg(std::atan(rho));
}

double FieldOfView::outline_area_deg2() const {
  constexpr double kDeg2PerSr = (180.0 / astro::kPi) * (180.0 / astro::kPi);
  if (shape == FovShape::circle)
    return 2.0 * astro::kPi * (1.0 - std::cos(astro::deg2rad(radius_deg))) * kDeg2PerSr;
  // The solid angle of the plane region: dOmega = dx dy / (1 + x^2 + y^2)^(3/2), by the midpoint rule on a
  // 400 x 400 grid over the bounding square (better than 0.1 percent for a convex outline).
  const double r = std::tan(astro::deg2rad(bounding_radius_deg()));
  constexpr int kN = 400;
  const double h = 2.0 * r / kN;
  double sr = 0.0;
  for (int i = 0; i < kN; ++i)
    for (int j = 0; j < kN; ++j) {
      const double x = -r + (i + 0.5) * h, y = -r + (j + 0.5) * h;
      if (contains_plane(x, y)) sr += h * h / std::pow(1.0 + x * x + y * y, 1.5);
    }
  return sr * kDeg2PerSr;
}

bool FieldOfView::contains_plane(double x, double y) const {
  switch (shape) {
    case FovShape::circle:
      return std::hypot(x, y) <= std::tan(astro::deg2rad(radius_deg));
    case FovShape::rectangle:
      return std::fabs(x) <= std::tan(astro::deg2rad(0.5 * width_deg)) &&
             std::fabs(y) <= std::tan(astro::deg2rad(0.5 * height_deg));
    case FovShape::polygon:
      return inside_polygon(plane_vertices(*this), x, y);
  }
  return false;
}

void FieldOfView::cells(const SkyGrid& grid, double ra_rad, double dec_rad, double rot_sky_rad,
                        std::vector<int>& out) const {
  if (shape == FovShape::circle) {
    grid.query_disc(ra_rad, dec_rad, astro::deg2rad(radius_deg), out);
    return;
  }
  const std::size_t first = out.size();
  // A hair beyond the bounding circle, so that a corner cell is never lost to rounding in query_disc.
  grid.query_disc(ra_rad, dec_rad, astro::deg2rad(bounding_radius_deg()) + 1e-9, out);
  // The gnomonic projection about the pointing: east (-sin ra, cos ra, 0), north (-sin d cos a, -sin d sin a,
  // cos d); the camera's +y axis at position angle rot_sky (east of north), +x 90 deg further on.
  const astro::Vec3 p = astro::unit_vector(ra_rad, dec_rad);
  const double sa = std::sin(ra_rad), ca = std::cos(ra_rad), sd = std::sin(dec_rad), cd = std::cos(dec_rad);
  const astro::Vec3 east{-sa, ca, 0.0}, north{-sd * ca, -sd * sa, cd};
  const double sr = std::sin(rot_sky_rad), cr = std::cos(rot_sky_rad);
  std::size_t keep = first;
  for (std::size_t k = first; k < out.size(); ++k) {
    const astro::Vec3& u = grid.unit(out[k]);
    const double d = astro::dot(u, p);
    if (d <= 0.0) continue;
    const double xi = astro::dot(u, east) / d, eta = astro::dot(u, north) / d;
    const double x = xi * cr - eta * sr, y = xi * sr + eta * cr;
    if (contains_plane(x, y)) out[keep++] = out[k];
  }
  out.resize(keep);
}

std::string FieldOfView::describe() const {
  switch (shape) {
    case FovShape::circle:
      return fmt::format("circle of radius {:.2f} deg", radius_deg);
    case FovShape::rectangle:
      return fmt::format("rectangle {:.2f} x {:.2f} deg", width_deg, height_deg);
    case FovShape::polygon:
      return fmt::format("polygon of {} vertices", vertices_deg.size());
  }
  return "";
}

}  // namespace fbsched::sky
