#include "fbsched/astro/site.hpp"

#include <fmt/format.h>

#include <cmath>

#include "fbsched/astro/angles.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::astro {

void Site::validate() const {
  auto check = [](const char* what, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi))
      throw Error(fmt::format("site {} {} is out of range [{}, {}]", what, v, lo, hi));
  };
  check("latitude_deg", latitude_deg, -90.0, 90.0);
  check("longitude_deg", longitude_deg, -180.0, 360.0);
  check("height_m", height_m, -500.0, 10000.0);
}

double Site::latitude_rad() const {
  return deg2rad(latitude_deg);
}
double Site::longitude_rad() const {
  return deg2rad(longitude_deg);
}

double Site::local_noon_day_fraction() const {
  double f = 0.5 - longitude_deg / 360.0;
  f -= std::floor(f);
  return f;
}

}  // namespace fbsched::astro
