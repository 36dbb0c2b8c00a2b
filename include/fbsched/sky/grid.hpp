#pragma once
// The decision grid: HEALPix cells (RING ordering) or a user field list, with centres in equatorial
// (ICRS), galactic and ecliptic (J2000) coordinates, and fast queries of the cells inside a circle.
#include <healpix_base.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "fbsched/astro/angles.hpp"

namespace fbsched::sky {

class SkyGrid {
 public:
  // nside must be a power of two from 1 to 8192 (fbsched's configurations use 16 to 128).
  static SkyGrid healpix(int nside);
  // A field list: ids with centres (degrees).
  static SkyGrid fields(std::vector<std::int64_t> ids, const std::vector<double>& ra_deg,
                        const std::vector<double>& dec_deg);
  // A field list from a CSV with columns id, ra_deg (or ra), dec_deg (or dec).
  static SkyGrid fields_from_csv(const std::string& path);

  int size() const { return static_cast<int>(ra_rad_.size()); }
  bool is_healpix() const { return nside_ > 0; }
  int nside() const { return nside_; }
  std::int64_t id(int cell) const { return ids_[cell]; }

  double ra_rad(int cell) const { return ra_rad_[cell]; }
  double dec_rad(int cell) const { return dec_rad_[cell]; }
  double gal_l_rad(int cell) const { return gal_l_rad_[cell]; }
  double gal_b_rad(int cell) const { return gal_b_rad_[cell]; }
  double ecl_lon_rad(int cell) const { return ecl_lon_rad_[cell]; }
  double ecl_lat_rad(int cell) const { return ecl_lat_rad_[cell]; }
  const astro::Vec3& unit(int cell) const { return unit_[cell]; }
  const std::vector<astro::Vec3>& units() const { return unit_; }

  // Cells whose centres lie within radius of (ra, dec), appended to out in increasing order.
  void query_disc(double ra_rad, double dec_rad, double radius_rad, std::vector<int>& out) const;
  std::vector<int> query_disc(double ra_rad, double dec_rad, double radius_rad) const;
  // The cell containing (HEALPix) or nearest to (fields) a direction.
  int cell_at(double ra_rad, double dec_rad) const;
  // The grid turned by rot: its centre whose cell holds this grid's centre of cell, R u(c') with c' the cell
  // holding R^T u(cell) (a nightly spun field tessellation observes a chosen cell at its nearest field).
  astro::Vec3 turned_centre(int cell, const astro::Mat3& rot) const;

 private:
  void fill_coordinates();
  int nside_ = 0;
  std::shared_ptr<const T_Healpix_Base<int>> base_;
  std::vector<std::int64_t> ids_;
  std::vector<double> ra_rad_, dec_rad_, gal_l_rad_, gal_b_rad_, ecl_lon_rad_, ecl_lat_rad_;
  std::vector<astro::Vec3> unit_;
};

}  // namespace fbsched::sky
