#pragma once
// Bounds on the work one command may be asked to do (issue 13: no input makes a run hang or exhaust the
// machine). Stated in the commands' help and in the README.
#include <cstddef>
#include <cstdint>

namespace fbsched::limits {

// A survey is at most a century of nights (the ten-year LSST is 3,653).
inline constexpr int kMaxNights = 36525;
// The scheduler's grid: HEALPix nside up to 128 (196,608 cells; the paper uses 32), a fields CSV up to as
// many rows.
inline constexpr int kMaxGridNside = 128;
inline constexpr std::size_t kMaxGridCells = 196608;
// Metrics and report evaluation grids: nside up to 512 (3.1 M pixels).
inline constexpr int kMaxMetricsNside = 512;
// `train td`: decisions per run (the paper's runs are 3,000; 10^7 is about a day of this machine).
inline constexpr long kMaxTdDecisions = 10000000;
// `slices`: points per slice (each is one episode).
inline constexpr int kMaxSlicePoints = 1000;
// `ensemble`: realisations (seeds) per configuration.
inline constexpr int kMaxRealisations = 1000;
// `simulate --explain K`: candidates kept per decision.
inline constexpr int kMaxExplainTopK = 1000;

// Peak memory a simulation needs, from measured runs (nside 32: ~150 MB of models and caches plus ~0.2 MB
// per night of visits and explanations held for the summary), scaled by the grid size.
std::uint64_t simulation_bytes(std::size_t cells, int nights, int explain_top_k);

// The machine's physical memory in bytes (0 if unknown).
std::uint64_t physical_memory_bytes();

// Throws Error when a run needing `needed` bytes would not fit in this machine's memory.
void check_memory(std::uint64_t needed, const char* what);

}  // namespace fbsched::limits
