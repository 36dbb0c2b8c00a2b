// Dates and times as every command takes them (--start, --mjd, survey.start): an MJD or an ISO date.
#include <string>

#include "fbsched/astro/time.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 256) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  return fbsched::fuzz::expect_only_errors([&] {
    const double mjd = fbsched::astro::parse_time_mjd(text);
    // Whatever is accepted is a real time that formats and converts.
    (void)fbsched::astro::format_iso(mjd, 3);
    (void)fbsched::astro::tt_jd(mjd);
  });
}
