// Conditions for every cell of the nside-32 grid and all six bands (alt/az, airmass, HA, Moon distance, sky
// brightness, m5): the per-time-step cost of the environment. Target (issue 2): under 2 ms on one core.
#include <benchmark/benchmark.h>

#include "fbsched/io/config.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/sky/conditions.hpp"

namespace {

void BM_ConditionsAllCells(benchmark::State& state) {
  const fbsched::io::Config config;
  const fbsched::sky::SkyGrid grid = fbsched::sky::SkyGrid::healpix(static_cast<int>(state.range(0)));
  const fbsched::sky::ConditionsModel model(grid, fbsched::io::conditions_params_from(config));
  fbsched::sky::Conditions out;
  double mjd = 60981.10;  // a night with the Moon up (84 percent lit) and the Sun below -18 deg
  for (auto _ : state) {
    model.compute(mjd, 0.7, 0.0, out);
    benchmark::DoNotOptimize(out.m5[2].data());
    mjd += 1e-5;
  }
  state.SetItemsProcessed(state.iterations() * grid.size());
}
BENCHMARK(BM_ConditionsAllCells)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond);

// What the simulator computes: sky brightness and m5 only above the scheduler's airmass horizon (X <= 1.5).
void BM_ConditionsToAirmassLimit(benchmark::State& state) {
  const fbsched::io::Config config;
  const fbsched::sky::SkyGrid grid = fbsched::sky::SkyGrid::healpix(static_cast<int>(state.range(0)));
  const fbsched::sky::ConditionsModel model(grid, fbsched::io::conditions_params_from(config));
  fbsched::sky::Conditions out;
  double mjd = 60981.10;
  for (auto _ : state) {
    model.compute(mjd, 0.7, 0.0, out, 1.5f);
    benchmark::DoNotOptimize(out.m5[2].data());
    mjd += 1e-5;
  }
  state.SetItemsProcessed(state.iterations() * grid.size());
}
BENCHMARK(BM_ConditionsToAirmassLimit)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond);

void BM_Frame(benchmark::State& state) {
  const fbsched::astro::Site site;
  double mjd = 60981.1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(fbsched::astro::make_frame(site, mjd));
    mjd += 1e-5;
  }
}
BENCHMARK(BM_Frame)->Unit(benchmark::kMicrosecond);

void BM_SunMoon(benchmark::State& state) {
  const fbsched::astro::Site site;
  const auto frame = fbsched::astro::make_frame(site, 60981.1);
  for (auto _ : state) benchmark::DoNotOptimize(fbsched::astro::sun_moon(frame));
}
BENCHMARK(BM_SunMoon)->Unit(benchmark::kMicrosecond);

void BM_AlmanacNight(benchmark::State& state) {
  const fbsched::astro::Almanac almanac{fbsched::astro::Site{}};
  double mjd = 60981.1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(almanac.night_containing(mjd));
    mjd += 1.0;
  }
}
BENCHMARK(BM_AlmanacNight)->Unit(benchmark::kMillisecond);

}  // namespace
