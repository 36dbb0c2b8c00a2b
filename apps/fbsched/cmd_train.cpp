// `fbsched train td|de`: learn theta for an objective (issue 7; paper sections 3 and 5.3).
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "commands.hpp"
#include "fbsched/astro/time.hpp"
#include "fbsched/io/opsim_db.hpp"
#include "fbsched/io/survey_model.hpp"
#include "fbsched/setup/validate.hpp"
#include "fbsched/train/calibrate.hpp"
#include "fbsched/train/de_job.hpp"
#include "fbsched/train/parallel.hpp"
#include "fbsched/train/td.hpp"
#include "fbsched/train/trainer.hpp"
#include "fbsched/util/error.hpp"
#include "fbsched/util/limits.hpp"
#include "fbsched/util/mpi.hpp"
#include "train_output.hpp"

namespace fbsched::app {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

io::Config load_config(const GlobalOptions& g) {
  return setup::load_validated_config(g.config_path);
}

// Before a run: every output writable (not a directory, in a directory that exists).
void check_output(const std::string& path) {
  util::check_output_path(path);
}

struct TdArgs {
  std::string out, curve;
  std::optional<std::string> start;
  long decisions = 0;  // 0: the configuration's
  std::uint64_t seed = 1;
  int max_nights = 366;
  bool quiet = false;
};

void run_td(const GlobalOptions& g, const TdArgs& a) {
  check_output(a.out);
  const std::string curve = a.curve.empty() ? sibling_path(a.out, "_curve.csv") : a.curve;
  check_output(curve);
  const io::Config config = load_config(g);
  auto model = io::SurveyModel::build(config);
  train::TdParams p = train::td_params_from(config);
  if (a.decisions > 0) p.decisions = a.decisions;
  p.validate();
  const double start = a.start ? astro::parse_time_mjd(*a.start) : model->start_mjd;
  const train::TdResult r = train::train_td(*model, p, train::Episode{start, a.max_nights, 0.0, a.seed});
  if (static_cast<long>(r.curve.size()) < p.decisions)
    throw Error(fmt::format("train td: only {} decisions in {} nights", r.curve.size(), r.nights));

  std::string csv = "decision,alpha,td_error,reward";
  for (std::size_t k = 0; k < r.theta.size(); ++k) csv += fmt::format(",theta{}", k + 1);
  csv += "\n";
  for (const train::TdStep& s : r.curve) {
    csv += fmt::format("{},{:.9g},{:.9g},{:.9g}", s.decision, s.alpha, s.td_error, s.reward);
    for (double t : s.theta) csv += fmt::format(",{:.9g}", t);
    csv += "\n";
  }
  const std::string frag = theta_fragment(
      {"fbsched train td: temporal-difference learning (paper section 5.3.1)",
       fmt::format("{} decisions from MJD {:.5f}, weather seed {}, gamma {}, learning rate {} / ln^3(i + 1)",
                   p.decisions, start, a.seed, p.gamma, p.learning_rate),
       fmt::format("theta0 {}", theta_text(p.theta0))},
      r.theta);
  write_file_atomically(curve, csv);
  write_file_atomically(a.out, frag);
  if (!a.quiet) {
    std::printf("decisions   %ld in %d nights, %.1f s (%.3f ms each)\n", p.decisions, r.nights, r.wall_s,
                1e3 * r.wall_s / static_cast<double>(p.decisions));
    std::printf("theta       %s\n", theta_text(r.theta).c_str());
    std::printf("paper       (8.18, 1.04, 3.26, 7.59, 1.13)\n");
    std::printf("wrote       %s, %s\n", a.out.c_str(), curve.c_str());
  }
}

struct DeArgs {
  std::string out, history, checkpoint, objective;
  std::optional<std::string> start;
  int nights = 0, pop = 0, generations = -1, threads = 0;
  long max_evals = -1;
  double hours = -1.0;
  std::vector<std::uint64_t> seeds;
  std::uint64_t seed = 0;
  bool seed_given = false, quiet = false, no_holdout = false;
};

void run_de_ranked(const GlobalOptions& g, const DeArgs& a, const util::MpiSession& mpi);

void run_de(const GlobalOptions& g, const DeArgs& a) {
  util::MpiSession mpi;
  if (!mpi.active()) return run_de_ranked(g, a, mpi);
  try {
    run_de_ranked(g, a, mpi);
  } catch (const std::exception& e) {
    // Every rank parses the same input, so rank 0 reports it; then all ranks stop together.
    if (mpi.rank() == 0) std::fprintf(stderr, "fbsched: error: %s\n", e.what());
    mpi.abort(1);
  }
}

void run_de_ranked(const GlobalOptions& g, const DeArgs& a, const util::MpiSession& mpi) {
  const bool root = mpi.rank() == 0;
  if (root) check_output(a.out);
  const std::string history = a.history.empty() ? sibling_path(a.out, "_history.csv") : a.history;
  if (root) check_output(history);
  const io::Config config = load_config(g);
  train::DeJobOptions jo;
  jo.objective = a.objective;
  if (a.start) jo.start_mjd = astro::parse_time_mjd(*a.start);
  jo.nights = a.nights;
  jo.hours = a.hours;
  jo.seeds = a.seeds;
  if (a.pop > 0) jo.population = a.pop;
  if (a.generations >= 0) jo.generations = a.generations;
  if (a.max_evals >= 0) jo.max_evaluations = a.max_evals;
  if (a.seed_given) jo.seed = a.seed;
  jo.threads = a.threads;
  const train::DeJob job(config, jo);
  const io::SurveyModel* model = &job.model();
  const std::vector<train::Episode>& episodes = job.episodes();
  const std::string& objective = job.objective();
  const train::DeParams& dp = job.params();
  const io::ConfigView tc = config["train"];
  const int threads = job.threads();
  const train::BatchEvaluator local = job.local_evaluator();
  if (!root) {
    mpi.serve(local);
    return;
  }
  const train::BatchEvaluator evaluate = mpi.distribute(local);
  const auto t0 = Clock::now();
  long evals_before = 0;
  bool first = true;
  const bool tty = isatty(fileno(stderr)) != 0;
  const train::DeState s = job.run(evaluate, a.checkpoint, [&](const train::DeGeneration& gen) {
    if (first) {
      evals_before = gen.generation > 0 ? gen.evaluations : 0;
      first = false;
    }
    if (a.quiet) return;
    std::fprintf(
        stderr,
        "%sgeneration %d/%d  evaluations %ld  best %.6g  mean %.6g  diversity %.3f%s  theta %s  %.0f s\n",
        tty ? "" : "", gen.generation, dp.generations, gen.evaluations, -gen.best, -gen.mean, gen.diversity,
        gen.reseeded ? " (re-seeded)" : "", theta_text(gen.best_x).c_str(), seconds_since(t0));
  });
  mpi.finish();
  const double wall = seconds_since(t0);
  const train::DeGeneration& best = s.history.back();

  const std::string csv = job.history_csv(s);
  const std::string frag = theta_fragment(
      {fmt::format(
           "fbsched train de: objective {} = {:.6g} (mean over {} episode(s) of {} nights from MJD {:.5f})",
           objective, -best.best, episodes.size(), episodes[0].nights, episodes[0].start_mjd),
       fmt::format("eDE population {}, {} generations, {} evaluations, seed {}", dp.population,
                   best.generation, best.evaluations, dp.seed)},
      best.best_x);
  write_file_atomically(history, csv);
  write_file_atomically(a.out, frag);
  if (a.quiet) return;
  const long evals = best.evaluations - evals_before;
  std::printf("objective   %s = %.6g\n", objective.c_str(), -best.best);
  std::printf("theta       %s\n", theta_text(best.best_x).c_str());
  std::printf("evaluations %ld in %.1f s (%.2f per second, %d thread(s) x %d rank(s))\n", evals, wall,
              wall > 0 ? static_cast<double>(evals) / wall : 0.0, threads, mpi.size());
  if (!a.no_holdout) {
    // The trained theta against the configured one, on episodes it was not trained on.
    const std::vector<train::Episode> held = train::episodes_from(tc["holdout"], model->start_mjd);
    const train::ThetaObjective h(*model, held, objective);
    const std::vector<double> base = model->scheduler.theta;
    // theta0: the paper's mid-range start, one 5 per basis function.
    const std::vector<double> theta0(base.size(), 5.0);
    const std::vector<std::vector<double>> thetas = {theta0, base, best.best_x};
    const std::vector<double> v = util::parallel_map(3, threads, [&](int i) { return h(thetas[i]); });
    std::printf(
        "held-out    %s on %zu episode(s) of %d nights from MJD %.5f: theta0 %s %.6g, configured %s %.6g, "
        "trained %.6g\n",
        objective.c_str(), held.size(), held[0].nights, held[0].start_mjd, theta_text(theta0).c_str(), v[0],
        theta_text(base).c_str(), v[1], v[2]);
  }
  std::printf("wrote       %s, %s\n", a.out.c_str(), history.c_str());
}

struct S1Args {
  std::string db;
  double quantile = 0.8;
};

// The paper's rule for s1 on a simulated survey's visits; prints the value and a fragment that sets it.
void run_s1(const S1Args& a) {
  if (!std::filesystem::is_regular_file(a.db)) throw Error(fmt::format("{}: no such database", a.db));
  const io::OpsimDb db = io::OpsimDb::open(a.db, false);
  const train::S1Calibration c = train::calibrate_s1(db.visits(), a.quantile);
  std::printf("survey visits   %ld\n", c.visits);
  std::printf("slew (s)        median %.2f, %.0fth percentile %.2f\n", c.median_s, 100.0 * a.quantile,
              c.quantile_s);
  std::printf("s1              %.4f per minute (%.0f percent of visited Phi1 in [0, 1]; paper 0.43)\n",
              c.s1_per_min, 100.0 * a.quantile);
  std::printf("fragment        scheduler: {slew_scale_per_min: %.4g}\n", c.s1_per_min);
}

}  // namespace

