#include "fbsched/sky/brightness.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "fbsched/util/error.hpp"

namespace fbsched::sky {

using astro::deg2rad;
using astro::rad2deg;

void SkyBrightnessParams::validate() const {
  if (!(van_rhijn_coeff >= 0.0 && van_rhijn_coeff < 1.0)) throw Error("sky_brightness.van_rhijn_coeff must be in [0, 1)");
  if (!(ks_zenith_coeff >= 0.0 && ks_zenith_coeff < 1.0)) throw Error("sky_brightness.ks_zenith_coeff must be in [0, 1)");
  if (!(dark_zenith_nl > 0.0)) throw Error("sky_brightness.dark_zenith_nl must be positive");
  if (!(ks_near_sep_deg > 0.0)) throw Error("sky_brightness.ks_near_sep_deg must be positive");
  if (!(twilight_max_airmass >= 1.0)) throw Error("sky_brightness.twilight_max_airmass must be >= 1");
}

SkyBrightnessModel::SkyBrightnessModel(SkyBrightnessParams params, BandTable bands)
    : params_(params), bands_(bands) {
  params_.validate();
}

void SkyBrightnessModel::evaluate(const astro::SunMoon& sm, const SkyPoints& pts,
                                  const std::array<float*, kNumBands>& mag_out,
                                  const std::array<float*, kNumBands>* ratio_out) const {
  const SkyBrightnessParams& p = params_;
  const std::size_t n = pts.n;
  const float ln10 = static_cast<float>(std::log(10.0));
  const float nan = std::numeric_limits<float>::quiet_NaN();

  // Time-dependent terms shared by all points.
  const bool moon_up = sm.moon.alt_rad > 0.0;
  const double alpha_deg = rad2deg(sm.phase_angle_rad);
  // K&S: I* = 10^(-0.4 (3.84 + 0.026 |alpha| + 4e-9 alpha^4)), the Moon's illuminance (phase law).
  const double istar = std::pow(10.0, -0.4 * (p.ks_phase_c0 + p.ks_phase_c1 * std::fabs(alpha_deg) +
                                              p.ks_phase_c4 * std::pow(alpha_deg, 4)));
  const double sin_zm = std::cos(sm.moon.alt_rad);
  const double x_moon = 1.0 / std::sqrt(1.0 - p.ks_zenith_coeff * sin_zm * sin_zm);
  const double sun_alt_deg = rad2deg(sm.sun.alt_rad);
  const bool twilight = sun_alt_deg >= p.twilight_min_sun_alt_deg;
  const float twi_sun_term = static_cast<float>(deg2rad(sun_alt_deg + 12.0));

  // Per-point, band-independent scratch.
  thread_local std::vector<float> xm1, vr, xz, scatter;
  xm1.resize(n);
  vr.resize(n);
  xz.resize(n);
  scatter.resize(n);
  const float vr_c = static_cast<float>(p.van_rhijn_coeff), ks_c = static_cast<float>(p.ks_zenith_coeff);
  for (std::size_t i = 0; i < n; ++i) {
    const float s = std::max(pts.sin_alt[i], 1e-3f);
    const float sin2z = 1.0f - s * s;
    xm1[i] = 1.0f / s - 1.0f;
    vr[i] = 1.0f / std::sqrt(1.0f - vr_c * sin2z);
    xz[i] = 1.0f / std::sqrt(1.0f - ks_c * sin2z);
  }
  if (moon_up) {
    // K&S scattering function f(rho) = 10^5.36 (1.06 + cos^2 rho) + 10^(6.15 - rho/40) (rho > 10 deg),
    // 6.2e7 / rho^2 closer in; times I*, divided by the dark zenith sky so it becomes a flux ratio.
    const float rayleigh = static_cast<float>(std::pow(10.0, p.ks_rayleigh_log) * istar / p.dark_zenith_nl);
    const float mie = static_cast<float>(std::pow(10.0, p.ks_mie_log) * istar / p.dark_zenith_nl);
    const float near = static_cast<float>(p.ks_near_coeff * istar / p.dark_zenith_nl);
    const float ray_c = static_cast<float>(p.ks_rayleigh_c);
    const float mie_k = static_cast<float>(-ln10 / p.ks_mie_scale_deg);
    const float near_sep = static_cast<float>(p.ks_near_sep_deg);
    const float r2d = static_cast<float>(astro::kRadToDeg);
    for (std::size_t i = 0; i < n; ++i) {
      const float c = std::clamp(pts.cos_moon_sep[i], -1.0f, 1.0f);
      const float rho = std::max(std::acos(c) * r2d, 0.25f);  // the Moon's own disc: cap the singularity
      const float far = rayleigh * (ray_c + c * c) + mie * std::exp(mie_k * rho);
      scatter[i] = rho > near_sep ? far : near / (rho * rho);
    }
  }

  for (int b = 0; b < kNumBands; ++b) {
    const BandParams& bp = bands_[b];
    float* out = mag_out[b];
    float* ratio = ratio_out ? (*ratio_out)[b] : nullptr;
    const float ext = static_cast<float>(-0.4 * ln10 * bp.k_atm);  // ln of 10^(-0.4 k) per airmass
    const float m_dark = static_cast<float>(bp.m_dark);
    // Moonlight: f(rho) I* 10^(-0.4 k X(Zm)) [1 - 10^(-0.4 k X(Z))], scaled by the colour factor.
    const float moon_scale = moon_up ? static_cast<float>(bp.moon_colour * std::exp(ext * x_moon)) : 0.0f;
    const float r12 = static_cast<float>(bp.twilight[0]);
    const float ta = static_cast<float>(bp.twilight[1] * ln10), tb = static_cast<float>(bp.twilight[2] * ln10),
                tc = static_cast<float>(bp.twilight[3] * ln10);
    const float twi_base = twilight ? r12 * std::exp(ta * twi_sun_term) : 0.0f;
    const float xcap_m1 = static_cast<float>(p.twilight_max_airmass - 1.0);
    for (std::size_t i = 0; i < n; ++i) {
      float total = vr[i] * std::exp(ext * xm1[i]);  // dark sky, relative to the zenith dark sky
      if (moon_up) total += moon_scale * scatter[i] * (1.0f - std::exp(ext * xz[i]));
      if (twilight) {
        const float xt = std::min(xm1[i], xcap_m1);
        const float toward = std::max(pts.cos_az_sun[i], 0.0f);  // brighter on the half of the sky facing the Sun
        total += twi_base * std::exp((tb + tc * toward) * xt);
      }
      const bool up = pts.sin_alt[i] > 0.0f;
      out[i] = up ? m_dark - 2.5f * std::log10(total) : nan;
      if (ratio) ratio[i] = up ? total : nan;
    }
  }
}

double SkyBrightnessModel::sky_mag(Band band, const astro::SunMoon& sm, double alt_rad, double moon_sep_rad,
                                   double az_from_sun_rad) const {
  const float s = static_cast<float>(std::sin(alt_rad));
  const float cm = static_cast<float>(std::cos(moon_sep_rad));
  const float ca = static_cast<float>(std::cos(az_from_sun_rad));
  std::array<float, kNumBands> mags{};
  std::array<float*, kNumBands> outs{};
  for (int b = 0; b < kNumBands; ++b) outs[b] = &mags[b];
  evaluate(sm, SkyPoints{1, &s, &cm, &ca}, outs);
  return mags[band_index(band)];
}

}  // namespace fbsched::sky
