// Target-of-opportunity alerts at rubin_scheduler's rates (targetofo/gen_events.py; the numbers are its, the
// code our own). Every draw comes from one seeded stream per event family, so adding or removing a family
// leaves the others' events unchanged.
#include "fbsched/sim/too_generator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "fbsched/astro/angles.hpp"
#include "fbsched/astro/ephemeris.hpp"
#include "fbsched/astro/frame.hpp"
#include "fbsched/sky/grid.hpp"
#include "fbsched/util/error.hpp"
#include "fbsched/util/random.hpp"

namespace fbsched::sim {

namespace {

constexpr double kDaysPerTenYears = 3652.5;

struct Case {
  const char* kind;
  const char* sequence;
  int per_o5;  // triggers over O5 at scale 1 (rubin's case_2_nt), before its x3
  double area_deg2;
};
// gen_gw_events, gen_bbh_events, gen_lensed_BNS: counts and areas per case.
constexpr Case kGwCases[] = {{"GW_case_A", "gw_case_a", 9, 30.0},
                             {"GW_case_B", "gw_case_bc", 15, 50.0},
                             {"GW_case_C", "gw_case_bc", 24, 100.0},
                             {"GW_case_D", "gw_case_de", 6, 250.0},
                             {"GW_case_E", "gw_case_de", 12, 500.0},
                             {"BBH_case_A", "bbh", 9, 10.0},
                             {"BBH_case_B", "bbh", 6, 20.0},
                             {"BBH_case_C", "bbh", 6, 30.0},
                             {"lensed_BNS_case_A", "lensed_bns_a", 1, 900.0},
                             {"lensed_BNS_case_B", "lensed_bns_b", 1, 15.0}};

// Uniform on the sphere (mathworld SpherePointPicking, as rubin draws).
void sphere_point(std::mt19937_64& g, double* ra_deg, double* dec_deg) {
  *ra_deg = 360.0 * util::uniform01(g);
  *dec_deg = astro::rad2deg(std::acos(2.0 * util::uniform01(g) - 1.0) - 0.5 * M_PI);
}

// rubin's radius of a case: a flat disc of the case's area.
double radius_of(double area_deg2) {
  return std::sqrt(area_deg2 / M_PI);
}

// k distinct integers from [0, n), in increasing order (a partial Fisher-Yates shuffle).
std::vector<int> choose(std::mt19937_64& g, int n, int k) {
  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 0);
  k = std::min(k, n);
  for (int i = 0; i < k; ++i) {
    const int j = i + static_cast<int>(util::uniform01(g) * (n - i));
    std::swap(all[i], all[j]);
  }
  all.resize(k);
  std::sort(all.begin(), all.end());
  return all;
}

}  // namespace

