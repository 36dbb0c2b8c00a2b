#include "fbsched/train/td.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "fbsched/io/model_config.hpp"
#include "fbsched/util/error.hpp"
#include "fbsched/util/limits.hpp"

namespace fbsched::train {

void TdParams::validate() const {
  if (!(gamma >= 0.0 && gamma <= 1.0)) throw Error("train.td.gamma must be in [0, 1]");
  if (!(learning_rate > 0.0)) throw Error("train.td.learning_rate must be positive");
  if (decisions < 1 || decisions > limits::kMaxTdDecisions)
    throw Error(
        fmt::format("train td: --decisions {} is out of range [1, {}]", decisions, limits::kMaxTdDecisions));
  for (double t : theta0)
    if (!std::isfinite(t)) throw Error("train.td.theta0 must be finite");
}

TdParams td_params_from(const io::Config& c) {
  const io::ConfigView t = c["train"]["td"];
  TdParams p;
  p.gamma = t.number("gamma", 0.0, 1.0);
  p.learning_rate = t.number("learning_rate", 1e-12, 1e3);
  p.log10_rate = t.choice("learning_rate_log", {"ln", "log10"}) == "log10";
  p.decisions = t.integer("decisions", 1, static_cast<int>(limits::kMaxTdDecisions));
  // Empty: the paper's mid-range start, 5 for every basis function, so that adding one needs no edit here
  // (issue 28); given: one value per basis function.
  const std::size_t n = c["scheduler"].texts("basis_functions").size();
  p.theta0 = t.numbers("theta0", 0);
  if (p.theta0.empty()) p.theta0.assign(n, 5.0);
  if (p.theta0.size() != n)
    t.fail("theta0", fmt::format("expected {} numbers (one per scheduler.basis_functions) or none, got {}", n,
                                 p.theta0.size()));
  p.reward = objective_params_from(c).reward;
  p.validate();
  return p;
}

double td_alpha(double learning_rate, long i, bool log10_rate) {
  const double x = static_cast<double>(i) + 1.0;
  const double l = log10_rate ? std::log10(x) : std::log(x);
  return learning_rate / (l * l * l);
}

double td_update(std::vector<double>& theta, const std::vector<double>& phi_i,
                 const std::vector<double>& phi_next, double reward_i, double alpha, double gamma) {
  if (phi_i.size() != theta.size() || phi_next.size() != theta.size())
    throw Error("td: basis functions and theta differ in length");
  double c_i = 0.0, c_next = 0.0;
  for (std::size_t j = 0; j < theta.size(); ++j) {
    c_i += theta[j] * phi_i[j];
    c_next += theta[j] * phi_next[j];
  }
  const double delta = -c_i + gamma * c_next - reward_i;
  for (std::size_t j = 0; j < theta.size(); ++j) theta[j] += alpha * delta * phi_i[j];
  return delta;
}

TdLearner::TdLearner(TdParams params) : p_(std::move(params)), theta_(p_.theta0) {
  p_.validate();
}

bool TdLearner::observe(const std::vector<double>& phi, double reward) {
  if (phi.size() != theta_.size()) throw Error("td: basis functions and theta differ in length");
  bool changed = false;
  if (have_prev_ && !done()) {
    TdStep s;
    s.decision = static_cast<long>(curve_.size()) + 1;
    s.alpha = td_alpha(p_.learning_rate, s.decision, p_.log10_rate);
    s.reward = prev_reward_;
    s.td_error = td_update(theta_, prev_phi_, phi, prev_reward_, s.alpha, p_.gamma);
    s.theta = theta_;
    curve_.push_back(std::move(s));
    changed = true;
  }
  prev_phi_ = phi;
  prev_reward_ = reward;
  have_prev_ = true;
  return changed;
}

TdResult train_td(const io::SurveyModel& model, const TdParams& params, const Episode& episode) {
  const auto t0 = std::chrono::steady_clock::now();
  TdLearner learner(params);
  sim::SimParams sp = io::sim_params_from(model.config);
  sp.start_mjd = episode.start_mjd;
  sp.explanations = false;
  scheduler::SchedulerParams policy = model.scheduler;
  if (params.theta0.size() != policy.theta.size())
    throw Error(fmt::format("td: theta0 has {} values for {} basis functions", params.theta0.size(),
                            policy.theta.size()));
  policy.theta = params.theta0;
  sim::Simulator sim(model, episode.seed, sp, policy);
  std::vector<double> phi;
  sim.on_visit([&](const scheduler::Decision& d, const sim::VisitRow& v) {
    if (d.kind != scheduler::DecisionKind::survey || learner.done()) return;
    phi.assign(d.explanation.chosen.phi.begin(), d.explanation.chosen.phi.end());
    if (learner.observe(phi, params.reward.reward(v))) sim.set_theta(learner.theta());
  });
  TdResult r;
  for (int night = 0; night < episode.nights && !learner.done(); ++night) {
    sim.run_night(night);
    ++r.nights;
  }
  r.theta = learner.theta();
  r.curve = learner.curve();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace fbsched::train
