#pragma once
// Rolling cadence (issue 25; rubin_scheduler scheduler/utils/footprints.py make_rolling_footprints,
// slice_quad_galactic_cut, StepSlopes and StepLine): the rolling region's cells are cut into nslice strips of
// equal area (in each galactic half, by declination, 2 nslice bands taken alternately), and each cell's
// cumulative target rises season by season by its strip's rate: U = nslice - D (nslice - 1) in its high
// seasons and D = 1 - strength in its low ones, after n_constant_start uniform seasons and before
// n_constant_end, with a uniform season between cycles (uniform: true; the half of the sky away from the
// Sun's RA at the start takes its cycle one season later). A cell's season starts when it rises out of the
// Sun (its phase from its RA and the Sun's RA at the start), and its target grows in the half-year it is
// observable. Cells outside the rolling region rise by one uniform season a year (rubin's StepLine).
#include <cmath>
#include <string>
#include <vector>

#include "fbsched/sky/footprint.hpp"
#include "fbsched/sky/grid.hpp"

namespace fbsched::sky {

struct RollingParams {
  bool enabled = false;
  std::string region = "WFD";  // the footprint region that rolls
  int nslice = 2;              // strips of equal area (rubin: 2, 3, 4 or 6)
  double strength = 0.9;       // rubin's scale: 1 full rolling, 0 none (baseline 0.9)
  int n_constant_start = 2;    // uniform seasons first
  int n_constant_end = 6;      // and last
  int n_cycles = 3;            // rolling cycles (rubin's default for nslice 2)
  bool uniform = true;         // a uniform season between cycles, and the delayed half of the sky
  double period_days = 365.25;
  // Filled in by the simulator from the survey: its start and the Sun's RA then.
  double mjd_start = 0.0, sun_ra_start_rad = 0.0;
  void validate() const;  // throws Error naming the bad value
};

class RollingTargets {
 public:
  RollingTargets(const SkyGrid& grid, const Footprint& footprint, const RollingParams& p);
  // The cell's cumulative target at mjd, in uniform seasons (1 a year for a cell that does not roll).
  double factor(int cell, double mjd) const;
  // The cell's own season at mjd (0 from its first; seasons start when the cell leaves the Sun).
  int season_of(int cell, double mjd) const {
    return static_cast<int>(std::floor((mjd - p_.mjd_start + phase_days_[cell]) / p_.period_days));
  }
  // The day of the survey on which the cell's season k ends.
  double season_end_day(int cell, int k) const { return (k + 1) * p_.period_days - phase_days_[cell]; }
  int nslice() const { return p_.nslice; }
  // The cell's strip (0 .. nslice-1), or -1 when it does not roll; and whether it is in the delayed half.
  int strip_of(int cell) const { return strip_[cell]; }
  bool delayed(int cell) const { return delayed_[cell] != 0; }
  // The season rates of a strip (one per season, from the survey's first).
  const std::vector<double>& rates(int strip, bool delayed) const { return slopes_[delayed ? 1 : 0][strip]; }
  // rubin's StepSlopes: the cumulative rise at t days after the start of the cell's first season.
  static double step_slopes(const std::vector<double>& steps, double t_days, double period_days);

 private:
  RollingParams p_;
  std::vector<int> strip_;
  std::vector<std::uint8_t> delayed_;
  std::vector<double> phase_days_;
  std::vector<double> line_;  // StepLine's rises (all 1), as many seasons as the slopes
  std::vector<std::vector<double>> slopes_[2];
};

}  // namespace fbsched::sky
