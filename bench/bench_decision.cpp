// One scheduler decision over all 12,288 nside-32 cells x the 5 loaded bands: features, the 13 constraints,
// the slew map for the cells the cheap masks leave, the 5 basis functions and the argmin. Target (issue 4):
// under 0.25 ms median on one core. Each iteration records the chosen visit in the feature state (as the
// simulator does, so state-dependent caches are rebuilt); conditions are fixed (they change on their own time
// step, see bench_conditions).
#include <benchmark/benchmark.h>

#include "fbsched/io/survey_model.hpp"
#include "fbsched/scheduler/scheduler.hpp"

namespace {

using namespace fbsched;

void BM_Decision(benchmark::State& state) {
  auto model = io::SurveyModel::build(io::Config());
  scheduler::Scheduler sched(model->grid, model->footprint, model->observatory, model->scheduler,
                             model->site.latitude_deg, model->m5_ref, 1);
  sky::Conditions cond;
  const double mjd = 60981.20;  // 2025-11-02 04:48 UTC, dark time at Cerro Pachon
  model->conditions.compute(mjd, 0.7, 0.0, cond);
  scheduler::FeatureState fs(model->grid.size(), model->m5_ref, model->footprint.num_dd_fields());
  fs.start_night(0, mjd - 0.1);
  observatory::TelescopeState tel = model->observatory.park(0x1F, 2);
  scheduler::DecisionInput in{&cond, &fs, tel, mjd, mjd + 0.3, true};
  std::vector<int> fov;
  double t = mjd;
  for (auto _ : state) {
    in.mjd = t;
    const scheduler::Decision d = sched.decide(in);
    if (d.ok()) {
      state.PauseTiming();
      model->grid.query_disc(d.ra_rad, d.dec_rad, astro::deg2rad(1.75), fov);
      fs.add_visit(t, d.band, cond.m5[d.band][d.cell], fov, d.cell);
      fov.clear();
      const observatory::Slew s =
          model->observatory.slew(in.telescope, cond.alt_rad[d.cell], cond.az_rad[d.cell], d.band);
      if (s.reachable())
        in.telescope =
            model->observatory.arrive(in.telescope, s, cond.alt_rad[d.cell], cond.az_rad[d.cell], d.band);
      state.ResumeTiming();
    }
    t += 1e-6;
  }
}
BENCHMARK(BM_Decision)->Unit(benchmark::kMillisecond);

}  // namespace
