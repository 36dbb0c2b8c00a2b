#pragma once
// Tonight's forecast (issue 26; after rubin_sim's sim_archive/prenight.py): from a survey's state (its visits
// so far replayed into the feature state), tonight simulated under several weather realisations, in
// threads sharing the weather-independent sky as an ensemble's realisations do, and summarised for an
// operator: the visits each realisation takes, the probability of observing in each hour and band and their
// expected counts, the expected visits per region and band, the filter changes, and the follow-ups pending.
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fbsched/sim/records.hpp"
#include "fbsched/sim/simulator.hpp"

namespace fbsched::sim {

struct PrenightOptions {
  int night = 0;                     // the night to forecast (the survey's night index)
  std::vector<std::uint64_t> seeds;  // one weather realisation per seed
  int threads = 1;
};

struct PrenightRun {
  std::uint64_t seed = 0;
  long visits = 0;
  int filter_changes = 0;
  double open_h = 0.0;  // hours with the dome open
  std::string status;   // observed, cloudy, downtime, no_night
};

struct PendingFollowUp {  // a target of opportunity with visits still owed tonight
  std::string id, sequence, kind;
  double alert_mjd = 0.0;
  long visits_so_far = 0, visits_planned = 0;
  double expected_tonight = 0.0;  // mean follow-up visits over the realisations
  std::string outlook;
};

struct PrenightForecast {
  int night = 0;
  sky::BandNames band_names;              // the telescope's
  double start_mjd = 0.0, end_mjd = 0.0;  // tonight's -12 deg twilights
  std::vector<PrenightRun> runs;
  // Hour bins (UTC, whole hours) covering the night: their starts, then per hour and band the share of
  // realisations that observe then in that band and the mean number of visits.
  std::vector<double> hour_start_mjd;
  std::vector<std::array<double, sky::kNumBands>> hour_probability, hour_expected;
  // Per footprint region (and "none" outside every region), per band: mean visits.
  std::vector<std::string> region_names;
  std::vector<std::array<double, sky::kNumBands>> region_expected;
  double visits_median = 0.0, visits_p10 = 0.0, visits_p90 = 0.0, filter_changes_median = 0.0;
  std::vector<PendingFollowUp> pending;
};

// visits and explanations: the survey so far (those of tonight and later are left out); received: the
// targets of opportunity received while it ran (the configuration's are the model's).
PrenightForecast prenight(const SurveyModel& model, const SimParams& params,
                          const std::vector<VisitRow>& visits,
                          const std::vector<ExplanationRow>& explanations,
                          const std::vector<scheduler::TooEvent>& received, const PrenightOptions& options);

// As JSON (what `fbsched prenight --json` prints and GET /v1/prenight answers; the page's input).
nlohmann::json prenight_json(const PrenightForecast& f);
// The night a user names: its index, or a date (the night beginning on that local date's evening).
int prenight_night(const Simulator& sim, const astro::Site& site, const std::string& text);

}  // namespace fbsched::sim
