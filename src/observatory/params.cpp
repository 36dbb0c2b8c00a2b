#include "fbsched/observatory/params.hpp"

#include <fmt/format.h>

#include <bit>

#include "fbsched/util/error.hpp"

namespace fbsched::observatory {

std::string band_mask_text(BandMask m, const sky::BandNames& names) {
  std::string s;
  for (int b = 0; b < sky::kNumBands; ++b)
    if (has_band(m, b) && names.present(b)) s += names[b];
  return s;
}

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw Error(fmt::format("observatory: {}", what));
}

void require_axis(const AxisLimits& a, const char* name, bool jerk) {
  require(a.speed_deg_s > 0.0 && a.accel_deg_s2 > 0.0 && (!jerk || a.jerk_deg_s3 > 0.0),
          fmt::format("{} speed, acceleration and jerk must be positive", name));
}

}  // namespace

void ObservatoryParams::validate() const {
  require_axis(altitude_axis, "altitude axis", true);
  require_axis(azimuth_axis, "azimuth axis", true);
  require_axis(rotator_axis, "rotator", true);
  fov.validate();
  require(speed_scale_percent > 0.0 && speed_scale_percent <= 1000.0,
          "speed scale must be in (0, 1000] percent");
  require(altitude_min_deg >= 0.0 && altitude_min_deg < altitude_max_deg && altitude_max_deg <= 90.0,
          fmt::format("altitude limits [{}, {}] deg must satisfy 0 <= min < max <= 90", altitude_min_deg,
                      altitude_max_deg));
  // At most two cumulative azimuths are equivalent to a target inside a wrap narrower than 720 deg.
  require(cumaz_min_deg < cumaz_max_deg && cumaz_max_deg - cumaz_min_deg < 720.0,
          fmt::format("cable wrap [{}, {}] deg must be ordered and narrower than 720 deg", cumaz_min_deg,
                      cumaz_max_deg));
  require(rotator_min_deg < rotator_max_deg && rotator_max_deg - rotator_min_deg >= 180.0,
          "rotator range must span at least 180 deg (angles are folded by 180 deg into it)");
  require(dome_alt_speed_deg_s > 0.0 && dome_az_speed_deg_s > 0.0 && dome_alt_accel_deg_s2 > 0.0 &&
              dome_az_accel_deg_s2 > 0.0,
          "dome speeds and accelerations must be positive");
  require(settle_s >= 0.0 && dome_settle_s >= 0.0 && filter_change_s >= 0.0 && closed_loop_s >= 0.0 &&
              shutter_s >= 0.0 && readout_s >= 0.0 && closed_loop_min_dalt_deg >= 0.0,
          "times must not be negative");
  require(fov_radius_deg > 0.0, "field of view radius must be positive");
  require(filter_slots >= 1 && filter_slots <= sky::kNumBands, "filter slots must be 1 to 6");
  require(std::popcount(static_cast<unsigned>(bright_moon_filters)) <= filter_slots &&
              std::popcount(static_cast<unsigned>(dark_moon_filters)) <= filter_slots,
          fmt::format("a filter set holds more than the {} slots", filter_slots));
  require(bright_moon_filters != 0 && dark_moon_filters != 0, "a filter set is empty");
  require(swap_illumination >= 0.0 && swap_illumination <= 1.0, "swap illumination must be in [0, 1]");
  require(park_alt_deg >= altitude_min_deg && park_alt_deg <= altitude_max_deg,
          "park altitude must be inside the altitude limits");
  for (int b = 0; b < sky::kNumBands; ++b)
    require(exposure_s[b] > 0.0 && nexp[b] >= 1, "exposure time and number of exposures must be positive");
}

}  // namespace fbsched::observatory
