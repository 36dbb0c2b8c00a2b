#include "fbsched/setup/validate.hpp"

#include "fbsched/io/model_config.hpp"
#include "fbsched/io/survey_model.hpp"
#include "fbsched/sim/simulator.hpp"
#include "fbsched/train/td.hpp"
#include "fbsched/train/trainer.hpp"

namespace fbsched::setup {

void validate_config(const io::Config& config) {
  auto model = io::SurveyModel::build(config);  // site, almanac, grid, footprint, conditions, observatory,
                                                // scheduler parameters, weather
  const sim::SimParams sp = io::sim_params_from(config);
  // Constructing the simulator resolves the basis functions and constraints by name and checks theta.
  const sim::Simulator simulator(*model, 1, sp);
  (void)simulator;
  const io::ConfigView t = config["train"];
  (void)train::objective_params_from(config);
  (void)train::td_params_from(config);
  (void)train::de_params_from(config, model->scheduler.theta.size());
  (void)train::episodes_from(t["episodes"], model->start_mjd);
  (void)train::episodes_from(t["holdout"], model->start_mjd);
  (void)train::make_objective(t.text("objective"),
                              train::ObjectiveContext{model.get(), train::objective_params_from(config)});
  (void)io::metrics_params_from(config, train::objective_params_from(config).metrics_nside);
}

io::Config load_validated_config(const std::string& path) {
  io::Config config = path.empty() ? io::Config() : io::Config::from_file(path);
  validate_config(config);
  return config;
}

}  // namespace fbsched::setup
