#pragma once
// Temporal-difference learning with linear function approximation (paper section 3.1, equation "TD
// update"): along the simulated survey, after each policy decision i+1,
//   theta_j <- theta_j + alpha_i (-theta . Phi(x_i) + gamma theta . Phi(x_{i+1}) - R_i) Phi_j(x_i),
// where Phi(x_i) are the basis functions of the pair chosen at decision i (its cost under theta is the
// policy's Phi~_theta(x_i)), and R_i = -(slew + airmass) is the reward of that visit. Decisions use the
// current theta (on-policy). alpha_i = a / ln^3(i + 1), i counted from 1 (the paper's a / ln^3(i) is infinite
// at i = 1), a = 0.01; gamma = 0.9; theta0 = (5, 5, 5, 5, 5) (paper section 5.3.1).
#include <vector>

#include "fbsched/io/config.hpp"
#include "fbsched/train/episode.hpp"
#include "fbsched/train/objective.hpp"

namespace fbsched::train {

struct TdParams {
  double gamma = 0.9;
  double learning_rate = 0.01;
  bool log10_rate = false;  // alpha_i = a / log10^3(i + 1) instead of the natural logarithm
  std::vector<double> theta0 = {5, 5, 5, 5, 5};
  long decisions = 3000;
  RewardParams reward;
  void validate() const;
};

TdParams td_params_from(const io::Config& c);

double td_alpha(double learning_rate, long i, bool log10_rate = false);

// One update in place; returns the temporal difference (the bracket).
double td_update(std::vector<double>& theta, const std::vector<double>& phi_i,
                 const std::vector<double>& phi_next, double reward_i, double alpha, double gamma);

struct TdStep {
  long decision = 0;  // i: the update concerns decision i, made with the theta before it
  double alpha = 0.0, td_error = 0.0, reward = 0.0;
  std::vector<double> theta;  // after the update
};

class TdLearner {
 public:
  explicit TdLearner(TdParams params);
  // A policy decision's chosen-pair basis functions and its visit's reward. From the second decision on,
  // updates theta for the previous one (until params.decisions updates are done). Returns true if theta
  // changed.
  bool observe(const std::vector<double>& phi, double reward);
  const std::vector<double>& theta() const { return theta_; }
  const std::vector<TdStep>& curve() const { return curve_; }
  bool done() const { return static_cast<long>(curve_.size()) >= p_.decisions; }

 private:
  TdParams p_;
  std::vector<double> theta_, prev_phi_;
  double prev_reward_ = 0.0;
  bool have_prev_ = false;
  std::vector<TdStep> curve_;
};

struct TdResult {
  std::vector<double> theta;
  std::vector<TdStep> curve;
  int nights = 0;  // nights simulated
  double wall_s = 0.0;
};

// Learns along one simulated survey from episode.start_mjd with its seed, night after night, until
// params.decisions updates (or episode.nights nights) are done. Deep-drilling and tracked-pair visits are
// interruptions, not policy decisions: they are skipped.
TdResult train_td(const io::SurveyModel& model, const TdParams& params, const Episode& episode);

}  // namespace fbsched::train
