#include "fbsched/sky/footprint.hpp"

#include <fmt/format.h>

#include <cmath>
#include <set>

#include "fbsched/util/error.hpp"

namespace fbsched::sky {

bool RegionRule::contains(double dec_deg, double gal_b_deg, double ecl_lat_deg) const {
  return dec_deg >= dec_min_deg && dec_deg < dec_max_deg && std::fabs(gal_b_deg) < abs_gal_lat_max_deg &&
         std::fabs(ecl_lat_deg) < abs_ecl_lat_max_deg;
}

void FootprintSpec::validate() const {
  std::set<std::string> names;
  for (const auto& r : regions) {
    if (r.name.empty()) throw Error("footprint region with an empty name");
    if (!names.insert(r.name).second) throw Error(fmt::format("footprint region '{}' defined twice", r.name));
    if (!(r.dec_min_deg < r.dec_max_deg))
      throw Error(fmt::format("footprint region '{}': dec_min_deg {} is not below dec_max_deg {}", r.name,
                              r.dec_min_deg, r.dec_max_deg));
    for (double w : r.weights)
      if (!(w >= 0.0)) throw Error(fmt::format("footprint region '{}': negative weight {}", r.name, w));
  }
  for (const auto& d : dd_fields)
    if (!(d.dec_deg >= -90.0 && d.dec_deg <= 90.0))
      throw Error(fmt::format("DD field '{}': dec {} is out of range", d.name, d.dec_deg));
  if (!(fov_radius_deg > 0.0 && fov_radius_deg < 90.0))
    throw Error(fmt::format("field of view radius {} deg is out of range (0, 90)", fov_radius_deg));
}

Footprint::Footprint(const SkyGrid& grid, FootprintSpec spec) : spec_(std::move(spec)) {
  spec_.validate();
  const int n = grid.size();
  region_of_cell_.assign(n, kNone);
  dd_of_cell_.assign(n, kNone);
  for (int c = 0; c < n; ++c) {
    const double dec = astro::rad2deg(grid.dec_rad(c));
    const double b = astro::rad2deg(grid.gal_b_rad(c));
    const double beta = astro::rad2deg(grid.ecl_lat_rad(c));
    for (int r = 0; r < num_regions(); ++r) {
      if (spec_.regions[r].contains(dec, b, beta)) {
        region_of_cell_[c] = r;
        break;
      }
    }
  }
  const double radius = astro::deg2rad(spec_.fov_radius_deg);
  dd_cells_.resize(spec_.dd_fields.size());
  for (int d = 0; d < num_dd_fields(); ++d) {
    const auto& f = spec_.dd_fields[d];
    grid.query_disc(astro::deg2rad(f.ra_deg), astro::deg2rad(f.dec_deg), radius, dd_cells_[d]);
    for (int c : dd_cells_[d])
      if (dd_of_cell_[c] == kNone) dd_of_cell_[c] = d;
  }
}

int Footprint::region_index(const std::string& name) const {
  for (int r = 0; r < num_regions(); ++r)
    if (spec_.regions[r].name == name) return r;
  return kNone;
}

double Footprint::weight(int cell, Band band) const {
  const int r = region_of_cell_[cell];
  return r == kNone ? 0.0 : spec_.regions[r].weights[band_index(band)];
}

int Footprint::num_cells_in(int region) const {
  int count = 0;
  for (int r : region_of_cell_) count += (r == region);
  return count;
}

}  // namespace fbsched::sky
