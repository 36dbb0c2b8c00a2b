#pragma once
// A survey database read for a forecast (`fbsched prenight`, issue 26): its visits, their explanations and
// the targets of opportunity it received, after checking that it was made with this configuration (the
// forecast replays it into this configuration's models). Nothing in the database changes.
#include <cstdint>
#include <string>
#include <vector>

#include "fbsched/io/config.hpp"
#include "fbsched/io/opsim_db.hpp"
#include "fbsched/scheduler/params.hpp"

namespace fbsched::io {

struct SurveySoFar {
  std::vector<sim::VisitRow> visits;
  std::vector<sim::ExplanationRow> explanations;
  std::vector<scheduler::TooEvent> received;  // from the service or Python (too_events, source not file)
  double start_mjd = 0.0;                     // the survey's night 0
  std::uint64_t seed = 0;                     // its weather seed
};

// Throws Error naming the database and what is wrong (not a survey database, another configuration).
SurveySoFar read_survey_so_far(const std::string& path, const Config& config,
                               const scheduler::TooParams& too);
// The same from an open database (the service's own).
std::vector<scheduler::TooEvent> received_too_events(const OpsimDb& db, const scheduler::TooParams& too);

}  // namespace fbsched::io
