#pragma once
// Simulated target-of-opportunity alerts at the production scheduler's rates (issue 26; rubin_scheduler
// scheduler/targetofo/gen_events.py, REFERENCE.md section 12), for `fbsched too-events`: gravitational-wave
// cases A-E, binary black holes and lensed BNS over LIGO/Virgo/KAGRA's O5 run, neutrino alerts, and
// solar-system alerts near the Sun (twilight) and at night. Each event is a disc whose area is the case's, at
// a random place on the sphere (the solar-system ones placed as rubin places them: by solar elongation and
// ecliptic latitude at the alert), expiring after three days.
#include <cstdint>
#include <string>
#include <vector>

#include "fbsched/astro/site.hpp"

namespace fbsched::sim {

struct TooDrawParams {
  std::uint64_t seed = 1;
  double start_mjd = 60980.5;  // the survey's start
  double years = 10.0;         // events are drawn in [start, start + years)
  // rubin's scale: its baseline (gen_all_events) draws 3 x scale times each GW, BBH and lensed-BNS case's
  // count over O5; neutrino and solar-system counts are rates per ten years, not scaled.
  double scale = 1.0;
  double o5_start_mjd = 61557.0, o5_end_mjd = 62502.0;  // O5 (observing.docs.ligo.org/plan, rubin's dates)
  bool gw = true, neutrino = true, solar_system = true;
  astro::Site site;  // for the solar-system alerts' evening time
  double dut1_s = 0.0;
};

struct DrawnEvent {
  std::string id, kind, sequence;
  double mjd = 0.0, ra_deg = 0.0, dec_deg = 0.0, radius_deg = 0.0, area_deg2 = 0.0, expiry_days = 3.0;
};

// In alert order; the same parameters give the same events.
std::vector<DrawnEvent> draw_too_events(const TooDrawParams& p);

}  // namespace fbsched::sim
