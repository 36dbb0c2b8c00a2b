#pragma once
// Sub-commands of the fbsched tool. Each registers its options on the CLI11 app and runs when chosen.
#include <CLI/CLI.hpp>
#include <string>

namespace fbsched::app {

struct GlobalOptions {
  std::string config_path;  // --config FILE
};

void add_config_command(CLI::App& app, const GlobalOptions& global);
void add_ephem_command(CLI::App& app, const GlobalOptions& global);
void add_sky_command(CLI::App& app, const GlobalOptions& global);
void add_slew_command(CLI::App& app, const GlobalOptions& global);
void add_simulate_command(CLI::App& app, const GlobalOptions& global);
void add_explain_command(CLI::App& app, const GlobalOptions& global);
void add_metrics_command(CLI::App& app, const GlobalOptions& global);
void add_report_command(CLI::App& app, const GlobalOptions& global);
void add_train_command(CLI::App& app, const GlobalOptions& global);
void add_slices_command(CLI::App& app, const GlobalOptions& global);

}  // namespace fbsched::app
