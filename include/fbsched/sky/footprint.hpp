#pragma once
// Survey regions on the grid: the paper's WFD, GP, SCP, NES (REFERENCE.md section 7) as ordered rules, each
// cell taking the first rule it meets, with per-band target weights; deep drilling fields flag the cells
// within the field of view of their centres.
#include <array>
#include <string>
#include <vector>

#include "fbsched/sky/bands.hpp"
#include "fbsched/sky/grid.hpp"

namespace fbsched::sky {

struct RegionRule {
  std::string name;
  double dec_min_deg = -90.0;  // dec_min_deg <= dec < dec_max_deg
  double dec_max_deg = 90.0;
  double abs_gal_lat_max_deg = 90.0;  // |b| < this
  double abs_ecl_lat_max_deg = 90.0;  // |beta| < this
  std::array<double, kNumBands> weights{};

  bool contains(double dec_deg, double gal_b_deg, double ecl_lat_deg) const;
};

struct DDField {
  std::string name;
  double ra_deg = 0.0;
  double dec_deg = 0.0;
};

struct FootprintSpec {
  std::vector<RegionRule> regions;
  std::vector<DDField> dd_fields;
  double fov_radius_deg = 1.75;
  // Throws Error on an empty name, an inverted range, a negative weight or a duplicate name.
  void validate() const;
};

class Footprint {
 public:
  static constexpr int kNone = -1;
  Footprint(const SkyGrid& grid, FootprintSpec spec);

  int num_regions() const { return static_cast<int>(spec_.regions.size()); }
  const RegionRule& region(int index) const { return spec_.regions.at(index); }
  // Index of a region by name, or kNone.
  int region_index(const std::string& name) const;
  // The region of a cell, or kNone when it is in no region.
  int region_of(int cell) const { return region_of_cell_[cell]; }
  // The cell's target weight in a band: its region's weight, 0 outside every region.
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
  std::vector<int> region_of_cell_;
  std::vector<int> dd_of_cell_;
  std::vector<std::vector<int>> dd_cells_;
};

}  // namespace fbsched::sky
