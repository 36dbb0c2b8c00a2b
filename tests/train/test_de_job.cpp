// The one eDE job of `fbsched train de` and Python's train_de (issue 24): overrides applied, budgets and
// threads checked, the checkpoint context naming what is optimised, and a tiny run whose history is the
// CSV both front ends write.
#include <gtest/gtest.h>

#include "fbsched/train/de_job.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::train {
namespace {

const io::Config& config() {
  static const io::Config c = io::Config::from_text(
      "train:\n  episodes:\n    start: '2026-01-05'\n    nights: 4\n    seeds: [3, 4]\n", "t");
  return c;
}

TEST(DeJob, AppliesTheOverridesToTheConfiguredEpisodesAndParameters) {
  DeJobOptions o;
  o.objective = "U2";
  o.nights = 1;
  o.hours = 0.5;
  o.seeds = {7, 8, 9};
  o.population = 6;
  o.generations = 2;
  o.seed = 11;
  o.threads = 1;
  const DeJob job(config(), o);
  ASSERT_EQ(job.episodes().size(), 3u);
  for (const Episode& e : job.episodes()) {
    EXPECT_EQ(e.nights, 1);
    EXPECT_DOUBLE_EQ(e.hours, 0.5);
    EXPECT_NEAR(e.start_mjd, 61045.0, 1e-9);  // the configured start, kept
  }
  EXPECT_EQ(job.episodes()[2].seed, 9u);
  EXPECT_EQ(job.params().population, 6);
  EXPECT_EQ(job.params().generations, 2);
  EXPECT_EQ(job.params().seed, 11u);
  EXPECT_EQ(job.threads(), 1);
  EXPECT_EQ(job.objective(), "U2");
  // The context a checkpoint must match names the objective, every episode and the basis functions.
  EXPECT_NE(job.params().context.find("objective U2;"), std::string::npos);
  EXPECT_NE(job.params().context.find("/1/0.5/9"), std::string::npos);
  EXPECT_EQ(job.dim(), job.model().scheduler.theta.size());
}

TEST(DeJob, AnotherObjectiveLabelChangesTheContextNotTheObjective) {
  DeJobOptions o;
  o.objective = "U2";
  o.objective_label = "python";
  o.generations = 1;
  const DeJob job(config(), o);
  EXPECT_EQ(job.objective(), "U2");
  EXPECT_EQ(job.params().context.rfind("objective python;", 0), 0u);
}

TEST(DeJob, RefusesABudgetOfNothingAndAbsurdThreads) {
  DeJobOptions o;
  o.generations = 0;
  o.max_evaluations = 0;
  EXPECT_THROW(DeJob(config(), o), Error);
  o.generations = -1;
  o.max_evaluations.reset();
  EXPECT_THROW(DeJob(config(), o), Error);
  DeJobOptions t;
  t.generations = 1;
  t.threads = 1000;
  EXPECT_THROW(DeJob(config(), t), Error);
  DeJobOptions small;
  small.generations = 1;
  small.population = 4;  // below eDE's minimum of 5
  EXPECT_THROW(DeJob(config(), small), Error);
  DeJobOptions u;
  u.objective = "no_such_objective";
  u.generations = 1;
  EXPECT_THROW(DeJob(config(), u), Error);
}

TEST(DeJob, ATinyRunWritesOneHistoryRowPerGeneration) {
  DeJobOptions o;
  o.objective = "U2";
  o.hours = 0.25;
  o.seeds = {1};
  o.population = 5;
  o.generations = 1;
  o.threads = 2;
  const DeJob job(config(), o);
  const DeState s = job.run(job.local_evaluator(), "", {});
  ASSERT_EQ(s.history.size(), 2u);  // the initial population and one generation
  const std::string csv = job.history_csv(s);
  EXPECT_EQ(csv.rfind("generation,evaluations,best,mean,diversity,reseeded,theta1,", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  // Objectives are maximised; DE minimised their negation: the CSV's best is the higher one.
  EXPECT_GE(-s.history.back().best, -s.history.back().mean - 1e-12);
}

}  // namespace
}  // namespace fbsched::train
