#pragma once
// What a survey database records about its run in the `info` table (the command line and the Python module
// write the same rows, so either can resume or explain the other's databases).
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "fbsched/io/config.hpp"
#include "fbsched/scheduler/scheduler.hpp"

namespace fbsched::io {

using InfoRows = std::vector<std::pair<std::string, std::string>>;

// The full configuration (config.<key path>), seed, start, version, and the policy (basis functions, theta,
// constraints).
InfoRows run_info(const io::Config& config, std::uint64_t seed, double start_mjd,
                  const scheduler::Scheduler& s);

// The policy in force from a night on (policy.from_night.NNNNNN.*), for `fbsched explain` after an --adjust.
InfoRows policy_info(int night, const scheduler::Scheduler& s);

}  // namespace fbsched::io