void add_train_command(CLI::App& app, const GlobalOptions& global) {
  CLI::App* cmd =
      app.add_subcommand("train", "Learn theta for an objective (td: temporal differences; de: eDE)");
  cmd->require_subcommand(1);

  auto td = std::make_shared<TdArgs>();
  CLI::App* t =
      cmd->add_subcommand("td", "Temporal-difference learning along a simulated survey (paper 5.3.1)");
  t->add_option("--out", td->out, "theta as a configuration fragment (YAML)")->required();
  t->add_option("--curve", td->curve, "Training curve CSV (default: OUT's name with _curve.csv)");
  t->add_option("--decisions", td->decisions,
                fmt::format("Number of TD updates, 1 to {} (default: train.td.decisions, 3000)",
                            limits::kMaxTdDecisions))
      ->check(CLI::Range(1L, limits::kMaxTdDecisions));
  t->add_option("--start", td->start, "Start (MJD or ISO date; default: the survey start)");
  t->add_option("--seed", td->seed, "Weather seed")->check(seed_value());
  t->add_flag("--quiet", td->quiet, "No summary");
  t->callback([&global, td] { run_td(global, *td); });

  auto s1 = std::make_shared<S1Args>();
  CLI::App* s = cmd->add_subcommand(
      "s1", "Calibrate Phi1's scale s1 by the paper's rule on a simulated survey (80 percent in [0, 1])");
  s->add_option("db", s1->db, "A survey database (fbsched simulate --out)")->required();
  s->add_option("--quantile", s1->quantile, "Share of visited Phi1 values to bring into [0, 1] (0.8)")
      ->check(CLI::Range(0.01, 0.99));
  s->callback([s1] { run_s1(*s1); });

  auto de = std::make_shared<DeArgs>();
  CLI::App* d = cmd->add_subcommand(
      "de", "Adaptive differential evolution of theta on simulated episodes (paper 5.3.2)");
  d->add_option("--out", de->out, "theta as a configuration fragment (YAML)")->required();
  d->add_option("--history", de->history, "Per-generation CSV (default: OUT's name with _history.csv)");
  d->add_option("--objective", de->objective, "Objective name or weighted sum (default: train.objective)");
  d->add_option("--nights", de->nights, "Nights per episode (default: train.episodes.nights, 10)")
      ->check(CLI::Range(1, 3660));
  d->add_option("--hours", de->hours, "Hours per episode from its first night's start (0: whole nights)")
      ->check(CLI::Range(0.0, 24.0 * 3660));
  d->add_option("--start", de->start, "Episode start (MJD or ISO date; default: train.episodes.start)");
  d->add_option("--seeds", de->seeds, "Weather seeds, one episode each (default: train.episodes.seeds)")
      ->check(seed_value());
  d->add_option("--pop", de->pop, "Population (default: train.de.population, 50)")
      ->check(CLI::Range(5, 100000));
  d->add_option("--generations", de->generations, "Generations (default: train.de.generations, 50)")
      ->check(CLI::NonNegativeNumber);
  d->add_option("--max-evals", de->max_evals, "Budget in evaluations (default: train.de.max_evaluations)")
      ->check(CLI::NonNegativeNumber);
  d->add_option("--seed", de->seed, "Optimizer seed (default: train.de.seed)")
      ->check(seed_value())
      ->each([de](const std::string&) { de->seed_given = true; });
  d->add_option("--threads", de->threads, "Evaluation threads per process (default: all cores)")
      ->check(CLI::PositiveNumber);
  d->add_option("--checkpoint", de->checkpoint,
                "Checkpoint file: resumed from if it exists, written every generation");
  d->add_flag("--no-holdout", de->no_holdout, "Skip the held-out comparison at the end");
  d->add_flag("--quiet", de->quiet, "No progress or summary");
  d->callback([&global, de] { run_de(global, *de); });
}

}  // namespace fbsched::app
