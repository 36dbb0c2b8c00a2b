// `fbsched report RUN.db --out DIR`: the survey report as HTML and PNG figures (issue 6); `fbsched report
// --ensemble DIR --out R`: an ensemble's (issue 16).
#include <fmt/format.h>

#include "commands.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/report/compare_report.hpp"
#include "fbsched/report/ensemble_report.hpp"
#include "fbsched/report/report.hpp"
#include "fbsched/setup/validate.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::app {
namespace {

struct ReportArgs {
  std::string db, out, ensemble, compare, format = "png";
  int nside = 64;
  bool skip_bad_rows = false, same_scale = false;
};

void run_report(const GlobalOptions& global, const ReportArgs& a) {
  if (!a.ensemble.empty()) {
    if (!a.db.empty() || !a.compare.empty())
      throw Error("give a survey database or --ensemble DIR, not both");
    const auto files = report::write_ensemble_report(a.ensemble, a.out);
    fmt::print("wrote {}/index.html and {} figures\n", a.out, files.size() - 1);
    return;
  }
  if (a.db.empty()) throw Error("give a survey database (or --ensemble DIR)");
  const io::Config config = setup::load_config_for_database(global.config_path, a.db);
  const metrics::MetricsParams p = io::metrics_params_from(config, a.nside);
  // The band names are the run's: the report's readers take them from p.
  io::ReadOptions read;
  read.skip_bad_rows = a.skip_bad_rows;
  read.band_names = p.band_names;
  if (!a.compare.empty()) {
    const auto files = report::write_compare_report(a.db, a.compare, a.out, p, read);
    fmt::print("wrote {}/index.html, compare.json and {} figures\n", a.out, files.size() - 2);
    return;
  }
  report::ReportOptions ro;
  ro.same_scale = a.same_scale;
  ro.format = a.format;
  const auto files = report::write_report(a.db, a.out, p, read, ro);
  fmt::print("wrote {}/index.html and {} figures\n", a.out, files.size() - 1);
}

}  // namespace

void add_report_command(CLI::App& app, const GlobalOptions& global) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* cmd = app.add_subcommand("report", "HTML report with PNG figures of a survey database");
  cmd->add_option("db", args->db, "Survey database");
  cmd->add_option("--compare", args->compare, "A second survey database B: both side by side, with B - A");
  cmd->add_option("--ensemble", args->ensemble,
                  "The --out of fbsched ensemble: a report of its realisations");
  cmd->add_option("--out", args->out, "Output directory")->required();
  cmd->add_option("--nside", args->nside, "Evaluation HEALPix nside, a power of two up to 512 (default 64)");
  cmd->add_option("--format", args->format, "Figures as png (default), svg or pdf (vector, through cairo)");
  cmd->add_flag("--same-scale", args->same_scale,
                "One colour scale for the co-added depth maps of every band");
  cmd->add_flag("--skip-bad-rows", args->skip_bad_rows,
                "Leave out visits with a bad value (NULL, text, out of range) and say how many");
  cmd->callback([&global, args] { run_report(global, *args); });
}

}  // namespace fbsched::app
