#include <fmt/format.h>

#include "commands.hpp"
#include "fbsched/io/config.hpp"
#include "fbsched/io/model_config.hpp"

namespace fbsched::app {

void add_config_command(CLI::App& app, const GlobalOptions& global) {
  auto* cmd = app.add_subcommand("config", "Print or check the configuration");
  auto dump = std::make_shared<bool>(false);
  cmd->add_flag("--dump", *dump, "Print the complete effective configuration (YAML)");
  cmd->callback([&global, dump] {
    const io::Config config =
        global.config_path.empty() ? io::Config() : io::Config::from_file(global.config_path);
    // Build every model once so that range errors surface here too.
    io::site_from(config);
    io::almanac_options_from(config);
    io::survey_start_from(config);
    io::conditions_params_from(config);
    io::footprint_from(config);
    io::weather_params_from(config);
    if (*dump) {
      fmt::print("{}", config.dump());
    } else {
      fmt::print("configuration OK{}\n",
                 global.config_path.empty() ? " (built-in defaults)" : ": " + global.config_path);
    }
  });
}

}  // namespace fbsched::app