std::vector<DrawnEvent> draw_too_events(const TooDrawParams& p) {
  if (!(p.years > 0.0 && p.years <= 30.0)) throw Error(fmt::format("--years {} is not in (0, 30]", p.years));
  if (!(p.scale >= 0.0 && p.scale <= 100.0))
    throw Error(fmt::format("--scale {} is not in [0, 100]", p.scale));
  const double start = p.start_mjd, end = p.start_mjd + 365.25 * p.years;
  std::vector<DrawnEvent> out;
  auto add = [&](DrawnEvent e) {
    if (e.mjd >= start && e.mjd < end) out.push_back(std::move(e));
  };
  std::int64_t family = 0;
  // Gravitational waves (GW, BBH, lensed BNS): 3 x scale x the case's count, uniform over O5 (rubin draws
  // them over O5 whatever the survey's dates; those outside the survey are dropped).
  if (p.gw)
    for (const Case& c : kGwCases) {
      std::mt19937_64 g = util::make_stream(p.seed, util::Stream::kTooEvents, family++);
      const int n = static_cast<int>(std::lround(3.0 * p.scale * c.per_o5));
      for (int i = 0; i < n; ++i) {
        DrawnEvent e;
        e.kind = c.kind;
        e.sequence = c.sequence;
        sphere_point(g, &e.ra_deg, &e.dec_deg);
        e.mjd = p.o5_start_mjd + util::uniform01(g) * (p.o5_end_mjd - p.o5_start_mjd);
        e.area_deg2 = c.area_deg2;
        e.radius_deg = radius_of(c.area_deg2);
        add(std::move(e));
      }
    }
  else
    family += std::size(kGwCases);
  // Neutrino alerts: 160 per ten years, uniform over the survey, points (radius 0).
  if (p.neutrino) {
    std::mt19937_64 g = util::make_stream(p.seed, util::Stream::kTooEvents, family);
    const int n = static_cast<int>(std::lround(160.0 * (end - start) / kDaysPerTenYears));
    for (int i = 0; i < n; ++i) {
      DrawnEvent e;
      e.kind = "neutrino";
      e.sequence = "neutrino";
      sphere_point(g, &e.ra_deg, &e.dec_deg);
      e.mjd = start + util::uniform01(g) * (end - start);
      add(std::move(e));
    }
  }
  ++family;
  // Solar-system alerts (gen_sso_events): 900 per ten years, 2 deg radius, one a night at most; three
  // quarters near the Sun for twilight (on every fourth night, solar elongation drawn from N(43.3, 2.05) deg
  // +- 0.5 deg, ecliptic latitude -40 to +15 deg), the rest at night (elongation 90 to 160 deg, ecliptic
  // latitude -80 to +25 deg). rubin alerts them at 00:00 UTC, early evening at Cerro Pachon (19:17 local
  // mean time); here at 19:17 local mean time at any site.
  if (p.solar_system) {
    std::mt19937_64 g = util::make_stream(p.seed, util::Stream::kTooEvents, family);
    const int nights = static_cast<int>(end - start);
    const int n = static_cast<int>(std::lround(900.0 * (end - start) / kDaysPerTenYears));
    const int n_twilight = static_cast<int>(0.75 * n);     // rubin's int(n_events * twi_fraction)
    const sky::SkyGrid grid = sky::SkyGrid::healpix(128);  // rubin picks nside 128 pixel centres
    const double noon = p.site.local_noon_day_fraction();
    auto evening = [&](int night) {
      const double day = std::floor(start - noon + 0.5);  // the local day the survey starts on
      return day + noon + night + (7.0 + 17.0 / 60.0) / 24.0;
    };
    auto place = [&](double mjd, double elong_lo_deg, double elong_hi_deg, double ecl_lo_deg,
                     double ecl_hi_deg, const char* kind, const char* sequence) {
      const astro::Vec3 sun = astro::sun_position(astro::make_frame(p.site, mjd, p.dut1_s)).icrs_unit;
      std::vector<int> good;
      const double cos_lo = std::cos(astro::deg2rad(elong_lo_deg)),
                   cos_hi = std::cos(astro::deg2rad(elong_hi_deg));
      for (int c = 0; c < grid.size(); ++c) {
        const double cs = astro::dot(grid.unit(c), sun);
        const double b = astro::rad2deg(grid.ecl_lat_rad(c));
        if (cs < cos_lo && cs > cos_hi && b > ecl_lo_deg && b < ecl_hi_deg) good.push_back(c);
      }
      if (good.empty()) return;
      const int c = good[static_cast<std::size_t>(util::uniform01(g) * good.size())];
      DrawnEvent e;
      e.kind = kind;
      e.sequence = sequence;
      e.mjd = mjd;
      e.ra_deg = astro::rad2deg(grid.ra_rad(c));
      e.dec_deg = astro::rad2deg(grid.dec_rad(c));
      e.radius_deg = 2.0;
      e.area_deg2 = M_PI * 4.0;
      add(std::move(e));
    };
    // Every fourth night from the second (rubin: arange(0, n_nights, 4) + 1).
    const std::vector<int> twi = choose(g, (nights + 3) / 4, n_twilight);
    for (int k : twi) {
      const double elong = 43.3 + 2.05 * util::standard_normal(g);
      place(evening(4 * k + 1), elong - 0.5, elong + 0.5, -40.0, 15.0, "SSO_twilight",
            "solar_system_twilight");
    }
    for (int k : choose(g, nights, n - n_twilight))
      place(evening(k), 90.0, 160.0, -80.0, 25.0, "SSO_night", "solar_system");
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const DrawnEvent& a, const DrawnEvent& b) { return a.mjd < b.mjd; });
  // Ids by kind, numbered in alert order.
  std::vector<std::pair<std::string, int>> counts;
  for (DrawnEvent& e : out) {
    auto it = std::find_if(counts.begin(), counts.end(), [&](const auto& c) { return c.first == e.kind; });
    if (it == counts.end()) it = counts.insert(counts.end(), {e.kind, 0});
    e.id = fmt::format("{}_{:04d}", e.kind, it->second++);
  }
  return out;
}

}  // namespace fbsched::sim
