// Scheduler decisions as the simulator makes them: one whole night (night 5 of the default survey: dark,
// clear), every decision timed inside the scheduler (features, the 13 constraints, the slew map for the cells
// the masks leave, the 5 basis functions, argmin, explanation). Target (issue 4): under 0.25 ms per decision,
// median, on one core, over all 12,288 nside-32 cells x the 5 loaded bands. Reported as the counter
// decision_ms; the iteration time is the whole night including conditions refreshes and visit records.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "fbsched/io/model_config.hpp"
#include "fbsched/io/survey_model.hpp"
#include "fbsched/sim/simulator.hpp"

namespace {

using namespace fbsched;

void BM_DecisionsOfNights(benchmark::State& state) {
  auto model = io::SurveyModel::build(io::Config());
  const sim::SimParams params = io::sim_params_from(model->config);
  double decide_s = 0.0;
  std::vector<float> all;
  for (auto _ : state) {
    sim::Simulator s(*model, 1, params);
    for (int n = static_cast<int>(state.range(0)); n < static_cast<int>(state.range(1)); ++n) {
      const sim::NightResult r = s.run_night(n);
      decide_s += r.decide_s;
      all.insert(all.end(), r.decision_ms.begin(), r.decision_ms.end());
      benchmark::DoNotOptimize(r.visits.data());
    }
  }
  std::sort(all.begin(), all.end());
  state.counters["decision_ms"] = all.empty() ? 0.0 : 1e3 * decide_s / static_cast<double>(all.size());
  state.counters["median_ms"] = all.empty() ? 0.0 : all[all.size() / 2];
  state.counters["p90_ms"] = all.empty() ? 0.0 : all[all.size() * 9 / 10];
  state.counters["decisions"] = static_cast<double>(all.size()) / static_cast<double>(state.iterations());
}
// Night 5 alone, and the first 20 nights (bright and dark time, DD sequences, cloudy spells).
BENCHMARK(BM_DecisionsOfNights)
    ->Args({5, 6})
    ->Args({0, 5})
    ->Args({12, 17})
    ->Args({0, 20})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
