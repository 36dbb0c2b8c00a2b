#include "fbsched/sky/footprint.hpp"

#include <fmt/format.h>
#include <healpix_base.h>
#include <pointing.h>

#include <cmath>
#include <map>

#include "fbsched/astro/angles.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::sky {
namespace {

// x in [lo, hi), on a circle of 360 deg when lo > hi (a range through 0); [0, 360) is everything.
bool in_circular_range(double x_deg, double lo_deg, double hi_deg) {
  if (lo_deg <= 0.0 && hi_deg >= 360.0) return true;
  return lo_deg <= hi_deg ? (x_deg >= lo_deg && x_deg < hi_deg) : (x_deg >= lo_deg || x_deg < hi_deg);
}

// The angular distance of (ra, dec) from a disc's centre, in degrees (haversine: exact near 0).
double distance_deg(double ra_deg, double dec_deg, const Disc& d) {
  const double p1 = astro::deg2rad(dec_deg), p2 = astro::deg2rad(d.dec_deg);
  const double dl = astro::deg2rad(ra_deg - d.ra_deg);
  const double s = std::sin(0.5 * (p2 - p1)), t = std::sin(0.5 * dl);
  const double h = s * s + std::cos(p1) * std::cos(p2) * t * t;
  return astro::rad2deg(2.0 * std::asin(std::min(1.0, std::sqrt(h))));
}

// lo <= x < hi, with an upper limit at the pole (90) including the pole.
bool in_range(double x, double lo, double hi) {
  return x >= lo && (hi >= 90.0 ? x <= hi : x < hi);
}

double wrap360(double x_deg) {
  const double w = std::fmod(x_deg, 360.0);
  return w < 0.0 ? w + 360.0 : w;
}

}  // namespace

bool RegionRule::contains(const CellCoordinates& c) const {
  if (!(c.dec_deg >= dec_min_deg && c.dec_deg < dec_max_deg)) return false;
  const double abs_b = std::fabs(c.gal_b_deg);
  if (!(abs_b < abs_gal_lat_max_deg && abs_b >= abs_gal_lat_min_deg)) return false;
  if (!in_range(c.gal_b_deg, gal_lat_min_deg, gal_lat_max_deg)) return false;
  if (!(std::fabs(c.ecl_lat_deg) < abs_ecl_lat_max_deg)) return false;
  if (!in_range(c.ecl_lat_deg, ecl_lat_min_deg, ecl_lat_max_deg)) return false;
  if (!in_circular_range(wrap360(c.ra_deg), ra_min_deg, ra_max_deg)) return false;
  if (!in_circular_range(wrap360(c.gal_l_deg), gal_lon_min_deg, gal_lon_max_deg)) return false;
  if (std::isfinite(gal_lat_centre_width_deg)) {
    // rubin_scheduler sky_area.py _set_bulge_diamond: the width falls linearly from the range's middle.
    const double length = std::fmod(gal_lon_max_deg - gal_lon_min_deg + 360.0, 360.0);
    const double half = 0.5 * (length > 0.0 ? length : 360.0);
    const double centre = std::fmod(gal_lon_min_deg + half, 360.0);
    double dl = std::fabs(c.gal_l_deg - centre);
    if (dl > 180.0) dl = 360.0 - dl;
    const double slope = (gal_lat_centre_width_deg - gal_lat_end_width_deg) / half;
    if (!(abs_b < std::fabs(gal_lat_centre_width_deg - slope * dl))) return false;
  }
  if (!discs.empty()) {
    bool inside = false;
    for (const Disc& d : discs) inside = inside || distance_deg(c.ra_deg, c.dec_deg, d) < d.radius_deg;
    if (!inside) return false;
  }
  return true;
}

bool RegionRule::contains(double dec_deg, double gal_b_deg, double ecl_lat_deg) const {
  return contains(CellCoordinates{0.0, dec_deg, 0.0, gal_b_deg, ecl_lat_deg});
}

