// The CSV readers: the seeing and cloud series (weather replay), the fields grid, and the bare parser.
#include <string>

#include "fbsched/sky/grid.hpp"
#include "fbsched/util/csv.hpp"
#include "fbsched/weather/clouds.hpp"
#include "fbsched/weather/seeing.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 65536) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string path = fbsched::fuzz::write_input(data, size, ".csv");
  fbsched::fuzz::expect_only_errors([&] { (void)fbsched::util::parse_csv(text, "fuzz.csv"); });
  fbsched::fuzz::expect_only_errors([&] {
    fbsched::weather::ReplaySeeing s(path);
    (void)s.fwhm500_arcsec(60980.0);
  });
  fbsched::fuzz::expect_only_errors([&] {
    fbsched::weather::ReplayClouds c(path);
    (void)c.cloud_fraction(60980.0);
  });
  fbsched::fuzz::expect_only_errors([&] {
    const fbsched::sky::SkyGrid g = fbsched::sky::SkyGrid::fields_from_csv(path);
    if (g.size() > 0) (void)g.ra_rad(0);
  });
  return 0;
}
