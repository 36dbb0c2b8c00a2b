#include "fbsched/sim/survey_run.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "fbsched/sim/record_rules.hpp"
#include "fbsched/util/error.hpp"
#include "fbsched/util/limits.hpp"

namespace fbsched::sim {

std::string RunOptions::validate(const std::string& prefix) const {
  if (nights < 1 || nights > limits::kMaxNights)
    return fmt::format("{}nights {} is out of range [1, {}]", prefix, nights, limits::kMaxNights);
  if (explain_top_k < 0 || explain_top_k > limits::kMaxExplainTopK)
    return fmt::format("{}explain {} is out of range [0, {}]", prefix, explain_top_k,
                       limits::kMaxExplainTopK);
  if (seed > static_cast<std::uint64_t>(INT64_MAX))
    return fmt::format("{}seed {} is out of range [0, 9223372036854775807]", prefix, seed);
  if (start_mjd && !(*start_mjd >= kMinMjd && *start_mjd + nights <= kMaxMjd))
    return fmt::format(
        "the survey start MJD {:.1f} is outside the supported dates (MJD {:g} to {:g}, 1585 to 2406)",
        *start_mjd, kMinMjd, kMaxMjd - nights);
  return "";
}

int RunOptions::nights_from(std::optional<long long> nights, std::optional<double> years,
                            const std::string& prefix) {
  if (nights && years) throw Error(fmt::format("give {0}nights or {0}years, not both", prefix));
  constexpr double kMaxYears = limits::kMaxNights / 365.25;
  if (nights) {
    if (!(*nights >= 1 && *nights <= limits::kMaxNights))
      throw Error(fmt::format("{}nights {} is out of range [1, {}]", prefix, *nights, limits::kMaxNights));
    return static_cast<int>(*nights);
  }
  if (years) {
    if (!(*years > 0.0 && *years <= kMaxYears))
      throw Error(fmt::format("{}years {} is out of range (0, {:g}]", prefix, *years, kMaxYears));
    // Less than half a night is no survey (1e-9 years ran one night in silence).
    if (*years * 365.25 < 0.5)
      throw Error(
          fmt::format("{}years {:g} is less than one night (give {}nights N or at least {}years 0.0014)",
                      prefix, *years, prefix, prefix));
    return static_cast<int>(std::lround(*years * 365.25));
  }
  return 365;
}

SurveyRun::SurveyRun(SurveyModel& model, SimParams params, RunOptions options, const StoreFactory& store)
    : model_(model), o_(std::move(options)) {
  if (const std::string e = o_.validate(); !e.empty()) throw Error(e);
  if (o_.start_mjd) model_.start_mjd = *o_.start_mjd;
  if (!o_.open_ended)
    limits::check_memory(limits::simulation_bytes(model_.grid.size(), o_.nights, o_.explain_top_k),
                         fmt::format("a {}-night simulation", o_.nights).c_str());
  params.explain_top_k = o_.explain_top_k;
  sim_ = std::make_unique<Simulator>(model_, o_.seed, params);
  if (store) store_ = store(*sim_);
  first_ = next_ = store_ ? store_->first_night() : 0;
  tally_ = std::make_unique<SummaryBuilder>(model_);
  if (store_ && first_ > 0) {
    for (const VisitRow& v : store_->stored_visits()) tally_->add_visit(v);
    for (const NightRow& n : store_->stored_nights()) tally_->add_night(n);
  }
}

const NightResult& SurveyRun::step() {
  if (done()) throw Error("the survey is over: every night has been simulated");
  last_ = sim_->run_night(next_);
  store(last_);
  return last_;
}

void SurveyRun::store(const NightResult& r) {
  if (r.row.night != next_)
    throw Error(fmt::format("night {} stored where night {} is next", r.row.night, next_));
  if (store_ && o_.background_store) {
    settle();  // one night in flight: the nights go in in order, and a failed one stops the next
    written_ = std::make_unique<NightResult>(r);
    writing_ = std::async(std::launch::async,
                          [store = store_.get(), night = written_.get()] { store->write_night(*night); });
  } else if (store_) {
    store_->write_night(r);
  }
  if (o_.keep_records) {
    kept_visits_.insert(kept_visits_.end(), r.visits.begin(), r.visits.end());
    kept_nights_.push_back(r.row);
  }
  for (const VisitRow& v : r.visits) tally_->add_visit(v);
  tally_->add_night(r.row);
  decisions_ += r.decisions;
  decide_s_ += r.decide_s;
  visits_ += static_cast<std::int64_t>(r.visits.size());
  ++next_;
}

void SurveyRun::run(const std::function<void(const RunProgress&)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  while (!done()) {
    step();
    if (progress)
      progress({next_ - 1, first_, o_.nights, visits_,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()});
  }
  finish();
}

void SurveyRun::settle() const {
  if (writing_.valid()) writing_.get();
}

void SurveyRun::finish() {
  if (finished_) return;
  settle();
  if (store_) store_->finish();
  finished_ = true;
}

void SurveyRun::release_store() {
  // The night being written goes in first; its error, if any, is the caller's.
  settle();
  store_.reset();
}

std::vector<VisitRow> SurveyRun::visits() const {
  settle();
  if (store_ && (first_ > 0 || !o_.keep_records)) return store_->stored_visits();
  return kept_visits_;
}

std::vector<NightRow> SurveyRun::night_rows() const {
  settle();
  if (store_ && (first_ > 0 || !o_.keep_records)) return store_->stored_nights();
  return kept_nights_;
}

Summary SurveyRun::summary() const {
  return tally_->summary();
}

TooEventRow SurveyRun::add_too_event(scheduler::TooEvent event, const std::string& definition) {
  const int k = sim_->add_too_event(std::move(event));
  TooEventRow row = sim_->too_event_row(k, definition);
  settle();
  if (store_) store_->write_too_events({row});
  return row;
}

}  // namespace fbsched::sim