void FootprintSpec::validate() const {
  std::map<std::string, const RegionRule*> first;
  auto range = [](const RegionRule& r, const char* what, double lo, double hi) {
    if (!(lo < hi))
      throw Error(fmt::format("footprint region '{}': {}_min_deg {} is not below {}_max_deg {}", r.name, what,
                              lo, what, hi));
  };
  auto circular = [](const RegionRule& r, const char* what, double lo, double hi) {
    if (!(lo >= 0.0 && lo <= 360.0 && hi >= 0.0 && hi <= 360.0 && lo != hi))
      throw Error(
          fmt::format("footprint region '{}': {} range [{}, {}) must lie in [0, 360] and not be empty",
                      r.name, what, lo, hi));
  };
  for (const auto& r : regions) {
    if (r.name.empty()) throw Error("footprint region with an empty name");
    range(r, "dec", r.dec_min_deg, r.dec_max_deg);
    range(r, "gal_lat", r.gal_lat_min_deg, r.gal_lat_max_deg);
    range(r, "ecl_lat", r.ecl_lat_min_deg, r.ecl_lat_max_deg);
    if (!(r.abs_gal_lat_min_deg >= 0.0 && r.abs_gal_lat_min_deg < r.abs_gal_lat_max_deg))
      throw Error(
          fmt::format("footprint region '{}': abs_gal_lat_min_deg {} is not in [0, abs_gal_lat_max_deg)",
                      r.name, r.abs_gal_lat_min_deg));
    circular(r, "RA", r.ra_min_deg, r.ra_max_deg);
    circular(r, "galactic longitude", r.gal_lon_min_deg, r.gal_lon_max_deg);
    if (std::isfinite(r.gal_lat_centre_width_deg) != std::isfinite(r.gal_lat_end_width_deg) ||
        (std::isfinite(r.gal_lat_centre_width_deg) &&
         !(r.gal_lat_centre_width_deg > 0.0 && r.gal_lat_end_width_deg >= 0.0 &&
           r.gal_lat_centre_width_deg <= 90.0 && r.gal_lat_end_width_deg <= 90.0)))
      throw Error(
          fmt::format("footprint region '{}': gal_lat_centre_width_deg and gal_lat_end_width_deg go "
                      "together, in (0, 90] and [0, 90]",
                      r.name));
    for (const Disc& d : r.discs)
      if (!(d.dec_deg >= -90.0 && d.dec_deg <= 90.0 && d.radius_deg > 0.0 && d.radius_deg <= 180.0 &&
            std::isfinite(d.ra_deg)))
        throw Error(fmt::format(
            "footprint region '{}': a disc needs dec in [-90, 90] and a radius in (0, 180]", r.name));
    for (double w : r.weights)
      if (!(w >= 0.0 && std::isfinite(w)))
        throw Error(
            fmt::format("footprint region '{}': weight {} is not a finite non-negative number", r.name, w));
    const auto [it, fresh] = first.emplace(r.name, &r);
    if (!fresh && it->second->weights != r.weights)
      throw Error(
          fmt::format("footprint region '{}' has rules with different weights (a region has one set "
                      "of weights)",
                      r.name));
  }
  for (const auto& d : dd_fields)
    if (!(d.dec_deg >= -90.0 && d.dec_deg <= 90.0))
      throw Error(fmt::format("DD field '{}': dec {} is out of range", d.name, d.dec_deg));
  if (!(fov_radius_deg > 0.0 && fov_radius_deg < 90.0))
    throw Error(fmt::format("field of view radius {} deg is out of range (0, 90)", fov_radius_deg));
  if (map.nside != 0) {
    const std::size_t npix =
        12ull * static_cast<std::size_t>(map.nside) * static_cast<std::size_t>(map.nside);
    for (int b = 0; b < kNumBands; ++b) {
      if (map.weights[b].size() != npix)
        throw Error(
            fmt::format("footprint map {}: band {} has {} values for nside {} ({} pixels)", map.source,
                        map.band_names.present(b) ? map.band_names.str(b) : std::string(1, kBandNames[b]),
                        map.weights[b].size(), map.nside, npix));
      for (double w : map.weights[b])
        if (!(w >= 0.0 && std::isfinite(w)))
          throw Error(fmt::format(
              "footprint map {}: band {} has a weight {} (weights are finite and not "
              "negative; a pixel outside the footprint is 0)",
              map.source, map.band_names.present(b) ? map.band_names.str(b) : std::string(1, kBandNames[b]),
              w));
    }
  }
}

