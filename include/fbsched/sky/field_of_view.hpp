#pragma once
// The camera's field of view on the sky (issue 27): a circle (the LSST's 3.5 deg diameter), a rectangle
// (ZTF's 16-CCD mosaic) or a polygon, in the camera's own plane and turned with the camera's position angle
// on the sky (rotSkyPos). A visit covers the cells whose centres fall inside it: the one definition that the
// features, the metrics and the report share.
#include <array>
#include <string>
#include <vector>

#include "fbsched/sky/grid.hpp"

namespace fbsched::sky {

enum class FovShape { circle, rectangle, polygon };

struct FieldOfView {
  FovShape shape = FovShape::circle;
  double radius_deg = 1.75;                         // circle
  double width_deg = 0.0, height_deg = 0.0;         // rectangle: along the camera's x and y axes
  std::vector<std::array<double, 2>> vertices_deg;  // polygon: (x, y) in the camera's tangent plane
  // Active fraction of the outline (chip gaps): scales the area a visit adds to the survey rate, not the
  // cells it covers (a survey fills its gaps with a second grid or dithers).
  double fill_factor = 1.0;

  // Throws Error naming the first bad value (sizes out of (0, 45] deg, fewer than 3 vertices, a polygon that
  // does not contain the pointing, a fill factor outside (0, 1]).
  void validate() const;
  // The radius of the smallest circle about the pointing that holds the whole field.
  double bounding_radius_deg() const;
  // The outline's solid angle (deg2) and the active area, outline x fill_factor.
  double outline_area_deg2() const;
  double area_deg2() const { return outline_area_deg2() * fill_factor; }
  // The cells whose centres lie inside the field pointed at (ra, dec) with the camera's +y axis at
  // rot_sky_rad east of north, appended to out in increasing order. A circle is grid.query_disc itself.
  void cells(const SkyGrid& grid, double ra_rad, double dec_rad, double rot_sky_rad,
             std::vector<int>& out) const;
  // Whether a point of the camera's tangent plane (gnomonic x, y: tangents of the angles) is inside.
  bool contains_plane(double x, double y) const;
  std::string describe() const;  // "circle of radius 1.75 deg", "rectangle 7.50 x 7.30 deg", ...
};

}  // namespace fbsched::sky
