// fbsched: the Feature-Based telescope scheduler (Naghib et al. 2019) command-line tool.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "fbsched/util/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"fbsched " FBSCHED_VERSION ": Feature-Based telescope scheduler and survey simulator"};
  app.set_version_flag("--version", FBSCHED_VERSION);
  app.require_subcommand(1);
  // `fbsched simulate --config F ...` works as well as `fbsched --config F simulate ...`.
  app.fallthrough();
  fbsched::app::GlobalOptions global;
  app.add_option("--config", global.config_path,
                 "YAML file overriding any subset of the default configuration")
      ->check(CLI::ExistingFile);
  fbsched::app::add_config_command(app, global);
  fbsched::app::add_ephem_command(app, global);
  fbsched::app::add_sky_command(app, global);
  fbsched::app::add_slew_command(app, global);
  fbsched::app::add_simulate_command(app, global);
  fbsched::app::add_explain_command(app, global);
  fbsched::app::add_metrics_command(app, global);
  fbsched::app::add_report_command(app, global);
  fbsched::app::add_train_command(app, global);
  fbsched::app::add_slices_command(app, global);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const fbsched::Error& e) {
    std::fprintf(stderr, "fbsched: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fbsched: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
