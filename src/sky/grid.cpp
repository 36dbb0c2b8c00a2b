#include "fbsched/sky/grid.hpp"

#include <erfa.h>
#include <erfam.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "fbsched/util/csv.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::sky {

using astro::kPi;

SkyGrid SkyGrid::healpix(int nside) {
  if (nside < 1 || nside > 8192 || (nside & (nside - 1)) != 0)
    throw Error(fmt::format("HEALPix nside {} is not a power of two in [1, 8192]", nside));
  SkyGrid g;
  g.nside_ = nside;
  g.base_ = std::make_shared<T_Healpix_Base<int>>(nside, RING, SET_NSIDE);
  const int n = g.base_->Npix();
  g.ids_.resize(n);
  g.ra_rad_.resize(n);
  g.dec_rad_.resize(n);
  for (int p = 0; p < n; ++p) {
    const pointing ptg = g.base_->pix2ang(p);
    g.ids_[p] = p;
    g.ra_rad_[p] = ptg.phi;
    g.dec_rad_[p] = 0.5 * kPi - ptg.theta;
  }
  g.fill_coordinates();
  return g;
}

SkyGrid SkyGrid::fields(std::vector<std::int64_t> ids, const std::vector<double>& ra_deg,
                        const std::vector<double>& dec_deg) {
  if (ids.empty()) throw Error("field list is empty");
  if (ids.size() != ra_deg.size() || ids.size() != dec_deg.size())
    throw Error("field list columns differ in length");
  SkyGrid g;
  {
    std::vector<std::int64_t> sorted = ids;
    std::sort(sorted.begin(), sorted.end());
    const auto dup = std::adjacent_find(sorted.begin(), sorted.end());
    if (dup != sorted.end()) throw Error(fmt::format("field list: id {} appears more than once", *dup));
  }
  g.ids_ = std::move(ids);
  for (std::size_t i = 0; i < ra_deg.size(); ++i) {
    if (!(dec_deg[i] >= -90.0 && dec_deg[i] <= 90.0))
      throw Error(fmt::format("field {}: dec {} is out of range [-90, 90]", g.ids_[i], dec_deg[i]));
    g.ra_rad_.push_back(astro::wrap_2pi(astro::deg2rad(ra_deg[i])));
    g.dec_rad_.push_back(astro::deg2rad(dec_deg[i]));
  }
  g.fill_coordinates();
  return g;
}

SkyGrid SkyGrid::fields_from_csv(const std::string& path) {
  const util::CsvTable t = util::read_csv(path);
  const int cid = t.column("id");
  const int cra = t.find_column("ra_deg") >= 0 ? t.column("ra_deg") : t.column("ra");
  const int cdec = t.find_column("dec_deg") >= 0 ? t.column("dec_deg") : t.column("dec");
  std::vector<std::int64_t> ids;
  std::vector<double> ra, dec;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    // An id is an integer that fits (found by fuzz_csv: 3e115 cast to an integer is undefined behaviour).
    const double id = t.number(r, cid);
    if (!(id == std::floor(id) && std::fabs(id) < 9.0e15))
      t.fail_row(r, fmt::format("id {} is not an integer below 9e15", id));
    ids.push_back(static_cast<std::int64_t>(id));
    ra.push_back(t.number(r, cra));
    if (!std::isfinite(ra.back())) t.fail_row(r, fmt::format("ra {} is not finite", ra.back()));
    dec.push_back(t.number(r, cdec));
    if (!(dec.back() >= -90.0 && dec.back() <= 90.0))
      t.fail_row(r, fmt::format("dec {} is out of range", dec.back()));
  }
  if (ids.empty()) throw Error(fmt::format("{}: no fields", path));
  return fields(std::move(ids), ra, dec);
}

void SkyGrid::fill_coordinates() {
  const std::size_t n = ra_rad_.size();
  gal_l_rad_.resize(n);
  gal_b_rad_.resize(n);
  ecl_lon_rad_.resize(n);
  ecl_lat_rad_.resize(n);
  unit_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    unit_[i] = astro::unit_vector(ra_rad_[i], dec_rad_[i]);
    eraIcrs2g(ra_rad_[i], dec_rad_[i], &gal_l_rad_[i], &gal_b_rad_[i]);
    // Ecliptic of J2000 (IAU 2006 precession): the regions are defined on the fixed J2000 sky.
    eraEqec06(ERFA_DJ00, 0.0, ra_rad_[i], dec_rad_[i], &ecl_lon_rad_[i], &ecl_lat_rad_[i]);
  }
}

void SkyGrid::query_disc(double ra_rad, double dec_rad, double radius_rad, std::vector<int>& out) const {
  if (base_) {
    rangeset<int> pix;
    base_->query_disc(pointing(0.5 * kPi - dec_rad, astro::wrap_2pi(ra_rad)), radius_rad, pix);
    for (std::size_t r = 0; r < pix.nranges(); ++r)
      for (int p = pix.ivbegin(r); p < pix.ivend(r); ++p) out.push_back(p);
    return;
  }
  // Field lists are small (thousands): a dot-product scan is a few microseconds.
  const astro::Vec3 c = astro::unit_vector(ra_rad, dec_rad);
  const double cos_r = std::cos(radius_rad);
  for (int i = 0; i < size(); ++i)
    if (astro::dot(unit_[i], c) >= cos_r) out.push_back(i);
}

std::vector<int> SkyGrid::query_disc(double ra_rad, double dec_rad, double radius_rad) const {
  std::vector<int> out;
  query_disc(ra_rad, dec_rad, radius_rad, out);
  return out;
}

int SkyGrid::cell_at(double ra_rad, double dec_rad) const {
  if (base_) return base_->ang2pix(pointing(0.5 * kPi - dec_rad, astro::wrap_2pi(ra_rad)));
  const astro::Vec3 c = astro::unit_vector(ra_rad, dec_rad);
  int best = 0;
  double best_dot = -2.0;
  for (int i = 0; i < size(); ++i) {
    const double d = astro::dot(unit_[i], c);
    if (d > best_dot) {
      best_dot = d;
      best = i;
    }
  }
  return best;
}

astro::Vec3 SkyGrid::turned_centre(int cell, const astro::Mat3& rot) const {
  double lon = 0.0, lat = 0.0;
  astro::to_spherical(astro::mul_transpose(rot, unit_[cell]), &lon, &lat);
  return astro::mul(rot, unit_[cell_at(lon, lat)]);
}

}  // namespace fbsched::sky
