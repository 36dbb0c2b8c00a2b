// The vectorised f1: slew time from the current state to every nside-32 cell for all six bands (with the
// cable wrap, dome and limits). Target (issue 3): under 0.3 ms on one core. Also the one-move function.
#include <benchmark/benchmark.h>

#include "fbsched/io/config.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/observatory/observatory.hpp"
#include "fbsched/sky/conditions.hpp"

namespace {

using namespace fbsched;

void BM_SlewMapAllCells(benchmark::State& state) {
  const io::Config config;
  const sky::SkyGrid grid = sky::SkyGrid::healpix(static_cast<int>(state.range(0)));
  const sky::ConditionsModel model(grid, io::conditions_params_from(config));
  sky::Conditions cond;
  model.compute(60981.10, 0.7, 0.0, cond);
  const observatory::Observatory obs(io::observatory_params_from(config));
  observatory::TelescopeState s = obs.park(0x1F, 2);
  s.alt_rad = 1.0;
  s.az_rad = 2.0;
  s.cumaz_rad = 2.0;
  observatory::SlewMap map;
  for (auto _ : state) {
    obs.slew_map(s, cond.alt_rad.data(), cond.az_rad.data(), cond.size(), map);
    benchmark::DoNotOptimize(map.slew_s[2].data());
    s.cumaz_rad += 1e-6;
  }
  state.SetItemsProcessed(state.iterations() * grid.size());
}
BENCHMARK(BM_SlewMapAllCells)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond);

void BM_SingleSlew(benchmark::State& state) {
  const observatory::Observatory obs(io::observatory_params_from(io::Config()));
  observatory::TelescopeState s = obs.park(0x1F, 2);
  double az = 0.1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(obs.slew(s, 0.9, az, 1));
    az += 1e-4;
  }
}
BENCHMARK(BM_SingleSlew)->Unit(benchmark::kNanosecond);

}  // namespace
