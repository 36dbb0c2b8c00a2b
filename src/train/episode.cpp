#include "fbsched/train/episode.hpp"

#include <fmt/format.h>

#include <cmath>

#include "fbsched/io/model_config.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::train {

EpisodeRunner::EpisodeRunner(const io::SurveyModel& model, scheduler::SchedulerParams policy,
                             std::vector<Episode> episodes, bool share_conditions)
    : m_(model), policy_(std::move(policy)), episodes_(std::move(episodes)) {
  if (episodes_.empty()) throw Error("training: no episodes");
  for (const Episode& e : episodes_) {
    if (e.nights < 1) throw Error("training: an episode needs at least one night");
    if (!(e.hours >= 0.0) || e.hours > 24.0 * e.nights)
      throw Error(fmt::format("training: episode hours {} out of range", e.hours));
    caches_.push_back(share_conditions ? std::make_shared<sim::ConditionsCache>() : nullptr);
    nights_.push_back(std::make_shared<sim::NightCache>());
  }
}

EpisodeResult EpisodeRunner::run(std::size_t i, const std::vector<double>& theta,
                                 const std::function<void(sim::Simulator&, const scheduler::Decision&,
                                                          const sim::VisitRow&)>& hook) const {
  const Episode& e = episodes_.at(i);
  sim::SimParams sp = io::sim_params_from(m_.config);
  sp.start_mjd = e.start_mjd;
  sp.explanations = false;
  sp.prefetch = false;  // the episodes of a population already fill the cores
  scheduler::SchedulerParams policy = policy_;
  if (theta.size() != policy.theta.size())
    throw Error(fmt::format("training: theta has {} values for {} basis functions", theta.size(),
                            policy.theta.size()));
  policy.theta = theta;
  sim::Simulator sim(m_, e.seed, sp, policy);
  if (caches_[i]) sim.use_conditions_cache(caches_[i]);
  sim.use_night_cache(nights_[i]);  // every candidate runs the episode's nights
  EpisodeResult r;
  r.episode = e;
  sim.on_visit([&](const scheduler::Decision& d, const sim::VisitRow& v) {
    r.phi.push_back(d.explanation.chosen.phi);
    r.kinds.push_back(static_cast<int>(d.kind));
    if (hook) hook(sim, d, v);
  });
  double stop = INFINITY;
  if (e.hours > 0.0) stop = sim.night_times(0).evening_night_mjd + e.hours / 24.0;
  for (int night = 0; night < e.nights; ++night) {
    if (sim.night_times(night).evening_night_mjd >= stop) break;
    sim::NightResult n = sim.run_night(night, stop);
    if (!n.visits.empty()) ++r.nights_observed;
    for (sim::VisitRow& v : n.visits) r.visits.push_back(std::move(v));
  }
  return r;
}

}  // namespace fbsched::train
