#pragma once
// Hand-built scheduler states: a few fields with conditions set by hand, so that each feature, basis function
// and constraint has an answer worked out in the test.
#include <cmath>
#include <memory>
#include <vector>

#include "fbsched/astro/angles.hpp"
#include "fbsched/io/config.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/scheduler/scheduler.hpp"

namespace fbsched::test {

using astro::deg2rad;
inline constexpr int kU = 0, kG = 1, kR = 2, kI = 3, kZ = 4, kY = 5;

// Fields: 0-3 in WFD (dec -30), 4 in SCP (dec -70), 5 in NES (dec +10), 6 in GP (dec +25), 7 outside (dec
// +60).
struct Fixture {
  sky::SkyGrid grid;
  std::unique_ptr<sky::Footprint> footprint;
  std::unique_ptr<observatory::Observatory> obs;
  scheduler::SchedulerParams params;
  std::array<double, sky::kNumBands> m5_best{24, 25, 25, 24.5, 24, 23};
  sky::Conditions cond;
  std::unique_ptr<scheduler::FeatureState> state;
  double mjd = 60981.2;
  double night_start = 60981.0, night_end = 60981.4;
  observatory::TelescopeState tel;

  Fixture()
      : grid(sky::SkyGrid::fields({0, 1, 2, 3, 4, 5, 6, 7}, {10, 20, 30, 40, 50, 60, 70, 80},
                                  {-30, -30, -30, -30, -70, 10, 25, 60})) {
    sky::FootprintSpec spec;
    auto rule = [](std::string name, double lo, double hi) {
      sky::RegionRule r;
      r.name = std::move(name);
      r.dec_min_deg = lo;
      r.dec_max_deg = hi;
      r.weights = {0.5, 1, 1, 1, 1, 0.5};
      return r;
    };
    spec.regions = {rule("SCP", -90, -62), rule("WFD", -62, 2), rule("NES", 2, 20), rule("GP", 20, 30)};
    spec.regions[2].weights = {0, 1, 1, 1, 1, 0};
    spec.dd_fields = {};
    footprint = std::make_unique<sky::Footprint>(grid, spec);
    obs = std::make_unique<observatory::Observatory>(io::observatory_params_from(io::Config()));
    params = io::scheduler_params_from(io::Config());
    // The paper's policy (Table 3 with theta from its TD experiment), which the hand-worked answers use; the
    // footprint-deficit basis functions of the default have tests of their own.
    params.basis_functions = {"slew", "revisit", "coverage", "quality", "meridian"};
    params.theta = {8.18, 1.04, 3.26, 7.59, 1.13};
    params.slew_scale_per_min = 0.43;
    params.dither = false;
    params.deep_drilling.enabled = false;
    // Every field at altitude 60, spread in azimuth, on the meridian side by side, dark and deep.
    const int n = grid.size();
    cond.mjd = mjd;
    cond.sun_moon.moon.alt_rad = deg2rad(-20);
    cond.alt_rad.assign(n, static_cast<float>(deg2rad(60)));
    cond.az_rad.resize(n);
    cond.ha_rad.resize(n);
    for (int c = 0; c < n; ++c) {
      cond.az_rad[c] = static_cast<float>(deg2rad(100 + 2 * c));
      cond.ha_rad[c] = static_cast<float>(deg2rad(15.0 * 0.5 * c));  // c/2 hours
    }
    cond.airmass.assign(n, static_cast<float>(1.0 / std::sin(deg2rad(60))));
    cond.moon_sep_rad.assign(n, static_cast<float>(deg2rad(90)));
    for (int b = 0; b < sky::kNumBands; ++b) {
      cond.m5[b].assign(n, static_cast<float>(m5_best[b] - 0.2));
      cond.sky_mag[b].assign(n, 21.0f);
    }
    state = std::make_unique<scheduler::FeatureState>(n, m5_best, 0);
    state->start_night(0, night_start);
    tel = obs->park(0x1F, kR);
    tel.alt_rad = deg2rad(60);
    tel.az_rad = deg2rad(100);
    tel.cumaz_rad = deg2rad(100);
  }

  std::unique_ptr<scheduler::Scheduler> scheduler(std::uint64_t seed = 1) const {
    return std::make_unique<scheduler::Scheduler>(grid, *footprint, *obs, params, -30.244628, m5_best, seed);
  }
  scheduler::DecisionInput input() const { return {&cond, state.get(), tel, mjd, night_end, true}; }
  // A visit of one field (and only it) at time t (MJD) in band.
  void visit(int cell, int band, double t) {
    const int cells[1] = {cell};
    state->add_visit(t, band, m5_best[band], cells, cell);
  }
};

}  // namespace fbsched::test
