// TD learning (train/td.hpp): the update against the paper's equation by hand, the learning-rate schedule,
// the learner over a hand-built episode, and learning along a simulated survey.
#include <gtest/gtest.h>

#include <cmath>

#include "fbsched/io/survey_model.hpp"
#include "fbsched/train/td.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::train {
namespace {

TEST(Td, UpdateIsThePapersEquation) {
  // theta_j += alpha (-theta.Phi(x_i) + gamma theta.Phi(x_i+1) - R_i) Phi_j(x_i), by hand:
  // theta.Phi(x_i) = 1*0.5 + 2*1 = 2.5; theta.Phi(x_i+1) = 1*1 + 2*0 = 1;
  // delta = -2.5 + 0.9*1 - (-2) = 0.4; theta += 0.1*0.4*(0.5, 1) = (1.02, 2.04).
  std::vector<double> theta = {1.0, 2.0};
  const double delta = td_update(theta, {0.5, 1.0}, {1.0, 0.0}, -2.0, 0.1, 0.9);
  EXPECT_NEAR(delta, 0.4, 1e-15);
  EXPECT_NEAR(theta[0], 1.02, 1e-15);
  EXPECT_NEAR(theta[1], 2.04, 1e-15);
  EXPECT_THROW(td_update(theta, {1.0}, {1.0, 0.0}, 0.0, 0.1, 0.9), Error);
}

TEST(Td, LearningRateSchedule) {
  EXPECT_NEAR(td_alpha(0.01, 1), 0.01 / std::pow(std::log(2.0), 3), 1e-15);
  EXPECT_NEAR(td_alpha(0.01, 2999), 0.01 / std::pow(std::log(3000.0), 3), 1e-18);
  EXPECT_NEAR(td_alpha(0.01, 9, true), 0.01, 1e-15);  // log10(10) = 1
  for (long i = 1; i < 100; ++i) EXPECT_GT(td_alpha(0.01, i), td_alpha(0.01, i + 1));
}

TEST(Td, LearnerOnAHandBuiltEpisode) {
  // Three decisions with two basis functions; updates after the second and the third.
  TdParams p;
  p.theta0 = {5.0, 5.0};
  p.decisions = 10;
  TdLearner l(p);
  EXPECT_FALSE(l.observe({1.0, 0.0}, -1.5));  // decision 1: nothing to update yet
  EXPECT_TRUE(l.observe({0.0, 1.0}, -2.0));   // update for decision 1
  const double a1 = 0.01 / std::pow(std::log(2.0), 3);
  // delta1 = -(5*1) + 0.9*(5*1) - (-1.5) = 1.0; theta = (5 + a1, 5).
  EXPECT_NEAR(l.theta()[0], 5.0 + a1, 1e-12);
  EXPECT_NEAR(l.theta()[1], 5.0, 1e-12);
  EXPECT_TRUE(l.observe({0.5, 0.5}, -1.0));  // update for decision 2, with the updated theta
  const double a2 = 0.01 / std::pow(std::log(3.0), 3);
  const double c2 = 5.0, c3 = 0.5 * (5.0 + a1) + 0.5 * 5.0;
  const double d2 = -c2 + 0.9 * c3 + 2.0;
  EXPECT_NEAR(l.theta()[0], 5.0 + a1, 1e-12);
  EXPECT_NEAR(l.theta()[1], 5.0 + a2 * d2, 1e-12);
  ASSERT_EQ(l.curve().size(), 2u);
  EXPECT_NEAR(l.curve()[1].td_error, d2, 1e-12);
  EXPECT_EQ(l.curve()[1].decision, 2);
}

TEST(Td, StopsAfterTheRequestedDecisions) {
  TdParams p;
  p.theta0 = {1.0};
  p.decisions = 3;
  TdLearner l(p);
  for (int i = 0; i < 10; ++i) l.observe({1.0}, -1.0);
  EXPECT_EQ(l.curve().size(), 3u);
  EXPECT_TRUE(l.done());
}

TEST(Td, LearnsAlongASimulatedSurveyDeterministically) {
  const auto model = io::SurveyModel::build(io::Config());
  TdParams p = td_params_from(model->config);
  p.decisions = 400;
  const Episode e{model->start_mjd, 30, 0.0, 1};
  const TdResult a = train_td(*model, p, e), b = train_td(*model, p, e);
  ASSERT_EQ(a.curve.size(), 400u);
  EXPECT_EQ(a.theta, b.theta);
  EXPECT_NE(a.theta, p.theta0);
  for (const TdStep& s : a.curve) {
    EXPECT_TRUE(std::isfinite(s.td_error));
    EXPECT_LT(s.reward, 0.0);  // -(slew + airmass) with airmass >= 1
  }
  // Each step is the paper's update of the previous theta.
  for (std::size_t i = 1; i < a.curve.size(); ++i) {
    double change = 0.0;
    for (std::size_t k = 0; k < a.theta.size(); ++k)
      change += std::fabs(a.curve[i].theta[k] - a.curve[i - 1].theta[k]);
    EXPECT_LE(change, 5.0 * a.curve[i].alpha * std::fabs(a.curve[i].td_error) * 10.0);
  }
}

}  // namespace
}  // namespace fbsched::train
