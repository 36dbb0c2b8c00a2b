// Training end to end: a short eDE run on U2 improves on theta0 on held-out episodes (other weather and
// dates), and is the same on one thread or two.
#include <gtest/gtest.h>

#include "fbsched/io/survey_model.hpp"
#include "fbsched/train/parallel.hpp"
#include "fbsched/train/trainer.hpp"

namespace fbsched::train {
namespace {

TEST(Training, TrainedThetaBeatsTheta0OnHeldOutEpisodes) {
  // The paper's experiment (5.3.2: U2 with the paper's five basis functions) on a small budget.
  const auto model =
      io::SurveyModel::build(io::Config::from_file(FBSCHED_SOURCE_DIR "/config/theta_paper_td.yaml"));
  const ThetaObjective train_f(*model, {{model->start_mjd, 1, 0.0, 1}, {model->start_mjd + 20, 1, 0.0, 2}},
                               "U2");
  DeParams p = de_params_from(model->config, static_cast<int>(model->scheduler.theta.size()));
  p.population = 8;
  p.generations = 4;
  const DifferentialEvolution de(p);
  const auto run = [&](int threads) {
    return de.run(threaded_evaluator([&](const Vector& x) { return -train_f(x); }, threads));
  };
  const DeState s = run(2);
  const Vector best = s.history.back().best_x;
  EXPECT_EQ(best[0], 1.0);  // theta1 fixed
  EXPECT_EQ(run(1).population, s.population);

  // Held out: other dates and weather seeds.
  const ThetaObjective held(
      *model, {{model->start_mjd + 120, 2, 0.0, 101}, {model->start_mjd + 200, 2, 0.0, 102}}, "U2");
  const std::vector<double> theta0(model->scheduler.theta.size(), 5.0);
  const std::vector<double> v = util::parallel_map(2, 2, [&](int i) { return held(i == 0 ? theta0 : best); });
  EXPECT_GT(v[1], v[0]) << "theta0 " << v[0] << " trained " << v[1];
}

}  // namespace
}  // namespace fbsched::train
