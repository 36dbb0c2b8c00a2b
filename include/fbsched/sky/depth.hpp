#pragma once
// Image quality and five-sigma depth (REFERENCE.md section 4; rubin_scheduler sys_eng_vals.py,
// seeing_model.py, m5_flat_sed.py).
#include <span>

#include "fbsched/sky/bands.hpp"

namespace fbsched::sky {

struct SeeingParams {
  double fwhm_sys_zenith_arcsec = 0.3986;  // telescope 0.25, optics 0.08, camera 0.30 in quadrature
  double airmass_exponent = 0.6;
  double wavelength_exponent = 0.3;
  double eff_scale = 1.16;
  double atm_scale = 1.04;
  double geom_slope = 0.822;
  double geom_offset_arcsec = 0.052;
  void validate() const;
};

// FWHMeff = 1.16 sqrt(FWHM_sys^2 + 1.04 FWHM_atm^2), FWHM_sys = 0.3986 X^0.6,
// FWHM_atm = FWHM_500 (500 nm / lambda)^0.3 X^0.6.
double fwhm_eff_arcsec(const SeeingParams& p, double fwhm500_arcsec, double lambda_eff_nm, double airmass);
// FWHMgeom = 0.822 FWHMeff + 0.052.
double fwhm_geom_arcsec(const SeeingParams& p, double fwhm_eff_arcsec);

// Five-sigma point-source depth of one visit of nexp exposures of exposure_s each (flat SED):
//   tscale = (t/30) 10^(-0.4 (m_sky - m_dark)),  dCm = dCm_inf - 1.25 log10(1 + (10^(0.8 dCm_inf) -
//   1)/tscale), m5 = Cm + dCm + 0.5 (m_sky - 21) + 2.5 log10(0.7/FWHMeff) + 1.25 log10(t/30) - k (X - 1) -
//   cloud_mag, then m5 + 1.25 log10(nexp) for nexp exposures.
double m5_flat_sed(const BandParams& band, double sky_mag, double fwhm_eff_arcsec, double airmass,
                   double exposure_s, int nexp, double cloud_extinction_mag = 0.0);
// The detector behind a band's zero point (camera section: pixel scale, read noise per exposure, dark
// current).
struct DetectorNoise {
  double pixel_scale_arcsec = 0.2, read_noise_e = 8.8, dark_e_per_s = 0.2;
};
// Cm and dCm_inf of the flat-SED model from a band's zero point (issue 27): zeropoint_mag is the AB magnitude
// of a point source giving 1 e-/s at airmass 1 (atmosphere, optics, filter and detector together). Cm is the
// background-limited five-sigma depth of one 30 s exposure at the reference conditions of the formula (dark
// sky m_dark, FWHMeff 0.7 arcsec, airmass 1), S = 5 sqrt(n_eff (B + R)) with the Gaussian n_eff =
// 2.266 (FWHMeff / pixel)^2 pixels, B the dark sky per pixel and R = read_noise^2 + dark x 30 s, less
// 0.5 (m_dark - 21); dCm_inf = 1.25 log10(1 + R / B), the depth the readout costs there. The LSST's zero
// points (rubin_scheduler sys_eng_vals.py zp_t) give Cm 0.04-0.11 mag deeper than rubin's fit this way (the
// source's own noise and the sky's and source's spectra through the real bandpasses, which a flat model does
// not have).
struct FlatSedCoefficients {
  double cm = 0.0, dcm_inf = 0.0;
};
FlatSedCoefficients flat_sed_from_zeropoint(double zeropoint_mag, double m_dark, const DetectorNoise& noise);
// The zero point of a top-hat band from the collecting area (m2) and the total throughput over [lo, hi] nm:
// an AB magnitude 0 source gives 3631 Jy / h = 5.48e10 photons s^-1 m^-2 per unit ln(frequency), so
// zeropoint = 2.5 log10(5.48e10 x area x throughput x ln(hi / lo)).
double zeropoint_from_throughput(double area_m2, double throughput, double lo_nm, double hi_nm);

// Co-added depth 1.25 log10(sum 10^(0.8 m5_i)); -infinity for no visits.
double coadd_m5(std::span<const double> m5);

}  // namespace fbsched::sky
