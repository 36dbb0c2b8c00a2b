#include "fbsched/train/trainer.hpp"

#include <fmt/format.h>

#include "fbsched/astro/time.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::train {

std::vector<Episode> episodes_from(const io::ConfigView& s, double default_start_mjd) {
  const std::string start = s.text("start");
  const double start_mjd = start.empty() ? default_start_mjd : astro::parse_time_mjd(start);
  const int nights = s.integer("nights", 1, 3660);
  const double hours = s.has("hours") ? s.number("hours", 0.0, 24.0 * nights) : 0.0;
  std::vector<Episode> out;
  for (double seed : s.numbers("seeds", 0)) {
    if (!(seed >= 0 && seed == std::floor(seed))) s.fail("seeds", "seeds must be non-negative integers");
    out.push_back(Episode{start_mjd, nights, hours, static_cast<std::uint64_t>(seed)});
  }
  if (out.empty()) s.fail("seeds", "at least one seed is needed");
  return out;
}

DeParams de_params_from(const io::Config& c, std::size_t dim) {
  const io::ConfigView d = c["train"]["de"];
  DeParams p;
  p.population = d.integer("population", 5, 100000);
  p.generations = d.integer("generations", 0, 1000000);
  p.max_evaluations = d.integer("max_evaluations", 0, 2000000000);
  p.seed = static_cast<std::uint64_t>(d.integer("seed", 0, 2147483647));
  const double lo = d.number("lower", -1e9, 1e9), hi = d.number("upper", -1e9, 1e9);
  if (!(lo < hi)) d.fail("upper", "must be above lower");
  p.lower.assign(dim, lo);
  p.upper.assign(dim, hi);
  const double fixed = d.number("fixed_first", -1e9, 1e9);
  if (fixed >= 0.0 && !(fixed >= lo && fixed <= hi))
    d.fail("fixed_first", fmt::format("{} is outside the bounds [{}, {}]", fixed, lo, hi));
  if (fixed >= 0.0 && dim > 0) p.lower[0] = p.upper[0] = fixed;
  p.memory_size = d.integer("memory_size", 1, 1000);
  p.p_best_max = d.number("p_best_max", 1e-6, 1.0);
  p.histogram_bins = d.integer("histogram_bins", 2, 1000);
  p.diversity_threshold = d.number("diversity_threshold", 0.0, 0.999);
  p.reseed_fraction = d.number("reseed_fraction", 0.0, 0.999);
  if (d.flag("start_from_configured")) p.initial.push_back(c["scheduler"].numbers("theta", dim));
  return p;
}

ThetaObjective::ThetaObjective(const io::SurveyModel& model, std::vector<Episode> episodes,
                               const std::string& objective, bool share_conditions)
    : runner_(model, model.scheduler, std::move(episodes), share_conditions),
      objective_(make_objective(objective, ObjectiveContext{&model, objective_params_from(model.config)})) {}

double ThetaObjective::score(std::size_t episode, const std::vector<double>& theta, long* visits) const {
  const EpisodeResult r = runner_.run(episode, theta);
  if (visits) *visits = static_cast<long>(r.visits.size());
  return objective_->score(r);
}

double ThetaObjective::operator()(const std::vector<double>& theta) const {
  double s = 0.0;
  for (std::size_t i = 0; i < runner_.size(); ++i) s += score(i, theta);
  return s / static_cast<double>(runner_.size());
}

}  // namespace fbsched::train
