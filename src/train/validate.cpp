#include "fbsched/train/validate.hpp"

#include "fbsched/io/model_config.hpp"
#include "fbsched/io/survey_model.hpp"
#include "fbsched/sim/simulator.hpp"
#include "fbsched/train/td.hpp"
#include "fbsched/train/trainer.hpp"

namespace fbsched::train {

void validate_config(const io::Config& config) {
  auto model = io::SurveyModel::build(config);  // site, almanac, grid, footprint, conditions, observatory,
                                                // scheduler parameters, weather
  const sim::SimParams sp = sim::sim_params_from(config);
  // Constructing the simulator resolves the basis functions and constraints by name and checks theta.
  const sim::Simulator simulator(*model, 1, sp);
  (void)simulator;
  const io::ConfigView t = config["train"];
  (void)objective_params_from(config);
  (void)td_params_from(config);
  (void)de_params_from(config, model->scheduler.theta.size());
  (void)episodes_from(t["episodes"], model->start_mjd);
  (void)episodes_from(t["holdout"], model->start_mjd);
  (void)make_objective(t.text("objective"), ObjectiveContext{model.get(), objective_params_from(config)});
  (void)io::metrics_params_from(config, objective_params_from(config).metrics_nside);
}

io::Config load_validated_config(const std::string& path) {
  io::Config config = path.empty() ? io::Config() : io::Config::from_file(path);
  validate_config(config);
  return config;
}

}  // namespace fbsched::train