std::vector<double> resample_to_grid(const SkyGrid& grid, int map_nside, const std::vector<double>& ring) {
  const T_Healpix_Base<int> base(map_nside, RING, SET_NSIDE);
  const int n = grid.size();
  std::vector<double> out(n, 0.0);
  const bool finer = !grid.is_healpix() || map_nside >= grid.nside();
  if (finer) {
    std::vector<int> count(n, 0);
    for (int p = 0; p < base.Npix(); ++p) {
      const pointing pt = base.pix2ang(p);
      const int c = grid.cell_at(pt.phi, 0.5 * astro::kPi - pt.theta);
      out[c] += ring[p];
      ++count[c];
    }
    for (int c = 0; c < n; ++c) {
      if (count[c] > 0) {
        out[c] /= count[c];
      } else {  // a field-list cell no map pixel centre is nearest to
        out[c] = ring[base.ang2pix(pointing(0.5 * astro::kPi - grid.dec_rad(c), grid.ra_rad(c)))];
      }
    }
  } else {
    for (int c = 0; c < n; ++c)
      out[c] = ring[base.ang2pix(pointing(0.5 * astro::kPi - grid.dec_rad(c), grid.ra_rad(c)))];
  }
  return out;
}

Footprint::Footprint(const SkyGrid& grid, FootprintSpec spec) : spec_(std::move(spec)) {
  spec_.validate();
  std::map<std::string, int> index_of_name;
  std::vector<int> region_of_rule(spec_.regions.size());
  for (std::size_t k = 0; k < spec_.regions.size(); ++k) {
    const auto [it, fresh] =
        index_of_name.emplace(spec_.regions[k].name, static_cast<int>(first_rule_.size()));
    if (fresh) first_rule_.push_back(static_cast<int>(k));
    region_of_rule[k] = it->second;
  }
  const int n = grid.size();
  region_of_cell_.assign(n, kNone);
  dd_of_cell_.assign(n, kNone);
  for (int c = 0; c < n; ++c) {
    const CellCoordinates cc{astro::rad2deg(grid.ra_rad(c)), astro::rad2deg(grid.dec_rad(c)),
                             astro::rad2deg(grid.gal_l_rad(c)), astro::rad2deg(grid.gal_b_rad(c)),
                             astro::rad2deg(grid.ecl_lat_rad(c))};
    for (std::size_t k = 0; k < spec_.regions.size(); ++k) {
      if (spec_.regions[k].contains(cc)) {
        region_of_cell_[c] = region_of_rule[k];
        break;
      }
    }
  }
  if (spec_.map.nside != 0)
    for (int b = 0; b < kNumBands; ++b)
      map_weight_[b] = resample_to_grid(grid, spec_.map.nside, spec_.map.weights[b]);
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
    if (region(r).name == name) return r;
  return kNone;
}

double Footprint::weight(int cell, Band band) const {
  if (spec_.map.nside != 0) return map_weight_[band_index(band)][cell];
  const int r = region_of_cell_[cell];
  return r == kNone ? 0.0 : region(r).weights[band_index(band)];
}

int Footprint::num_cells_in(int region) const {
  int count = 0;
  for (int r : region_of_cell_) count += (r == region);
  return count;
}

}  // namespace fbsched::sky
