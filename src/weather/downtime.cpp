#include "fbsched/weather/downtime.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "fbsched/util/error.hpp"
#include "fbsched/util/random.hpp"

namespace fbsched::weather {

using util::key_uniform;
using util::Stream;
using util::stream_key;

void DowntimeParams::validate() const {
  double total = 0.0;
  for (const auto& r : unscheduled) {
    if (r.nights < 1 || r.nights > 366)
      throw Error(fmt::format("downtime.unscheduled: nights {} out of range [1, 366]", r.nights));
    if (!(r.probability >= 0.0 && r.probability <= 1.0))
      throw Error(fmt::format("downtime.unscheduled: probability {} out of range [0, 1]", r.probability));
    total += r.probability;
  }
  if (total > 1.0) throw Error("downtime.unscheduled: probabilities add up to more than 1");
  for (const auto& s : scheduled) {
    if (s.night < 0) throw Error(fmt::format("downtime.scheduled: night {} is negative", s.night));
    if (s.nights < 1) throw Error(fmt::format("downtime.scheduled: nights {} must be at least 1", s.nights));
  }
}

const char* to_string(DowntimeReason r) {
  switch (r) {
    case DowntimeReason::kNone:
      return "none";
    case DowntimeReason::kScheduled:
      return "scheduled";
    case DowntimeReason::kUnscheduled:
      return "unscheduled";
  }
  return "?";
}

DowntimeModel::DowntimeModel(DowntimeParams params, std::uint64_t seed)
    : params_(std::move(params)), seed_(seed) {
  params_.validate();
  for (const auto& r : params_.unscheduled) longest_ = std::max(longest_, r.nights);
}

int DowntimeModel::outage_started(int night) const {
  // One uniform per night; the rules take consecutive slices of [0, 1).
  const double u = key_uniform(stream_key(seed_, Stream::kDowntime, night));
  double edge = 0.0;
  for (const auto& r : params_.unscheduled) {
    edge += r.probability;
    if (u < edge) return r.nights;
  }
  return 0;
}

DowntimeReason DowntimeModel::at_night(int night) const {
  for (const auto& s : params_.scheduled)
    if (night >= s.night && night < s.night + s.nights) return DowntimeReason::kScheduled;
  for (int k = night - longest_ + 1; k <= night; ++k)
    if (outage_started(k) > night - k) return DowntimeReason::kUnscheduled;
  return DowntimeReason::kNone;
}

}  // namespace fbsched::weather
