#include <fmt/format.h>

#include "commands.hpp"
#include "fbsched/io/config.hpp"
#include "fbsched/setup/validate.hpp"

namespace fbsched::app {

void add_config_command(CLI::App& app, const GlobalOptions& global) {
  auto* cmd = app.add_subcommand("config", "Print or check the configuration");
  auto dump = std::make_shared<bool>(false);
  cmd->add_flag("--dump", *dump, "Print the complete effective configuration (YAML)");
  cmd->callback([&global, dump] {
    const io::Config config = setup::load_validated_config(global.config_path);
    if (*dump) {
      fmt::print("{}", config.dump());
    } else {
      fmt::print("configuration OK{}\n",
                 global.config_path.empty() ? " (built-in defaults)" : ": " + global.config_path);
    }
  });
}

}  // namespace fbsched::app
