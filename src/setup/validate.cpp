#include "fbsched/setup/validate.hpp"

#include <filesystem>
#include <optional>

#include "fbsched/io/model_config.hpp"
#include "fbsched/io/opsim_db.hpp"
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

io::Config load_config_for_database(const std::string& path, const std::string& db_path) {
  if (!path.empty() || !std::filesystem::is_regular_file(db_path)) return load_validated_config(path);
  std::optional<std::string> yaml;
  try {
    yaml = io::OpsimDb::open(db_path, false).info("config_yaml");
  } catch (const Error&) {
    return load_validated_config(path);  // not a database fbsched can read: the reader will say why
  }
  if (!yaml) return load_validated_config(path);
  io::Config config = io::Config::from_text(*yaml, db_path + " (the configuration its run recorded)");
  validate_config(config);
  return config;
}

io::Config load_validated_config(const std::string& path) {
  io::Config config = path.empty() ? io::Config() : io::Config::from_file(path);
  validate_config(config);
  return config;
}

}  // namespace fbsched::setup
