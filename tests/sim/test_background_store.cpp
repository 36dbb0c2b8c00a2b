// A survey's nights written on another thread while the next one is simulated (RunOptions::background_store,
// issue 29): the store receives the same nights, in order, each whole, as when written in line; a write that
// fails stops the run with its own error and leaves every earlier night in the store.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "fbsched/io/model_config.hpp"
#include "fbsched/io/survey_model.hpp"
#include "fbsched/sim/survey_run.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::sim {
namespace {

// What a store was given: each night's row and visits, and the thread that wrote it.
struct Written {
  std::mutex mutex;
  std::vector<NightRow> nights;
  std::vector<std::vector<VisitRow>> visits;
  std::vector<std::thread::id> writers;
  int finished = 0;
};

class RecordingStore final : public SurveyStore {
 public:
  RecordingStore(std::shared_ptr<Written> out, int fail_at, int write_ms = 0)
      : out_(std::move(out)), fail_at_(fail_at), write_ms_(write_ms) {}
  int first_night() const override { return 0; }
  void write_night(const NightResult& r) override {
    if (r.row.night == fail_at_) throw Error("disk full");
    std::this_thread::sleep_for(std::chrono::milliseconds(write_ms_));
    EXPECT_GT(r.visits.size(), 0u);  // the night's copy is still alive while it is written
    std::lock_guard lock(out_->mutex);
    out_->nights.push_back(r.row);
    out_->visits.push_back(r.visits);
    out_->writers.push_back(std::this_thread::get_id());
  }
  void finish() override { ++out_->finished; }
  std::vector<VisitRow> stored_visits() const override {
    std::vector<VisitRow> all;
    for (const auto& v : out_->visits) all.insert(all.end(), v.begin(), v.end());
    return all;
  }
  std::vector<NightRow> stored_nights() const override { return out_->nights; }

 private:
  std::shared_ptr<Written> out_;
  int fail_at_, write_ms_;
};

std::shared_ptr<Written> run_survey(bool background, int nights, int fail_at, std::string* error = nullptr) {
  auto model = io::SurveyModel::build(io::Config());
  auto written = std::make_shared<Written>();
  RunOptions ro;
  ro.nights = nights;
  ro.background_store = background;
  SimParams sp = io::sim_params_from(model->config);
  SurveyRun run(*model, sp, ro,
                [&](Simulator&) { return std::make_unique<RecordingStore>(written, fail_at); });
  try {
    run.run();
  } catch (const Error& e) {
    if (error == nullptr) throw;
    *error = e.what();
  }
  return written;
}

TEST(BackgroundStore, WritesTheSameNightsInOrderOnAnotherThread) {
  const auto inline_ = run_survey(false, 4, -1);
  const auto background = run_survey(true, 4, -1);
  ASSERT_EQ(background->nights.size(), 4u);
  ASSERT_EQ(inline_->nights.size(), 4u);
  EXPECT_EQ(background->finished, 1);
  std::size_t total = 0;
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(background->nights[k].night, static_cast<int>(k));
    EXPECT_EQ(background->nights[k].visits, inline_->nights[k].visits);
    ASSERT_EQ(background->visits[k].size(), inline_->visits[k].size());
    for (std::size_t i = 0; i < background->visits[k].size(); ++i) {
      EXPECT_EQ(background->visits[k][i].mjd, inline_->visits[k][i].mjd);
      EXPECT_EQ(background->visits[k][i].band, inline_->visits[k][i].band);
      EXPECT_EQ(background->visits[k][i].m5, inline_->visits[k][i].m5);
    }
    total += background->visits[k].size();
    // Written off this thread in the background, on it in line.
    EXPECT_NE(background->writers[k], std::this_thread::get_id());
    EXPECT_EQ(inline_->writers[k], std::this_thread::get_id());
  }
  EXPECT_GT(total, 1000u);  // four nights of the default survey: a real survey was written
}

TEST(BackgroundStore, AFailedWriteStopsTheRunAndKeepsTheNightsBeforeIt) {
  std::string error;
  const auto w = run_survey(true, 8, 2, &error);
  EXPECT_EQ(error, "disk full");
  ASSERT_EQ(w->nights.size(), 2u);  // nights 0 and 1, whole; nothing after the failed one
  EXPECT_EQ(w->nights[0].night, 0);
  EXPECT_EQ(w->nights[1].night, 1);
  EXPECT_EQ(w->finished, 0);  // a failed survey is not finished
  // In line, the same failure stops it at the same place.
  std::string inline_error;
  const auto v = run_survey(false, 8, 2, &inline_error);
  EXPECT_EQ(inline_error, "disk full");
  EXPECT_EQ(v->nights.size(), 2u);
}

// A run let go while its night is still being written waits for the write, which reads the run's copy of
// the night to the end (under the sanitizers, a copy freed first is an error).
TEST(BackgroundStore, ARunLetGoWhileANightIsWrittenWaitsForTheWrite) {
  auto model = io::SurveyModel::build(io::Config());
  auto written = std::make_shared<Written>();
  RunOptions ro;
  ro.nights = 3;
  ro.background_store = true;
  {
    SurveyRun run(*model, io::sim_params_from(model->config), ro,
                  [&](Simulator&) { return std::make_unique<RecordingStore>(written, -1, 300); });
    run.step();  // night 0 goes to the other thread, which takes 300 ms over it
  }
  ASSERT_EQ(written->nights.size(), 1u);
  EXPECT_EQ(written->nights[0].night, 0);
  EXPECT_GT(written->visits[0].size(), 0u);
}

}  // namespace
}  // namespace fbsched::sim
