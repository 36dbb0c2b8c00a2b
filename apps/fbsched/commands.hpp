#pragma once
// Sub-commands of the fbsched tool. Each registers its options on the CLI11 app and runs when chosen.
#include <CLI/CLI.hpp>
#include <string>

namespace fbsched::app {

// A seed: a decimal integer from 0 to 2^63 - 1 (no sign, no wrap-around of -1 into 2^64 - 1).
inline CLI::Validator seed_value() {
  return CLI::Validator(
      [](const std::string& text) -> std::string {
        if (text.empty() || text.size() > 19 || text.find_first_not_of("0123456789") != std::string::npos ||
            (text.size() == 19 && text > "9223372036854775807"))
          return "seed '" + text + "' is not an integer from 0 to 9223372036854775807";
        return "";
      },
      "SEED");
}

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
void add_serve_command(CLI::App& app, const GlobalOptions& global);  // serve and replay
void add_ensemble_command(CLI::App& app, const GlobalOptions& global);
void add_footprint_command(CLI::App& app, const GlobalOptions& global);
void add_too_events_command(CLI::App& app, const GlobalOptions& global);
void add_prenight_command(CLI::App& app, const GlobalOptions& global);

}  // namespace fbsched::app
