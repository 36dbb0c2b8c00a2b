#pragma once
// The six LSST bands and their per-band constants (REFERENCE.md section 4; rubin_scheduler m5_flat_sed.py).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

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
// Throws Error on an unknown band letter (of the LSST's six).
Band band_from_name(const std::string& name);

// The names of the band slots a telescope uses (issue 27): one character each, as the OpSim `filter` column
// holds them. The LSST's u g r i z y by default; another telescope names its own (g r i; B V R I) in
// `band_names`, and the slots after its last name are absent (never loaded, never printed).
class BandNames {
 public:
  BandNames() : letters_(kBandNames) {}
  // Throws Error unless 1 to 6 distinct printable ASCII letters or digits.
  static BandNames from(const std::vector<std::string>& names);
  // The slot's name ('\0' for an absent slot) and the same as text ("" for an absent slot).
  char operator[](int b) const { return letters_[b]; }
  std::string str(int b) const { return letters_[b] ? std::string(1, letters_[b]) : std::string(); }
  bool present(int b) const { return letters_[b] != '\0'; }
  int count() const;
  // The slot of a name; throws Error naming the telescope's bands on one it does not have.
  int index(char name) const;
  int index(const std::string& name) const;
  // -1 where the name is not one of the bands.
  int find(char name) const;
  // "u, g, r, i, z, y": the names in slot order, for messages ("ugrizy" with sep "").
  std::string list(const std::string& sep = ", ") const;
  bool is_lsst() const { return letters_ == kBandNames; }
  bool operator==(const BandNames&) const = default;

 private:
  std::array<char, kNumBands> letters_;
};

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
