#pragma once
// Training set-ups from the configuration: the episodes, the objective of a theta (the mean score over the
// episodes), and the optimizer's parameters.
#include <memory>
#include <string>
#include <vector>

#include "fbsched/io/survey_model.hpp"
#include "fbsched/train/de.hpp"
#include "fbsched/train/episode.hpp"
#include "fbsched/train/objective.hpp"

namespace fbsched::train {

// Episodes of a config section (train.episodes or train.holdout); start "" means default_start_mjd.
std::vector<Episode> episodes_from(const io::ConfigView& section, double default_start_mjd);

// The DE parameters for a theta of dim values (train.de).
DeParams de_params_from(const io::Config& c, std::size_t dim);

// objective(theta) = mean over the episodes of the objective's score. Thread-safe (episodes share their
// conditions snapshots).
class ThetaObjective {
 public:
  ThetaObjective(const io::SurveyModel& model, std::vector<Episode> episodes, const std::string& objective,
                 bool share_conditions = true);
  double operator()(const std::vector<double>& theta) const;
  // Score and visits of one episode.
  double score(std::size_t episode, const std::vector<double>& theta, long* visits = nullptr) const;
  const EpisodeRunner& runner() const { return runner_; }
  const Objective& objective() const { return *objective_; }

 private:
  EpisodeRunner runner_;
  std::unique_ptr<Objective> objective_;
};

}  // namespace fbsched::train
