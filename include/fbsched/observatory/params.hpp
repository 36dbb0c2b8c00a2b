#pragma once
// Every parameter of the observatory model (REFERENCE.md section 3; config section `observatory`).
#include <array>
#include <cstdint>
#include <string>

#include "fbsched/observatory/kinematics.hpp"
#include "fbsched/sky/bands.hpp"
#include "fbsched/sky/field_of_view.hpp"

namespace fbsched::observatory {

// A set of bands as bits (bit b = band b).
using BandMask = std::uint8_t;
inline constexpr BandMask kAllBands = 0x3F;
inline constexpr bool has_band(BandMask m, int band) {
  return band >= 0 && band < 8 && ((m >> band) & 1u);
}
std::string band_mask_text(BandMask m, const sky::BandNames& names);  // e.g. "grizy"

enum class DomeModel : std::uint8_t { lax, full };

struct ObservatoryParams {
  sky::BandNames band_names;  // the telescope's bands (band_names), for messages
  AxisLimits altitude_axis{3.5, 3.5, 14.0};
  AxisLimits azimuth_axis{7.0, 7.0, 28.0};
  double speed_scale_percent = 100.0;
  double altitude_min_deg = 20.0, altitude_max_deg = 86.5;
  double cumaz_min_deg = -250.0, cumaz_max_deg = 250.0;
  double settle_s = 3.0;
  DomeModel dome_model = DomeModel::lax;
  // An equatorial mount (ZTF's P48) holds the camera's orientation on the sky: every visit's rotSkyPos is
  // 0 (the camera's +y axis north) and there is no rotator to dither. Its slews are timed on its own axes:
  // altitude_axis is then the declination axis and azimuth_axis the hour-angle axis, at the site's latitude
  // (site_latitude_deg), with no cable wrap.
  bool equatorial_mount = false;
  double site_latitude_deg = -30.244628;  // the site's (site.latitude_deg), for an equatorial mount's axes
  double dome_alt_speed_deg_s = 1.75, dome_alt_accel_deg_s2 = 0.875;
  double dome_az_speed_deg_s = 1.5, dome_az_accel_deg_s2 = 0.75;
  double dome_settle_s = 1.0;
  double rotator_min_deg = -90.0, rotator_max_deg = 90.0;
  AxisLimits rotator_axis{3.5, 1.0, 4.0};
  double filter_change_s = 120.0;
  double closed_loop_s = 36.0, closed_loop_min_dalt_deg = 9.0;
  double shutter_s = 1.0, readout_s = 2.0;
  // The radius the lax dome, ToO tiling and dithers use: the circle's, or the equal-area circle of another
  // shape; fov is the camera's own outline, which decides the cells a visit covers.
  double fov_radius_deg = 1.75;
  sky::FieldOfView fov;
  double park_alt_deg = 86.5, park_az_deg = 0.0;
  int filter_slots = 5;
  double swap_illumination = 0.4;
  BandMask bright_moon_filters = 0x3E;  // g r i z y
  BandMask dark_moon_filters = 0x1F;    // u g r i z
  // Exposures per visit, from the bands section.
  std::array<double, sky::kNumBands> exposure_s{15, 15, 15, 15, 15, 15};
  std::array<int, sky::kNumBands> nexp{2, 2, 2, 2, 2, 2};

  // Throws Error naming the first inconsistent value (limits in the wrong order, a filter set that does not
  // fit the slots, ...).
  void validate() const;
};

}  // namespace fbsched::observatory
