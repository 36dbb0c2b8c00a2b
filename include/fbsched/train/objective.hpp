#pragma once
// Mission objectives (paper section 5.3): named plug-ins that score a simulated episode, higher is better.
// Built in: U1 = -sum(slew + 10 airmass), U2 = number of visits, the discounted sum of the TD instant reward,
// and metric-based objectives computed by the metrics module. A spec combines them with weights:
// "U2", or "U2:1,wfd_coverage:500".
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fbsched/io/config.hpp"
#include "fbsched/train/episode.hpp"

namespace fbsched::train {

// The instant reward of the TD experiment (paper 5.3.1): R = -(slew + airmass), slew in minutes (the unit of
// f1 in Phi1; in seconds the slew would swamp the airmass), each term weighted.
struct RewardParams {
  double slew_per_min = 1.0;
  double airmass = 1.0;
  double reward(const sim::VisitRow& v) const {
    return -(slew_per_min * v.slew_s / 60.0 + airmass * v.airmass);
  }
};

struct ObjectiveParams {
  double u1_airmass_weight = 10.0;  // U1 = -sum(slew_s + w X) (paper section 5.2)
  double discount = 0.9;            // gamma of discounted_reward
  RewardParams reward;
  int metrics_nside = 32;  // evaluation grid of the metric-based objectives
};

ObjectiveParams objective_params_from(const io::Config& c);

class Objective {
 public:
  virtual ~Objective() = default;
  virtual std::string name() const = 0;
  virtual double score(const EpisodeResult& episode) const = 0;
};

// What an objective may read besides the episode.
struct ObjectiveContext {
  const io::SurveyModel* model = nullptr;
  ObjectiveParams params;
};

using ObjectiveFactory = std::function<std::unique_ptr<Objective>(const ObjectiveContext&)>;
// A name taken already is an Error unless replace is true.
void register_objective(const std::string& name, ObjectiveFactory factory, bool replace = false);
std::vector<std::string> objective_names();
// A single name or a weighted sum "name:w,name:w"; a term "name@cap:w" counts only up to cap (w min(U, cap)).
// Throws Error naming an unknown objective or a bad number.
std::unique_ptr<Objective> make_objective(const std::string& spec, const ObjectiveContext& ctx);

}  // namespace fbsched::train
