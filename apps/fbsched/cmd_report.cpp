// `fbsched report RUN.db --out DIR`: the survey report as HTML and PNG figures (issue 6).
#include <fmt/format.h>

#include "commands.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/report/report.hpp"

namespace fbsched::app {
namespace {

struct ReportArgs {
  std::string db, out;
  int nside = 64;
};

void run_report(const GlobalOptions& global, const ReportArgs& a) {
  const io::Config config =
      global.config_path.empty() ? io::Config() : io::Config::from_file(global.config_path);
  const metrics::MetricsParams p = io::metrics_params_from(config, a.nside);
  const auto files = report::write_report(a.db, a.out, p);
  fmt::print("wrote {}/index.html and {} figures\n", a.out, files.size() - 1);
}

}  // namespace

void add_report_command(CLI::App& app, const GlobalOptions& global) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* cmd = app.add_subcommand("report", "HTML report with PNG figures of a survey database");
  cmd->add_option("db", args->db, "Survey database")->required();
  cmd->add_option("--out", args->out, "Output directory")->required();
  cmd->add_option("--nside", args->nside, "Evaluation HEALPix nside (default 64)");
  cmd->callback([&global, args] { run_report(global, *args); });
}

}  // namespace fbsched::app
