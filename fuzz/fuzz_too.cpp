// Target-of-opportunity events (issue 26): the bytes as one event's JSON (too.events, POST /v1/too,
// Survey.add_too all read it with parse_too_event) and as a probability map (CSV). A bad input is an
// fbsched::Error; an accepted event writes back (too_event_json) as JSON that reads as the same event, and
// tiles without a crash.
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

#include "fbsched/io/config.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/io/too_events.hpp"
#include "fbsched/scheduler/scheduler.hpp"
#include "fbsched/sky/grid.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 65536) return 0;
  static const fbsched::scheduler::TooParams too =
      fbsched::io::scheduler_params_from(fbsched::io::Config()).too;
  static const fbsched::sky::SkyGrid grid = fbsched::sky::SkyGrid::healpix(16);
  const std::string text(reinterpret_cast<const char*>(data), size);
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (!j.is_discarded()) {
    fbsched::fuzz::expect_only_errors([&] {
      const fbsched::scheduler::TooEvent e = fbsched::io::parse_too_event(j, too, 60980.5);
      const nlohmann::json back = fbsched::io::too_event_json(e, too);
      const fbsched::scheduler::TooEvent again = fbsched::io::parse_too_event(back, too, 60980.5);
      if (again.id != e.id || again.mjd != e.mjd || again.sequence != e.sequence ||
          again.map_pixels != e.map_pixels || again.radius_deg != e.radius_deg)
        std::abort();  // what is written must read back as itself
      (void)fbsched::scheduler::too_tiles_for(grid, e, 1.75);
    });
  }
  const std::string path = fbsched::fuzz::write_input(data, size, ".csv");
  fbsched::fuzz::expect_only_errors([&] { (void)fbsched::io::read_credible_region(path, 0.9); });
  return 0;
}
