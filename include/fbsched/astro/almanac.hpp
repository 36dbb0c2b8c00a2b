#pragma once
// The almanac of a night: sunset/sunrise, -12 and -18 deg twilights, moonrise/moonset, found by root
// finding on the unrefracted topocentric altitude. A night is the local noon-to-noon window.
#include <functional>
#include <optional>

#include "fbsched/astro/site.hpp"

namespace fbsched::astro {

struct AlmanacOptions {
  double night_sun_alt_deg = -12.0;     // night boundary (rubin ModelObservatory)
  double twilight_sun_alt_deg = -18.0;  // astronomical twilight
  double rise_set_alt_deg = -0.8333;    // disc centre at rise/set: 34' refraction + 16' semi-diameter
  double dut1_s = 0.0;
  double tolerance_s = 0.5;  // root-finding tolerance
  double scan_step_min = 20.0;
};

struct NightTimes {
  double noon_start_mjd = 0.0;  // local mean noon opening the window
  double noon_end_mjd = 0.0;
  // Events inside the window (NaN when the event does not happen in it, e.g. a polar day).
  double sunset_mjd, sunrise_mjd;
  double evening_night_mjd, morning_night_mjd;            // Sun at night_sun_alt_deg (-12)
  double evening_twilight18_mjd, morning_twilight18_mjd;  // Sun at twilight_sun_alt_deg (-18)
  double moonrise_mjd, moonset_mjd;                       // first rise and first set in the window
};

class Almanac {
 public:
  explicit Almanac(Site site, AlmanacOptions options = {});
  // The night whose local noon-to-noon window contains mjd.
  NightTimes night_containing(double mjd) const;
  // Start (local mean noon) of the window that contains mjd.
  double window_start(double mjd) const;
  const Site& site() const { return site_; }
  const AlmanacOptions& options() const { return options_; }

  double sun_alt_rad(double mjd) const;
  double moon_alt_rad(double mjd) const;

 private:
  Site site_;
  AlmanacOptions options_;
};

// Finds t in [a, b] with f(t) = 0 given f(a), f(b) of opposite signs (Illinois false position), to tol.
double find_root(const std::function<double(double)>& f, double a, double b, double fa, double fb,
                 double tol);

// Night indices relative to a survey start: night 0 is the first night whose sunset is after the start.
class NightClock {
 public:
  NightClock(const Almanac& almanac, double survey_start_mjd);
  int night_index(double mjd) const;
  // Local noon opening night n.
  double window_start(int night) const;
  double survey_start_mjd() const { return start_mjd_; }

 private:
  double start_mjd_;
  double noon_fraction_;
  long first_window_;
};

}  // namespace fbsched::astro
