// fbsched: the Feature-Based telescope scheduler (Naghib et al. 2019) command-line tool.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <regex>
#include <string>

#include "commands.hpp"
#include "fbsched/util/error.hpp"

namespace {
// Messages from libraries (CLI11, nlohmann::json, yaml-cpp) may hold newlines or bytes that are not
// printable; an error is always one printable line.
std::string one_line(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n' || c == '\r' || c == '\t')
      out += ' ';
    else if (u < 0x20 || u == 0x7f)
      out += '?';
    else
      out += c;
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}
// No silent defaults (issue 23): a value given explicitly is used or refused, never taken as "not given".
// Every option of every command refuses an empty value, and a numeric one anything but a plain decimal
// number (nan, inf and hexadecimal were read as numbers or as defaults).
bool plain_decimal(const std::string& t) {
  static const std::regex number(R"(^[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?$)");
  return std::regex_match(t, number);
}

void refuse_silent_defaults(CLI::App& app) {
  for (CLI::Option* o : app.get_options()) {
    if (o->get_type_size() == 0) continue;  // a flag
    const std::string type = o->get_type_name();
    const bool numeric = type.find("FLOAT") != std::string::npos || type.find("INT") != std::string::npos ||
                         type.find("NUMBER") != std::string::npos;
    o->check(CLI::Validator(
        [numeric](std::string& text) -> std::string {
          if (text.empty()) return "an empty value (give a value or leave the option out)";
          if (numeric && !plain_decimal(text)) return "'" + text + "' is not a finite decimal number";
          return "";
        },
        ""));
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) refuse_silent_defaults(*sub);
}

}  // namespace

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
  fbsched::app::add_serve_command(app, global);
  fbsched::app::add_ensemble_command(app, global);
  fbsched::app::add_footprint_command(app, global);
  fbsched::app::add_too_events_command(app, global);
  fbsched::app::add_prenight_command(app, global);
  refuse_silent_defaults(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line, like every other error (CLI11's own exit prints a second "Run with --help" line).
    std::fprintf(stderr, "fbsched: error: %s (see fbsched --help)\n", one_line(e.what()).c_str());
    return e.get_exit_code() != 0 ? e.get_exit_code() : 2;
  } catch (const fbsched::Error& e) {
    std::fprintf(stderr, "fbsched: error: %s\n", one_line(e.what()).c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fbsched: error: %s\n", one_line(e.what()).c_str());
    return 1;
  }
  return 0;
}
