#include "fbsched/sky/depth.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "fbsched/util/error.hpp"

namespace fbsched::sky {

void SeeingParams::validate() const {
  if (!(fwhm_sys_zenith_arcsec >= 0.0 && eff_scale > 0.0 && atm_scale > 0.0 && geom_slope > 0.0))
    throw Error("seeing: image-quality coefficients must be positive");
}

double fwhm_eff_arcsec(const SeeingParams& p, double fwhm500_arcsec, double lambda_eff_nm, double airmass) {
  const double xf = std::pow(airmass, p.airmass_exponent);
  const double sys = p.fwhm_sys_zenith_arcsec * xf;
  const double atm = fwhm500_arcsec * std::pow(500.0 / lambda_eff_nm, p.wavelength_exponent) * xf;
  return p.eff_scale * std::sqrt(sys * sys + p.atm_scale * atm * atm);
}

double fwhm_geom_arcsec(const SeeingParams& p, double fwhm_eff) {
  return p.geom_slope * fwhm_eff + p.geom_offset_arcsec;
}

double m5_flat_sed(const BandParams& b, double sky_mag, double fwhm_eff, double airmass, double exposure_s,
                   int nexp, double cloud_extinction_mag) {
  const double tscale = exposure_s / 30.0 * std::pow(10.0, -0.4 * (sky_mag - b.m_dark));
  const double dcm = b.dcm_inf - 1.25 * std::log10(1.0 + (std::pow(10.0, 0.8 * b.dcm_inf) - 1.0) / tscale);
  double m5 = b.cm + dcm + 0.50 * (sky_mag - 21.0) + 2.5 * std::log10(0.7 / fwhm_eff) +
              1.25 * std::log10(exposure_s / 30.0) - b.k_atm * (airmass - 1.0) - cloud_extinction_mag;
  if (nexp > 1) m5 += 1.25 * std::log10(static_cast<double>(nexp));
  return m5;
}

FlatSedCoefficients flat_sed_from_zeropoint(double zeropoint_mag, double m_dark, const DetectorNoise& noise) {
  if (!(noise.pixel_scale_arcsec > 0.0 && noise.read_noise_e >= 0.0 && noise.dark_e_per_s >= 0.0))
    throw Error("camera: pixel scale must be positive, read noise and dark current not negative");
  constexpr double kRefExposure_s = 30.0, kRefFwhm_arcsec = 0.7, kSnr = 5.0;
  const double p = noise.pixel_scale_arcsec;
  const double n_eff = 2.266 * (kRefFwhm_arcsec / p) * (kRefFwhm_arcsec / p);
  const double sky_e = kRefExposure_s * std::pow(10.0, -0.4 * (m_dark - zeropoint_mag)) * p * p;
  const double read_e2 = noise.read_noise_e * noise.read_noise_e + noise.dark_e_per_s * kRefExposure_s;
  // Background-limited, S = 5 sqrt(N), as the formula's structure is: then it holds in every condition, not
  // only at its reference (the source's own noise would add 0.02-0.04 mag at the LSST's and ZTF's depths).
  const double n = n_eff * (sky_e + read_e2);
  const double signal_e = kSnr * std::sqrt(n);
  const double m5 = zeropoint_mag - 2.5 * std::log10(signal_e / kRefExposure_s);
  return {m5 - 0.5 * (m_dark - 21.0), 1.25 * std::log10(1.0 + read_e2 / sky_e)};
}

double zeropoint_from_throughput(double area_m2, double throughput, double lo_nm, double hi_nm) {
  if (!(area_m2 > 0.0 && throughput > 0.0 && throughput <= 1.0 && lo_nm > 0.0 && hi_nm > lo_nm))
    throw Error(
        fmt::format("band throughput {} over [{}, {}] nm with {} m2: a throughput in (0, 1] over an "
                    "increasing band is needed",
                    throughput, lo_nm, hi_nm, area_m2));
  constexpr double kJansky = 1e-26, kAbZeroJy = 3631.0, kPlanck = 6.62607015e-34;
  const double photons = kAbZeroJy * kJansky / kPlanck * area_m2 * throughput * std::log(hi_nm / lo_nm);
  return 2.5 * std::log10(photons);
}

double coadd_m5(std::span<const double> m5) {
  double flux = 0.0;
  for (double m : m5) flux += std::pow(10.0, 0.8 * m);
  return flux > 0.0 ? 1.25 * std::log10(flux) : -std::numeric_limits<double>::infinity();
}

}  // namespace fbsched::sky
