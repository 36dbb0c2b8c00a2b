// eDE (train/de.hpp): convergence on standard functions, determinism across seeds, thread counts and
// checkpoints, bounds and fixed coordinates, diversity measure.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/scratch.hpp"
#include "fbsched/train/de.hpp"
#include "fbsched/train/parallel.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::train {
namespace {

double sphere(const Vector& x) {
  double s = 0.0;
  for (double v : x) s += (v - 1.0) * (v - 1.0);  // minimum 0 at (1, ..., 1)
  return s;
}

double rastrigin(const Vector& x) {
  double s = 10.0 * static_cast<double>(x.size());
  for (double v : x) s += v * v - 10.0 * std::cos(2.0 * 3.14159265358979323846 * v);
  return s;
}

DeParams params(int dim, double lo, double hi, int pop, int gens, std::uint64_t seed = 7) {
  DeParams p;
  p.population = pop;
  p.generations = gens;
  p.seed = seed;
  p.lower.assign(dim, lo);
  p.upper.assign(dim, hi);
  return p;
}

BatchEvaluator serial(double (*f)(const Vector&)) {
  return threaded_evaluator(f, 1);
}

TEST(DifferentialEvolution, FindsTheMinimumOfAConvexFunction) {
  const DifferentialEvolution de(params(5, -5.0, 5.0, 30, 150));
  const DeState s = de.run(serial(sphere));
  const DeGeneration& best = s.history.back();
  EXPECT_LT(best.best, 1e-8);
  for (double v : best.best_x) EXPECT_NEAR(v, 1.0, 1e-4);
  // The best never gets worse from one generation to the next (selection keeps it).
  for (std::size_t g = 1; g < s.history.size(); ++g) EXPECT_LE(s.history[g].best, s.history[g - 1].best);
}

TEST(DifferentialEvolution, FindsTheGlobalMinimumOfRastrigin) {
  // 5-D Rastrigin: ~10^5 local minima in the box, the global one at the origin.
  const DifferentialEvolution de(params(5, -5.12, 5.12, 40, 400));
  const DeState s = de.run(serial(rastrigin));
  EXPECT_LT(s.history.back().best, 1e-3);
  for (double v : s.history.back().best_x) EXPECT_NEAR(v, 0.0, 1e-2);
}

TEST(DifferentialEvolution, InitialPointsStartThePopulation) {
  DeParams p = params(3, -5.0, 5.0, 10, 0);
  p.generations = 1;
  p.initial = {{1.0, 1.0, 1.0}, {9.0, 1.0, 1.0}};  // the optimum, and a point clamped to the bounds
  const DeState s = DifferentialEvolution(p).run(serial(sphere));
  EXPECT_EQ(s.history[0].best, 0.0);  // generation 0 already holds the optimum
  EXPECT_EQ(s.history[0].best_x, (Vector{1.0, 1.0, 1.0}));
  // Without them generation 0 is random and worse; the other random points are the same either way.
  DeParams q = p;
  q.initial.clear();
  const DeState r = DifferentialEvolution(q).run(serial(sphere));
  EXPECT_GT(r.history[0].best, 0.0);
  p.initial = {{1.0, 1.0}};
  EXPECT_THROW(DifferentialEvolution(p).run(serial(sphere)), Error);
}

TEST(DifferentialEvolution, SameSeedSameResultOtherSeedDiffers) {
  const auto run = [](std::uint64_t seed) {
    return DifferentialEvolution(params(4, -5.12, 5.12, 12, 15, seed)).run(serial(rastrigin));
  };
  const DeState a = run(3), b = run(3), c = run(4);
  EXPECT_EQ(a.population, b.population);
  EXPECT_EQ(a.fitness, b.fitness);
  EXPECT_NE(a.population, c.population);
}

TEST(DifferentialEvolution, ThreadCountDoesNotChangeTheResult) {
  const DifferentialEvolution de(params(4, -5.12, 5.12, 12, 15));
  const DeState one = de.run(threaded_evaluator(rastrigin, 1));
  const DeState two = de.run(threaded_evaluator(rastrigin, 2));
  const DeState five = de.run(threaded_evaluator(rastrigin, 5));
  EXPECT_EQ(one.population, two.population);
  EXPECT_EQ(one.fitness, two.fitness);
  EXPECT_EQ(one.population, five.population);
  EXPECT_EQ(one.evaluations, two.evaluations);
}

TEST(DifferentialEvolution, CheckpointThenResumeEqualsAnUninterruptedRun) {
  const std::string path = fbsched::test::scratch("de_checkpoint.json");
  std::filesystem::remove(path);
  const DeState whole = DifferentialEvolution(params(4, -5.12, 5.12, 12, 20)).run(serial(rastrigin));
  // Stop after 8 generations, then continue the same file to 20.
  DifferentialEvolution(params(4, -5.12, 5.12, 12, 8)).run(serial(rastrigin), path);
  const DeState part = load_checkpoint(path, params(4, -5.12, 5.12, 12, 8));
  EXPECT_EQ(part.generation, 8);
  const DeState resumed = DifferentialEvolution(params(4, -5.12, 5.12, 12, 20)).run(serial(rastrigin), path);
  EXPECT_EQ(resumed.generation, 20);
  EXPECT_EQ(resumed.population, whole.population);
  EXPECT_EQ(resumed.fitness, whole.fitness);
  EXPECT_EQ(resumed.archive, whole.archive);
  ASSERT_EQ(resumed.history.size(), whole.history.size());
  EXPECT_EQ(resumed.history.back().best_x, whole.history.back().best_x);
}

TEST(DifferentialEvolution, CheckpointOfOtherParametersOrCorruptIsRefused) {
  const std::string path = fbsched::test::scratch("de_checkpoint_other.json");
  std::filesystem::remove(path);
  DifferentialEvolution(params(3, -1, 1, 10, 2)).run(serial(sphere), path);
  EXPECT_THROW(load_checkpoint(path, params(3, -1, 1, 11, 2)), Error);  // population differs
  EXPECT_THROW(DifferentialEvolution(params(3, -1, 1, 10, 4, 99)).run(serial(sphere), path), Error);  // seed
  std::ofstream(path) << "{\"format\": \"fbsched-de-checkpoint-1\", \"params\": ";
  EXPECT_THROW(load_checkpoint(path, params(3, -1, 1, 10, 2)), Error);
}

TEST(DifferentialEvolution, CheckpointOfAnotherObjectiveOrWithNanFitnessIsRefused) {
  const std::string path = fbsched::test::scratch("de_checkpoint_values.json");
  DeParams p = params(3, -1, 1, 10, 2);
  p.context = "objective U2";
  DifferentialEvolution(p).run(serial(sphere), path);
  EXPECT_NO_THROW(load_checkpoint(path, p));
  DeParams other = p;
  other.context = "objective wfd_coverage";
  EXPECT_THROW(load_checkpoint(path, other), Error);  // other fitness values: never mixed in
  // A NaN fitness or a member outside the bounds, written by hand into the file, is corruption.
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  nlohmann::json j = nlohmann::json::parse(ss.str());
  nlohmann::json nan_fitness = j;
  nan_fitness["fitness"][0] = "nan";
  std::ofstream(path) << nan_fitness.dump();
  try {
    load_checkpoint(path, p);
    ADD_FAILURE() << "a NaN fitness was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("fitness of member 0"), std::string::npos) << e.what();
  }
  nlohmann::json outside = j;
  outside["population"][1][0] = "7.5";
  std::ofstream(path) << outside.dump();
  EXPECT_THROW(load_checkpoint(path, p), Error);
}

TEST(DifferentialEvolution, RespectsBoundsAndFixedCoordinates) {
  DeParams p = params(5, 0.0, 10.0, 15, 20);
  p.lower[0] = p.upper[0] = 1.0;  // theta1 fixed, as in the paper
  std::vector<Vector> seen;
  const BatchEvaluator f = [&](const std::vector<Vector>& xs) {
    std::vector<double> v;
    for (const Vector& x : xs) {
      seen.push_back(x);
      v.push_back(sphere(x) + 3.0 * x[1]);  // pushes x[1] to its lower bound 0
    }
    return v;
  };
  const DeState s = DifferentialEvolution(p).run(f);
  for (const Vector& x : seen) {
    EXPECT_EQ(x[0], 1.0);
    for (std::size_t j = 1; j < x.size(); ++j) {
      EXPECT_GE(x[j], 0.0);
      EXPECT_LE(x[j], 10.0);
    }
  }
  EXPECT_EQ(static_cast<long>(seen.size()), s.evaluations);
  EXPECT_LT(s.history.back().best_x[1], 0.05);
}

TEST(DifferentialEvolution, BudgetInEvaluations) {
  DeParams p = params(3, -1, 1, 10, 0);
  p.max_evaluations = 55;
  const DeState s = DifferentialEvolution(p).run(serial(sphere));
  EXPECT_LE(s.evaluations, 55);
  EXPECT_GE(s.evaluations, 46);
}

TEST(DifferentialEvolution, DiversityIsEntropyOfTheGeneHistograms) {
  const DifferentialEvolution de(params(2, 0.0, 1.0, 10, 1));
  std::vector<Vector> same(10, Vector{0.5, 0.5});
  EXPECT_DOUBLE_EQ(de.diversity(same), 0.0);
  std::vector<Vector> spread;
  for (int i = 0; i < 10; ++i) spread.push_back({(i + 0.5) / 10.0, (9 - i + 0.5) / 10.0});
  EXPECT_NEAR(de.diversity(spread), 1.0, 1e-12);
  std::vector<Vector> two;
  for (int i = 0; i < 10; ++i) two.push_back({i < 5 ? 0.05 : 0.95, 0.5});
  // Gene 1 in two bins (ln 2 / ln 10), gene 2 in one (0).
  EXPECT_NEAR(de.diversity(two), 0.5 * std::log(2.0) / std::log(10.0), 1e-12);
}

TEST(DifferentialEvolution, DiversityCollapseReseedsTheWorst) {
  DeParams p = params(3, -5.12, 5.12, 20, 60);
  p.diversity_threshold = 0.6;  // high, so a converging population triggers it
  const DeState s = DifferentialEvolution(p).run(serial(rastrigin));
  int reseeds = 0;
  for (const DeGeneration& g : s.history) reseeds += g.reseeded;
  EXPECT_GT(reseeds, 0);
  // Re-seeding keeps the best.
  for (std::size_t g = 1; g < s.history.size(); ++g) EXPECT_LE(s.history[g].best, s.history[g - 1].best);
}

TEST(DifferentialEvolution, RejectsBadParameters) {
  EXPECT_THROW(DifferentialEvolution(params(3, -1, 1, 3, 10)), Error);
  EXPECT_THROW(DifferentialEvolution(params(3, 1, -1, 10, 10)), Error);
  EXPECT_THROW(DifferentialEvolution(params(3, -1, 1, 10, 0)), Error);  // no budget
}

TEST(ParallelMap, ResultsInTheirSlotsAndErrorsPropagate) {
  const std::vector<double> v = util::parallel_map(100, 3, [](int i) { return i * 2.0; });
  for (int i = 0; i < 100; ++i) EXPECT_EQ(v[i], i * 2.0);
  EXPECT_THROW(util::parallel_map(10, 2,
                                  [](int i) -> double {
                                    if (i == 7) throw Error("boom");
                                    return i;
                                  }),
               Error);
}

}  // namespace
}  // namespace fbsched::train
