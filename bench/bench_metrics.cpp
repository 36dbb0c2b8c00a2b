// Metrics of a ten-year-sized survey: 2 million visits (seeded, random over the southern sky, 800 a night) at
// nside 64. Target (issue 6): under 30 s on this machine.
#include <benchmark/benchmark.h>

#include <random>

#include "fbsched/io/config.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/metrics/metrics.hpp"

namespace {

using namespace fbsched;

metrics::VisitTable synthetic(std::size_t n) {
  metrics::VisitTable t;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    t.ra_deg.push_back(360.0 * u(rng));
    t.dec_deg.push_back(-90.0 + 100.0 * u(rng));
    t.mjd.push_back(60980.0 + static_cast<double>(i / 800) + 0.4 * (i % 800) / 800.0);
    t.exposure_s.push_back(30.0);
    t.band.push_back(static_cast<std::int8_t>(i % 6));
    t.airmass.push_back(1.0 + 0.5 * u(rng));
    t.m5.push_back(23.0 + 1.5 * u(rng));
    t.fwhm_eff.push_back(0.6 + 0.5 * u(rng));
    t.alt_deg.push_back(40.0 + 45.0 * u(rng));
    t.az_deg.push_back(360.0 * u(rng));
    t.slew_s.push_back(5.0);
    t.visit_s.push_back(34.0);
    t.night.push_back(static_cast<int>(i / 800));
  }
  return t;
}

void BM_MetricsTenYears(benchmark::State& state) {
  const metrics::VisitTable t = synthetic(static_cast<std::size_t>(state.range(0)));
  metrics::MetricsParams p;
  p.footprint = io::footprint_from(io::Config());
  for (auto _ : state) benchmark::DoNotOptimize(metrics::compute_metrics(t, p).visits);
}
BENCHMARK(BM_MetricsTenYears)->Arg(2000000)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
