// Our eDE (train/de.hpp) against pagmo2's DE (rand/1/exp, F = 0.8, CR = 0.9) and SaDE (jDE adaptation) on
// the same problem and evaluation budget: best value reached per number of evaluations, side by side.
// Problems: Rosenbrock and Rastrigin in D dimensions, and the scheduler's U2 objective on short episodes.
//
// Usage: compare_de [--dim 10] [--pop 30] [--generations 300] [--sched-pop 10] [--sched-generations 6]
//                   [--sched-nights 1] [--seed 1] [--no-scheduler]
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <string>
#include <vector>

#include "fbsched/io/survey_model.hpp"
#include "fbsched/train/de.hpp"
#include "fbsched/train/parallel.hpp"
#include "fbsched/train/trainer.hpp"

namespace {

using fbsched::train::Vector;
using Fn = std::function<double(const Vector&)>;

struct Problem {
  std::string name;
  Vector lower, upper;  // of the free coordinates
  Fn f;                 // of the free coordinates, minimised
};

// pagmo's user-defined problem around a point function.
struct Udp {
  const Problem* p = nullptr;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const { return {p->f(x)}; }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const { return {p->lower, p->upper}; }
};

// Best value after each generation, against evaluations.
using Trace = std::vector<std::pair<long, double>>;

Trace run_ours(const Problem& p, int pop, int gens, unsigned seed) {
  fbsched::train::DeParams d;
  d.population = pop;
  d.generations = gens;
  d.seed = seed;
  d.lower = p.lower;
  d.upper = p.upper;
  const fbsched::train::DeState s =
      fbsched::train::DifferentialEvolution(d).run(fbsched::train::threaded_evaluator(p.f, 1));
  Trace t;
  for (const auto& g : s.history) t.emplace_back(g.evaluations, g.best);
  return t;
}

template <typename Algo>
Trace run_pagmo(const Problem& p, int pop, int gens, Algo algo) {
  pagmo::population population(pagmo::problem(Udp{&p}), static_cast<pagmo::population::size_type>(pop),
                               algo.get_seed());
  Trace t;
  t.emplace_back(static_cast<long>(population.get_problem().get_fevals()), population.champion_f()[0]);
  for (int g = 0; g < gens; ++g) {
    population = algo.evolve(population);
    t.emplace_back(static_cast<long>(population.get_problem().get_fevals()), population.champion_f()[0]);
  }
  return t;
}

double best_at(const Trace& t, long evals) {
  double b = NAN;
  for (const auto& [e, v] : t)
    if (e <= evals) b = v;
  return b;
}

void compare(const Problem& p, int pop, int gens, unsigned seed, double sign) {
  std::printf("\n%s (%zu free dimensions; population %d, %d generations, seed %u)\n", p.name.c_str(),
              p.lower.size(), pop, gens, seed);
  const Trace ours = run_ours(p, pop, gens, seed);
  // Tolerances 0: no early stop, the same budget for everyone.
  const Trace de = run_pagmo(p, pop, gens, pagmo::de(1u, 0.8, 0.9, 2u, 0.0, 0.0, seed));
  const Trace sade = run_pagmo(p, pop, gens, pagmo::sade(1u, 2u, 1u, 0.0, 0.0, true, seed));
  std::printf("%12s %16s %16s %16s\n", "evaluations", "fbsched eDE", "pagmo DE", "pagmo SaDE");
  const long last = ours.back().first;
  const int rows = 12;
  for (int k = 0; k <= rows; ++k) {
    const long e = pop + (last - pop) * k / rows;
    std::printf("%12ld %16.6g %16.6g %16.6g\n", e, sign * best_at(ours, e), sign * best_at(de, e),
                sign * best_at(sade, e));
  }
}

double rosenbrock(const Vector& x) {
  double s = 0.0;
  for (std::size_t i = 0; i + 1 < x.size(); ++i)
    s += 100.0 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1.0 - x[i], 2);
  return s;
}

double rastrigin(const Vector& x) {
  double s = 10.0 * static_cast<double>(x.size());
  for (double v : x) s += v * v - 10.0 * std::cos(2.0 * 3.14159265358979323846 * v);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, double> opt = {{"--dim", 10},
                                       {"--pop", 30},
                                       {"--generations", 300},
                                       {"--sched-pop", 10},
                                       {"--sched-generations", 6},
                                       {"--sched-nights", 1},
                                       {"--seed", 1},
                                       {"--no-scheduler", 0}};
  for (int i = 1; i < argc; ++i) {
    if (!opt.count(argv[i])) {
      std::fprintf(stderr, "compare_de: unknown option %s\n", argv[i]);
      return 1;
    }
    if (std::strcmp(argv[i], "--no-scheduler") == 0) {
      opt["--no-scheduler"] = 1;
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "compare_de: %s needs a value\n", argv[i]);
      return 1;
    }
    opt[argv[i]] = std::atof(argv[i + 1]);
    ++i;
  }
  const int dim = static_cast<int>(opt["--dim"]);
  const unsigned seed = static_cast<unsigned>(opt["--seed"]);
  const int pop = static_cast<int>(opt["--pop"]), gens = static_cast<int>(opt["--generations"]);
  compare({fmt::format("Rosenbrock {}-D (minimum 0)", dim), Vector(dim, -5.0), Vector(dim, 10.0), rosenbrock},
          pop, gens, seed, 1.0);
  compare({fmt::format("Rastrigin {}-D (minimum 0)", dim), Vector(dim, -5.12), Vector(dim, 5.12), rastrigin},
          pop, gens, seed, 1.0);
  if (opt["--no-scheduler"] == 0) {
    // The paper's experiment in small: U2 over short episodes, theta1 fixed at 1, theta2..5 in [0, 10].
    const auto model = fbsched::io::SurveyModel::build(fbsched::io::Config());
    const fbsched::train::ThetaObjective u2(
        *model, {{model->start_mjd, static_cast<int>(opt["--sched-nights"]), 0.0, 1}}, "U2");
    const Problem p{fmt::format("Scheduler U2, {}-night episode (visits; maximised)",
                                static_cast<int>(opt["--sched-nights"])),
                    Vector(4, 0.0), Vector(4, 10.0), [&](const Vector& x) {
                      Vector theta = {1.0};
                      theta.insert(theta.end(), x.begin(), x.end());
                      return -u2(theta);
                    }};
    compare(p, static_cast<int>(opt["--sched-pop"]), static_cast<int>(opt["--sched-generations"]), seed,
            -1.0);
  }
  return 0;
}
