#pragma once
// A footprint as a HEALPix map per band (issue 25): read from FITS (a HEALPix binary table, one column per
// band u g r i z y, RING or NESTED as its ORDERING keyword says; read with HEALPix C++'s own reader) or from
// CSV (columns hpid, u, g, r, i, z, y; hpid in RING order, every pixel of one nside once), at any nside;
// and written in either form from a configured footprint, so a footprint drawn by rules can be edited as a
// map (`fbsched footprint --out`).
#include <string>
#include <vector>

#include "fbsched/sky/footprint.hpp"
#include "fbsched/sky/grid.hpp"

namespace fbsched::io {

// Throws Error naming the file and the problem (missing, not a HEALPix table, wrong columns, a pixel twice
// or missing, a negative or non-finite weight).
sky::WeightMap read_footprint_map(const std::string& path, const sky::BandNames& names = {});

// A probability map (a target of opportunity's localisation, issue 26): FITS (the first column of a HEALPix
// binary table, as LIGO/Virgo/KAGRA's flat-resolution sky maps, PROB; RING or NESTED) or CSV (columns hpid,
// prob; RING), at any nside, returned in RING order. Negative, non-finite and "unseen" pixels are refused
// (FITS unseen is read as 0).
struct ProbabilityMap {
  int nside = 0;
  std::vector<double> prob;
};
ProbabilityMap read_probability_map(const std::string& path);

// The footprint's weights on a HEALPix grid of nside, as FITS (.fits, .fit, .fits.gz) or CSV (anything else),
// written atomically.
void write_footprint_map(const std::string& path, const sky::Footprint& footprint, const sky::SkyGrid& grid,
                         const sky::BandNames& names = {});

}  // namespace fbsched::io
