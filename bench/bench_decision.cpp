// Scheduler decisions as the simulator makes them: one whole night (night 5 of the default survey: dark,
// clear), every decision timed inside the scheduler (features, the 13 constraints, the slew map for the cells
// the masks leave, the 5 basis functions, argmin, explanation). Target (issue 4): under 0.25 ms per decision,
// median, on one core, over all 12,288 nside-32 cells x the 5 loaded bands. Reported as the counter
// decision_ms; the iteration time is the whole night including conditions refreshes and visit records.
#include <benchmark/benchmark.h>

#include "fbsched/io/survey_model.hpp"
#include "fbsched/sim/simulator.hpp"

namespace {

using namespace fbsched;

void BM_DecisionsOfANight(benchmark::State& state) {
  auto model = io::SurveyModel::build(io::Config());
  const sim::SimParams params = sim::sim_params_from(model->config);
  double decide_s = 0.0;
  std::int64_t decisions = 0;
  for (auto _ : state) {
    sim::Simulator s(*model, 1, params);
    const sim::NightResult r = s.run_night(static_cast<int>(state.range(0)));
    decide_s += r.decide_s;
    decisions += r.decisions;
    benchmark::DoNotOptimize(r.visits.data());
  }
  state.counters["decision_ms"] = decisions ? 1e3 * decide_s / static_cast<double>(decisions) : 0.0;
  state.counters["decisions"] = static_cast<double>(decisions) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_DecisionsOfANight)->Arg(5)->Arg(20)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
