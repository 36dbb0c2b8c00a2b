#pragma once
// Survey regions on the grid: ordered rules, each cell taking the first rule it meets, with per-band target
// weights; deep drilling fields flag the cells within the field of view of their centres. The paper's WFD,
// GP, SCP, NES (REFERENCE.md section 7) are dec / |b| / |beta| bands; the Rubin baseline's footprint (issue
// 25; rubin_scheduler scheduler/utils/sky_area.py) also needs RA ranges, discs (the Magellanic Clouds,
// Virgo), galactic-longitude ranges and a galactic-latitude width that narrows away from the Galactic centre
// (the bulge). Several rules may name one region (their union: the LMC, the SMC and the bridge between
// them). The weights can instead come from a HEALPix map per band, resampled onto the grid; the rules then
// still name each cell's region.
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "fbsched/sky/bands.hpp"
#include "fbsched/sky/grid.hpp"

namespace fbsched::sky {

struct Disc {
  double ra_deg = 0.0, dec_deg = 0.0, radius_deg = 0.0;
};

// Where a rule looks: every coordinate of a cell (degrees; l and RA in [0, 360)).
struct CellCoordinates {
  double ra_deg = 0.0, dec_deg = 0.0, gal_l_deg = 0.0, gal_b_deg = 0.0, ecl_lat_deg = 0.0;
};

struct RegionRule {
  std::string name;
  double dec_min_deg = -90.0;  // dec_min_deg <= dec < dec_max_deg
  double dec_max_deg = 90.0;
  double abs_gal_lat_max_deg = 90.0;  // |b| < this
  double abs_ecl_lat_max_deg = 90.0;  // |beta| < this
  double abs_gal_lat_min_deg = 0.0;   // |b| >= this (a WFD that avoids the plane)
  double gal_lat_min_deg = -90.0;     // gal_lat_min_deg <= b < gal_lat_max_deg (signed)
  double gal_lat_max_deg = 90.0;
  double ecl_lat_min_deg = -90.0;  // ecl_lat_min_deg <= beta < ecl_lat_max_deg (signed)
  double ecl_lat_max_deg = 90.0;
  // RA and galactic longitude ranges [min, max), wrapping through 0 when min > max (l 335 to 25: the bulge).
  double ra_min_deg = 0.0, ra_max_deg = 360.0;
  double gal_lon_min_deg = 0.0, gal_lon_max_deg = 360.0;
  // A latitude width that narrows linearly from the middle of the longitude range to its ends (rubin's
  // bulge "diamond": 12 deg at l = 0, 4 deg at l = 335 and 25): |b| < centre + (end - centre) |dl| / half
  // range. NaN: no such limit.
  double gal_lat_centre_width_deg = NAN, gal_lat_end_width_deg = NAN;
  // Inside at least one disc (none: no disc limit).
  std::vector<Disc> discs;
  std::array<double, kNumBands> weights{};

  bool contains(const CellCoordinates& c) const;
  // The paper's three coordinates only (every other limit at its default).
  bool contains(double dec_deg, double gal_b_deg, double ecl_lat_deg) const;
};

struct DDField {
  std::string name;
  double ra_deg = 0.0;
  double dec_deg = 0.0;
};

// Target weights per band from a HEALPix map (RING order), at any nside.
struct WeightMap {
  int nside = 0;  // 0: no map
  std::array<std::vector<double>, kNumBands> weights;
  std::string source;    // the file, for messages
  BandNames band_names;  // the telescope's: a CSV map has a column per band by its name
};

struct FootprintSpec {
  std::vector<RegionRule> regions;  // rules, in order; a name may repeat (one region, several rules)
  std::vector<DDField> dd_fields;
  double fov_radius_deg = 1.75;
  WeightMap map;  // when given, the weights of every cell (the rules still name the regions)
  // Throws Error on an empty name, an inverted range, a negative weight, a region named twice with other
  // weights, or a map of the wrong size.
  void validate() const;
};

class Footprint {
 public:
  static constexpr int kNone = -1;
  Footprint(const SkyGrid& grid, FootprintSpec spec);

  // Regions, distinct by name, in the order their first rule appears.
  int num_regions() const { return static_cast<int>(first_rule_.size()); }
  // A region's (first) rule: its name and weights.
  const RegionRule& region(int index) const { return spec_.regions.at(first_rule_.at(index)); }
  // Index of a region by name, or kNone.
  int region_index(const std::string& name) const;
  // The region of a cell, or kNone when it is in no region.
  int region_of(int cell) const { return region_of_cell_[cell]; }
  // The cell's target weight in a band: from the map when there is one, else its region's weight (0 outside
  // every region).
  double weight(int cell, Band band) const;
  int num_cells_in(int region) const;

  int num_dd_fields() const { return static_cast<int>(spec_.dd_fields.size()); }
  const DDField& dd_field(int index) const { return spec_.dd_fields.at(index); }
  // The DD field whose field of view holds the cell, or kNone.
  int dd_of(int cell) const { return dd_of_cell_[cell]; }
  const std::vector<int>& dd_cells(int index) const { return dd_cells_.at(index); }
  const FootprintSpec& spec() const { return spec_; }

 private:
  FootprintSpec spec_;
  std::vector<int> first_rule_;  // per region
  std::vector<int> region_of_cell_;
  std::vector<int> dd_of_cell_;
  std::vector<std::vector<int>> dd_cells_;
  std::array<std::vector<double>, kNumBands> map_weight_;  // per cell, when the spec has a map
};

// A map's values resampled onto the grid: the mean of the map pixels whose centres fall in each cell when
// the map is at least as fine as the grid, else the map pixel at each cell's centre.
std::vector<double> resample_to_grid(const SkyGrid& grid, int map_nside,
                                     const std::vector<double>& ring_values);

}  // namespace fbsched::sky
