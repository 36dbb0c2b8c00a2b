#pragma once
// The six LSST bands and their per-band constants (REFERENCE.md section 4; rubin_scheduler m5_flat_sed.py).
#include <array>
#include <cstdint>
#include <string>

namespace fbsched::sky {

enum class Band : std::uint8_t { u = 0, g, r, i, z, y };
inline constexpr int kNumBands = 6;
inline constexpr std::array<char, kNumBands> kBandNames = {'u', 'g', 'r', 'i', 'z', 'y'};

inline char band_name(Band b) {
  return kBandNames[static_cast<int>(b)];
}
inline int band_index(Band b) {
  return static_cast<int>(b);
}
// Throws Error on an unknown band letter.
Band band_from_name(const std::string& name);

struct BandParams {
  double cm = 0.0;       // flat-SED m5 zero point Cm
  double dcm_inf = 0.0;  // readout-noise correction at infinite exposure
  double k_atm = 0.0;    // atmospheric extinction per airmass (the paper's K(i,f))
  double m_dark = 0.0;   // dark zenith sky, mag/arcsec^2
  double lambda_eff_nm = 0.0;
  double exposure_s = 15.0;  // per exposure
  int nexp = 2;
  double moon_colour = 1.0;          // scales the Moon-to-dark flux ratio (bluer bands brighten more)
  std::array<double, 4> twilight{};  // [r12, a, b, c] of rubin_sim's twilight fit
};

using BandTable = std::array<BandParams, kNumBands>;

}  // namespace fbsched::sky
