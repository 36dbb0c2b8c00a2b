#pragma once
// One eDE training job (issue 24: `fbsched train de` and Python's train_de assembled it each on their own):
// the configuration's survey model, its train.episodes with the caller's overrides, the objective, the DE
// parameters (train.de with overrides) and their context string (what a checkpoint must match), the
// threaded evaluator, the run, and the history as CSV. The caller brings the front end: arguments, progress
// output, MPI distribution, files.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fbsched/io/config.hpp"
#include "fbsched/io/survey_model.hpp"
#include "fbsched/train/de.hpp"
#include "fbsched/train/episode.hpp"
#include "fbsched/train/parallel.hpp"
#include "fbsched/train/trainer.hpp"

namespace fbsched::train {

struct DeJobOptions {
  std::string objective;  // a spec such as "U2" or "footprint_balance:3,U2:1" ("": train.objective)
  // How the objective is named in the checkpoint context ("": the spec; Python's callables: "python").
  std::string objective_label;
  // Episode overrides (none: train.episodes as configured).
  std::optional<double> start_mjd;
  int nights = 0;                    // > 0: every episode this long
  double hours = -1.0;               // >= 0: every episode cut to this many hours
  std::vector<std::uint64_t> seeds;  // non-empty: one episode per seed, the first episode's dates
  // train.de overrides.
  std::optional<int> population, generations;
  std::optional<long> max_evaluations;
  std::optional<std::uint64_t> seed;
  int threads = 0;  // evaluator threads (0: the machine's)
};

class DeJob {
 public:
  // Throws Error naming the problem (a budget of nothing, threads out of range, an unknown objective).
  DeJob(const io::Config& config, const DeJobOptions& options);

  const io::SurveyModel& model() const { return *model_; }
  const std::vector<Episode>& episodes() const { return episodes_; }
  const std::string& objective() const { return objective_; }
  const DeParams& params() const { return dp_; }
  int threads() const { return threads_; }
  std::size_t dim() const { return model_->scheduler.theta.size(); }

  // This process's evaluator: the objective (negated: DE minimises, objectives are maximised) on threads().
  BatchEvaluator local_evaluator() const;
  // The eDE with evaluate (local_evaluator(), or MPI's distribution of it), resuming and saving checkpoint
  // when given; progress after every generation.
  DeState run(const BatchEvaluator& evaluate, const std::string& checkpoint,
              const std::function<void(const DeGeneration&)>& progress) const;
  // The history, one row per generation (objective values as maximised), theta1..thetaN.
  std::string history_csv(const DeState& s) const;

 private:
  std::unique_ptr<io::SurveyModel> model_;
  std::vector<Episode> episodes_;
  std::string objective_;
  DeParams dp_;
  int threads_ = 1;
  std::unique_ptr<ThetaObjective> f_;
};

}  // namespace fbsched::train
