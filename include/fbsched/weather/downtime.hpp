#pragma once
// Downtime: scheduled maintenance (a configured list) and unscheduled outages (REFERENCE.md section 6,
// rubin's probabilities), drawn per night from a seeded stream so that night n's state depends only on the
// seed.
#include <cstdint>
#include <vector>

namespace fbsched::weather {

struct OutageRule {
  int nights = 1;
  double probability = 0.0;  // chance that a given night starts such an outage
};
struct ScheduledDowntime {
  int night = 0;   // first night, counted from the survey start
  int nights = 1;  // length
};
struct DowntimeParams {
  std::vector<OutageRule> unscheduled;
  std::vector<ScheduledDowntime> scheduled;
  void validate() const;
};

enum class DowntimeReason { kNone, kScheduled, kUnscheduled };
const char* to_string(DowntimeReason r);

class DowntimeModel {
 public:
  DowntimeModel(DowntimeParams params, std::uint64_t seed);
  DowntimeReason at_night(int night) const;
  bool is_down(int night) const { return at_night(night) != DowntimeReason::kNone; }
  // Length of the outage (in nights) that night n starts, 0 for none.
  int outage_started(int night) const;

 private:
  DowntimeParams params_;
  std::uint64_t seed_;
  int longest_ = 0;
};

}  // namespace fbsched::weather
