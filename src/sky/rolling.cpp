#include "fbsched/sky/rolling.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "fbsched/astro/angles.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::sky {

void RollingParams::validate() const {
  if (!enabled) return;
  if (!(nslice >= 1 && nslice <= 12))
    throw Error(fmt::format("footprint.rolling.nslice {} is not in [1, 12]", nslice));
  if (!(strength >= 0.0 && strength <= 1.0))
    throw Error(fmt::format("footprint.rolling.strength {} is not in [0, 1]", strength));
  if (n_constant_start < 0 || n_constant_end < 0 || n_cycles < 0)
    throw Error("footprint.rolling: seasons and cycles must not be negative");
  if (!(period_days > 0.0)) throw Error("footprint.rolling.period_days must be positive");
}

double RollingTargets::step_slopes(const std::vector<double>& steps, double t_days, double period_days) {
  if (t_days < 0.0 || steps.empty()) return 0.0;
  const int last = static_cast<int>(steps.size()) - 1;
  const int season = std::min(static_cast<int>(std::floor(t_days / period_days)), last);
  // plateaus = cumsum(steps) - steps[0]: the rise of seasons 1 .. season.
  double plateau = 0.0;
  for (int k = 1; k <= season; ++k) plateau += steps[k];
  const double tphased = std::fmod(t_days, period_days);
  if (season < last && tphased > 0.5 * period_days)
    plateau += (tphased - 0.5 * period_days) * steps[season + 1] / (0.5 * period_days);
  return plateau;
}

RollingTargets::RollingTargets(const sky::SkyGrid& grid, const sky::Footprint& footprint,
                               const RollingParams& p)
    : p_(p) {
  p_.validate();
  const int n = grid.size();
  strip_.assign(n, -1);
  delayed_.assign(n, 0);
  phase_days_.resize(n);
  const double two_pi = 2.0 * astro::kPi;
  for (int c = 0; c < n; ++c) {
    // rubin Footprint: phase = (-ra + sun_ra_start + pi/2) mod 2 pi, in days of the period.
    double ph = std::fmod(-grid.ra_rad(c) + p_.sun_ra_start_rad + 0.5 * astro::kPi, two_pi);
    if (ph < 0.0) ph += two_pi;
    phase_days_[c] = ph * p_.period_days / two_pi;
  }
  // The season rates (make_rolling_footprints): U in a strip's high season, D in its low ones.
  const double d = 1.0 - p_.strength, u = p_.nslice - d * (p_.nslice - 1);
  std::vector<double> rolling(p_.nslice, d);
  rolling[0] = u;
  for (int delayed = 0; delayed < 2; ++delayed) {
    slopes_[delayed].resize(p_.nslice);
    for (int i = 0; i < p_.nslice; ++i) {
      std::vector<double> roll(p_.nslice);
      for (int k = 0; k < p_.nslice; ++k) roll[(k + i) % p_.nslice] = rolling[k];  // np.roll(rolling, i)
      if (p_.uniform) roll.push_back(1.0);
      if (delayed && p_.uniform && roll.size() >= 2) std::swap(roll.front(), roll.back());
      std::vector<double>& s = slopes_[delayed][i];
      s.assign(p_.n_constant_start, 1.0);
      for (int c = 0; c < p_.n_cycles; ++c) s.insert(s.end(), roll.begin(), roll.end());
      s.insert(s.end(), p_.n_constant_end, 1.0);
    }
  }
  line_.assign(slopes_[0].empty() ? 1 : std::max<std::size_t>(slopes_[0][0].size(), 12), 1.0);
  if (!p_.enabled) return;
  const int region = footprint.region_index(p_.region);
  if (region == sky::Footprint::kNone)
    throw Error(fmt::format("footprint.rolling.region '{}' is not a footprint region", p_.region));
  // slice_quad_galactic_cut: each galactic half of the region, in HEALPix (RING: north to south) order, cut
  // into 2 nslice runs of equal count; strip j takes runs j, j + nslice, ...
  for (int north = 0; north < 2; ++north) {
    std::vector<int> cells;
    for (int c = 0; c < n; ++c)
      if (footprint.region_of(c) == region && footprint.dd_of(c) == sky::Footprint::kNone &&
          (grid.gal_b_rad(c) >= 0.0) == (north == 1))
        cells.push_back(c);
    const std::size_t count = cells.size();
    const int runs = 2 * p_.nslice;
    for (std::size_t k = 0; k < count; ++k) {
      const int run = std::min(runs - 1, static_cast<int>(k * runs / std::max<std::size_t>(count, 1)));
      strip_[cells[k]] = run % p_.nslice;
    }
  }
  // The delayed half (uniform): RA within 90 deg of the antisolar point at the start, [sun + 90, sun + 270].
  for (int c = 0; c < n; ++c) {
    if (strip_[c] < 0 || !p_.uniform) continue;
    double dra = std::fmod(grid.ra_rad(c) - p_.sun_ra_start_rad, two_pi);
    if (dra < 0.0) dra += two_pi;
    delayed_[c] = dra > 0.5 * astro::kPi && dra < 1.5 * astro::kPi;
  }
}

double RollingTargets::factor(int cell, double mjd) const {
  const double t = mjd - p_.mjd_start + phase_days_[cell];
  const int s = strip_[cell];
  return step_slopes(s < 0 ? line_ : slopes_[delayed_[cell]][s], t, p_.period_days);
}

}  // namespace fbsched::sky
