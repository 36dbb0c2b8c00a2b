#pragma once
// `fbsched replay` (issue 15): a client that plays telescope and weather from the simulator's own models,
// night by night, through a running service: at every moment the night loop would decide it asks
// POST /v1/next, does what the answer says with the simulated telescope, and reports the visit with
// POST /v1/observed under an id of its own. Transport failures and 5xx answers are retried (the service
// may be restarted meanwhile: the same report twice is stored once), 4xx answers are errors. With the
// service's configuration, start and seed, the service's database gets `fbsched simulate`'s visits.
#include <cstdint>
#include <functional>
#include <string>

#include "fbsched/io/config.hpp"

namespace fbsched::ops {

struct ReplayOptions {
  std::string url = "http://127.0.0.1:8080";
  std::string token;
  int nights = 1;
  double start_mjd = NAN;  // NaN: the configuration's
  std::uint64_t seed = 1;
  double retry_for_s = 120.0;  // give up when the service has not answered for this long
};

struct ReplayStats {
  long requests = 0, visits = 0, retries = 0, duplicates = 0;
  int first_night = 0;  // the survey night the replay began with
  double wall_s = 0.0;
};

ReplayStats replay(const io::Config& config, const ReplayOptions& options,
                   const std::function<void(int night, long visits)>& progress = {});

}  // namespace fbsched::ops
