#pragma once
// Analytic sky brightness per band (REFERENCE.md section 5): dark sky with van Rhijn airglow and extinction,
// Krisciunas & Schaefer (1991) moonlight, and rubin_sim's twilight fit, added as fluxes. Evaluated for many
// points and all six bands in one pass, with no precomputed maps.
#include <array>
#include <cstddef>

#include "fbsched/astro/ephemeris.hpp"
#include "fbsched/sky/bands.hpp"

namespace fbsched::sky {

struct SkyBrightnessParams {
  double van_rhijn_coeff = 0.972;
  double ks_zenith_coeff = 0.96;
  double ks_phase_c0 = 3.84;
  double ks_phase_c1 = 0.026;
  double ks_phase_c4 = 4.0e-9;
  double ks_rayleigh_log = 5.36;
  double ks_rayleigh_c = 1.06;
  double ks_mie_log = 6.15;
  double ks_mie_scale_deg = 40.0;
  double ks_near_coeff = 6.2e7;
  double ks_near_sep_deg = 10.0;
  double dark_zenith_nl = 79.0;
  double twilight_min_sun_alt_deg = -20.0;
  double twilight_max_airmass = 3.0;
  void validate() const;
};

// Per-point geometry for the bulk evaluation (float arrays of length n).
struct SkyPoints {
  std::size_t n = 0;
  const float* sin_alt = nullptr;       // sine of the target altitude
  const float* cos_moon_sep = nullptr;  // cosine of the Moon-target separation
  const float* moon_sep_rad = nullptr;  // the separation itself (optional: derived from the cosine if null)
  const float* cos_az_sun = nullptr;    // cosine of the target azimuth relative to the Sun's
};

class SkyBrightnessModel {
 public:
  SkyBrightnessModel(SkyBrightnessParams params, BandTable bands);

  // Sky surface brightness (mag/arcsec^2) of every point in every band; NaN below the horizon.
  // ratio_out, when given, receives the total sky flux relative to the band's dark zenith sky.
  void evaluate(const astro::SunMoon& sm, const SkyPoints& points,
                const std::array<float*, kNumBands>& mag_out,
                const std::array<float*, kNumBands>* ratio_out = nullptr) const;
  // One point in one band (the same computation as evaluate).
  double sky_mag(Band band, const astro::SunMoon& sm, double alt_rad, double moon_sep_rad,
                 double az_from_sun_rad) const;

  const BandTable& bands() const { return bands_; }
  const SkyBrightnessParams& params() const { return params_; }

 private:
  SkyBrightnessParams params_;
  BandTable bands_;
};

}  // namespace fbsched::sky
