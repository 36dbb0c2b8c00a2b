// `fbsched report RUN.db --out DIR`: the survey report as HTML and PNG figures (issue 6).
#include <fmt/format.h>

#include "commands.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/report/report.hpp"
#include "fbsched/scheduler/scheduler.hpp"

namespace fbsched::app {
namespace {

struct ReportArgs {
  std::string db, out;
  int nside = 64;
};

void run_report(const GlobalOptions& global, const ReportArgs& a) {
  if (a.nside < 1 || a.nside > 1024 || (a.nside & (a.nside - 1)) != 0)
    throw Error(fmt::format("--nside {} must be a power of two from 1 to 1024", a.nside));
  const io::Config config =
      global.config_path.empty() ? io::Config() : io::Config::from_file(global.config_path);
  metrics::MetricsParams p;
  p.nside = a.nside;
  p.fov_radius_deg = io::fov_radius_deg_from(config);
  p.footprint = io::footprint_from(config);
  p.m5_best = scheduler::reference_m5(io::conditions_params_from(config),
                                      io::weather_params_from(config).seeing.median_fwhm500_arcsec);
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
