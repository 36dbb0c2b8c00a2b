#pragma once
// The observing site. Defaults are Rubin Observatory (rubin_scheduler utils/site.py).
#include <string>

namespace fbsched::astro {

struct Site {
  std::string name = "LSST";
  double latitude_deg = -30.244628;
  double longitude_deg = -70.74941;  // east positive
  double height_m = 2650.0;
  // No temperature, pressure or humidity: alt/az are geometric (no refraction model), so nothing would
  // use them (issue 13: configuration that is accepted and ignored goes).

  // Throws Error naming the first value out of range.
  void validate() const;
  double latitude_rad() const;
  double longitude_rad() const;
  // Fraction of a UTC day at which local mean noon falls (0.5 - longitude/360, wrapped to [0, 1)).
  double local_noon_day_fraction() const;
};

}  // namespace fbsched::astro
