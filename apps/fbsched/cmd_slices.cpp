// `fbsched slices`: controllability (paper section 5.2, Figure 4): the objective along one theta coordinate
// with the others fixed, as CSV and a PNG plot beside it.
#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "commands.hpp"
#include "fbsched/astro/time.hpp"
#include "fbsched/io/survey_model.hpp"
#include "fbsched/report/plot.hpp"
#include "fbsched/setup/validate.hpp"
#include "fbsched/train/parallel.hpp"
#include "fbsched/train/trainer.hpp"
#include "fbsched/util/error.hpp"
#include "fbsched/util/limits.hpp"
#include "train_output.hpp"

namespace fbsched::app {
namespace {

struct SlicesArgs {
  std::string out, objective, range;
  std::optional<std::string> start;
  int param = 0;
  double hours = 4.8;
  int nights = 1;
  std::uint64_t seed = 1;
  int threads = 0;
  bool quiet = false;
};

struct Range {
  double lo = 0, hi = 0;
  int n = 0;
};

Range parse_range(const std::string& s) {
  Range r;
  const auto a = s.find(':'), b = s.find(':', a == std::string::npos ? a : a + 1);
  bool ok = a != std::string::npos && b != std::string::npos;
  try {
    if (ok) {
      std::size_t u1 = 0, u2 = 0, u3 = 0;
      const std::string p1 = s.substr(0, a), p2 = s.substr(a + 1, b - a - 1), p3 = s.substr(b + 1);
      r.lo = std::stod(p1, &u1);
      r.hi = std::stod(p2, &u2);
      r.n = std::stoi(p3, &u3);
      ok = u1 == p1.size() && u2 == p2.size() && u3 == p3.size();
    }
  } catch (const std::exception&) {
    ok = false;
  }
  if (!ok || !std::isfinite(r.lo) || !std::isfinite(r.hi))
    throw Error(fmt::format("--range '{}': expected LO:HI:N, e.g. 0:10:21", s));
  if (r.n < 1 || r.n > limits::kMaxSlicePoints)
    throw Error(fmt::format("--range '{}': N must be in [1, {}]", s, limits::kMaxSlicePoints));
  if (r.n > 1 && !(r.hi > r.lo)) throw Error(fmt::format("--range '{}': HI must be above LO", s));
  return r;
}

void run_slices(const GlobalOptions& g, const SlicesArgs& a) {
  const Range range = parse_range(a.range);
  const std::filesystem::path out(a.out);
  const std::filesystem::path dir =
      out.parent_path().empty() ? std::filesystem::path(".") : out.parent_path();
  if (!std::filesystem::is_directory(dir))
    throw Error(fmt::format("output directory {} does not exist", dir.string()));
  const std::string png = sibling_path(a.out, ".png");
  const io::Config config = setup::load_validated_config(g.config_path);
  auto model = io::SurveyModel::build(config);
  const std::vector<double> theta = model->scheduler.theta;
  if (a.param < 1 || a.param > static_cast<int>(theta.size()))
    throw Error(fmt::format("--param {}: theta has coordinates 1 to {}", a.param, theta.size()));
  const std::string objective = a.objective.empty() ? config["train"].text("objective") : a.objective;
  const double start = a.start ? astro::parse_time_mjd(*a.start) : model->start_mjd;
  const double hours = a.hours > 0 ? a.hours : 0.0;
  const int nights = hours > 0 ? std::max(1, static_cast<int>(std::ceil(hours / 24.0)) + 1) : a.nights;
  const train::ThetaObjective f(*model, {train::Episode{start, nights, hours, a.seed}}, objective);

  std::vector<double> xs(range.n);
  for (int i = 0; i < range.n; ++i)
    xs[i] = range.n == 1 ? range.lo : range.lo + (range.hi - range.lo) * i / (range.n - 1);
  std::vector<long> visits(range.n, 0);
  const int threads = a.threads > 0 ? a.threads : util::hardware_threads();
  const std::vector<double> ys = util::parallel_map(range.n, threads, [&](int i) {
    std::vector<double> t = theta;
    t[a.param - 1] = xs[i];
    return f.score(0, t, &visits[i]);
  });
  const std::string name = objective.find_first_of(",:") == std::string::npos ? objective : "objective";
  std::string csv = fmt::format("theta{},{},visits\n", a.param, name);
  for (int i = 0; i < range.n; ++i) csv += fmt::format("{:.9g},{:.9g},{}\n", xs[i], ys[i], visits[i]);
  const std::string title = fmt::format(
      "{} against theta{} ({}; others {})", objective, a.param,
      hours > 0 ? fmt::format("{:g} h", hours) : fmt::format("{} nights", nights), theta_text(theta));
  const std::string png_tmp = png + ".tmp.png";
  report::xy_plot(png_tmp, title, fmt::format("theta{}", a.param), objective, xs, ys);
  write_file_atomically(a.out, csv);
  std::filesystem::rename(png_tmp, png);
  if (!a.quiet) {
    int best = 0;
    for (int i = 1; i < range.n; ++i)
      if (ys[i] > ys[best]) best = i;
    std::printf("%d points, best %s = %.6g at theta%d = %.4g; wrote %s and %s\n", range.n, objective.c_str(),
                ys[best], a.param, xs[best], a.out.c_str(), png.c_str());
  }
}

}  // namespace

void add_slices_command(CLI::App& app, const GlobalOptions& global) {
  auto args = std::make_shared<SlicesArgs>();
  CLI::App* cmd = app.add_subcommand("slices", "Controllability: the objective along one theta coordinate");
  cmd->add_option("--objective", args->objective,
                  "Objective name or weighted sum (default: train.objective)");
  cmd->add_option("--param", args->param, "Which theta coordinate, 1-based")->required();
  cmd->add_option("--range", args->range,
                  fmt::format("LO:HI:N, N points (1 to {}) from LO to HI", limits::kMaxSlicePoints))
      ->required();
  cmd->add_option("--hours", args->hours,
                  "Episode length in hours from the first night's start, up to 8784 (0: --nights)")
      ->check(CLI::Range(0.0, 8784.0));
  cmd->add_option("--nights", args->nights, "Episode length in nights when --hours is 0 (1 to 366)")
      ->check(CLI::Range(1, 366));
  cmd->add_option("--start", args->start, "Episode start (MJD or ISO date; default: the survey start)");
  cmd->add_option("--seed", args->seed, "Weather seed")->check(seed_value());
  cmd->add_option("--threads", args->threads, "Threads (default: all cores)")->check(CLI::PositiveNumber);
  cmd->add_option("--out", args->out, "CSV output; the PNG plot is written beside it")->required();
  cmd->add_flag("--quiet", args->quiet, "No summary line");
  cmd->callback([&global, args] { run_slices(global, *args); });
}

}  // namespace fbsched::app
