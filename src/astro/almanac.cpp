#include "fbsched/astro/almanac.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include "fbsched/astro/ephemeris.hpp"
#include "fbsched/astro/frame.hpp"

namespace fbsched::astro {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

double find_root(const std::function<double(double)>& f, double a, double b, double fa, double fb,
                 double tol) {
  int side = 0;
  for (int iter = 0; iter < 100 && (b - a) > tol; ++iter) {
    const double c = (fa * b - fb * a) / (fa - fb);
    const double fc = f(c);
    if (fc == 0.0) return c;
    if ((fc < 0) == (fb < 0)) {
      b = c;
      fb = fc;
      if (side == -1) fa *= 0.5;  // Illinois: halve the stale end to keep convergence superlinear
      side = -1;
    } else {
      a = c;
      fa = fc;
      if (side == 1) fb *= 0.5;
      side = 1;
    }
    // Guard against false position stalling at one end: bisect when the bracket shrinks slowly.
    if (iter % 6 == 5) {
      const double m = 0.5 * (a + b);
      const double fm = f(m);
      if ((fm < 0) == (fa < 0)) {
        a = m;
        fa = fm;
      } else {
        b = m;
        fb = fm;
      }
    }
  }
  return 0.5 * (a + b);
}

Almanac::Almanac(Site site, AlmanacOptions options) : site_(std::move(site)), options_(options) {
  site_.validate();
}

double Almanac::sun_alt_rad(double mjd) const {
  return sun_position(make_frame(site_, mjd, options_.dut1_s)).alt_rad;
}
double Almanac::moon_alt_rad(double mjd) const {
  return moon_position(make_frame(site_, mjd, options_.dut1_s)).alt_rad;
}

double Almanac::window_start(double mjd) const {
  const double L = site_.local_noon_day_fraction();
  return std::floor(mjd - L) + L;
}

namespace {

struct Crossings {
  double descending = kNaN;
  double ascending = kNaN;
};

// Scans samples of alt(t) for the first descending and first ascending crossing of level.
Crossings crossings(const std::vector<double>& t, const std::vector<double>& alt, double level,
                    const std::function<double(double)>& alt_fn, double tol_days) {
  Crossings out;
  auto g = [&](double x) { return alt_fn(x) - level; };
  for (std::size_t k = 0; k + 1 < t.size(); ++k) {
    const double fa = alt[k] - level, fb = alt[k + 1] - level;
    if ((fa > 0) == (fb > 0)) continue;
    if (fa > 0 && std::isnan(out.descending)) out.descending = find_root(g, t[k], t[k + 1], fa, fb, tol_days);
    if (fa <= 0 && std::isnan(out.ascending)) out.ascending = find_root(g, t[k], t[k + 1], fa, fb, tol_days);
  }
  return out;
}

}  // namespace

NightTimes Almanac::night_containing(double mjd) const {
  NightTimes n;
  n.noon_start_mjd = window_start(mjd);
  n.noon_end_mjd = n.noon_start_mjd + 1.0;
  const double step = options_.scan_step_min / 1440.0;
  const int count = static_cast<int>(std::ceil(1.0 / step));
  std::vector<double> t(count + 1), sun(count + 1), moon(count + 1);
  for (int k = 0; k <= count; ++k) {
    t[k] = n.noon_start_mjd + std::min(1.0, k * step);
    const Frame f = make_frame(site_, t[k], options_.dut1_s);
    sun[k] = sun_position(f).alt_rad;
    moon[k] = moon_position(f).alt_rad;
  }
  const double tol = options_.tolerance_s / 86400.0;
  auto sun_fn = [this](double x) { return sun_alt_rad(x); };
  auto moon_fn = [this](double x) { return moon_alt_rad(x); };
  const Crossings rs = crossings(t, sun, deg2rad(options_.rise_set_alt_deg), sun_fn, tol);
  const Crossings nt = crossings(t, sun, deg2rad(options_.night_sun_alt_deg), sun_fn, tol);
  const Crossings tw = crossings(t, sun, deg2rad(options_.twilight_sun_alt_deg), sun_fn, tol);
  const Crossings mn = crossings(t, moon, deg2rad(options_.rise_set_alt_deg), moon_fn, tol);
  n.sunset_mjd = rs.descending;
  n.sunrise_mjd = rs.ascending;
  n.evening_night_mjd = nt.descending;
  n.morning_night_mjd = nt.ascending;
  n.evening_twilight18_mjd = tw.descending;
  n.morning_twilight18_mjd = tw.ascending;
  n.moonset_mjd = mn.descending;
  n.moonrise_mjd = mn.ascending;
  return n;
}

NightClock::NightClock(const Almanac& almanac, double survey_start_mjd)
    : start_mjd_(survey_start_mjd), noon_fraction_(almanac.site().local_noon_day_fraction()) {
  first_window_ = static_cast<long>(std::floor(survey_start_mjd - noon_fraction_));
  const NightTimes n = almanac.night_containing(survey_start_mjd);
  // A start after that window's sunset (or in a window without one) begins with the next night.
  if (!(survey_start_mjd <= n.sunset_mjd)) ++first_window_;
}

int NightClock::night_index(double mjd) const {
  return static_cast<int>(static_cast<long>(std::floor(mjd - noon_fraction_)) - first_window_);
}

double NightClock::window_start(int night) const {
  return static_cast<double>(first_window_ + night) + noon_fraction_;
}

}  // namespace fbsched::astro
