#pragma once
// A training episode (paper section 5.3): a stretch of simulated survey (a start, a number of nights or of
// hours, a weather seed) run with a candidate theta, in memory. Candidates of a population run the same
// episodes, so their conditions snapshots are computed once and shared (sim::ConditionsCache).
#include <cstdint>
#include <memory>
#include <vector>

#include "fbsched/io/survey_model.hpp"
#include "fbsched/sim/simulator.hpp"

namespace fbsched::train {

struct Episode {
  double start_mjd = 0.0;  // night 0 is the night that starts after this
  int nights = 10;
  double hours = 0.0;  // > 0: only this many hours from the first night's start (the paper's 4.8 h slices)
  std::uint64_t seed = 1;
};

struct EpisodeResult {
  Episode episode;
  std::vector<sim::VisitRow> visits;
  std::vector<std::vector<float>> phi;  // the chosen pair's basis functions, per visit
  std::vector<int> kinds;               // scheduler::DecisionKind per visit
  int nights_observed = 0;
};

class EpisodeRunner {
 public:
  // policy: the scheduler parameters whose theta candidates replace. share_conditions: cache snapshots
  // across runs of the same episode (memory: ~0.8 MB a snapshot at nside 32, ~100 snapshots a night).
  EpisodeRunner(const io::SurveyModel& model, scheduler::SchedulerParams policy,
                std::vector<Episode> episodes, bool share_conditions = true);

  std::size_t size() const { return episodes_.size(); }
  const Episode& episode(std::size_t i) const { return episodes_[i]; }
  const io::SurveyModel& model() const { return m_; }
  const scheduler::SchedulerParams& policy() const { return policy_; }

  // Runs episode i with theta (one value per basis function). hook, if given, sees every visit and may
  // change theta through the simulator (TD learning).
  EpisodeResult run(std::size_t i, const std::vector<double>& theta,
                    const std::function<void(sim::Simulator&, const scheduler::Decision&,
                                             const sim::VisitRow&)>& hook = {}) const;

 private:
  const io::SurveyModel& m_;
  scheduler::SchedulerParams policy_;
  std::vector<Episode> episodes_;
  std::vector<std::shared_ptr<sim::ConditionsCache>> caches_;
  std::vector<std::shared_ptr<sim::NightCache>> nights_;  // per episode: its almanac, whatever the theta
};

}  // namespace fbsched::train
