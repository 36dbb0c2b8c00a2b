// The YAML configuration: parsed strictly, merged over the defaults, and every model built from it (the
// cheap ones; the sky grid and footprint are checked too, at the nside the input asks for up to 128).
#include <string>

#include "fbsched/io/config.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/sim/simulator.hpp"
#include "fbsched/train/td.hpp"
#include "fbsched/train/trainer.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 16384) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  return fbsched::fuzz::expect_only_errors([&] {
    const fbsched::io::Config c = fbsched::io::Config::from_text(text, "fuzz.yaml");
    (void)c.dump();
    (void)fbsched::io::site_from(c);
    (void)fbsched::io::almanac_options_from(c);
    (void)fbsched::io::survey_start_from(c);
    (void)fbsched::io::conditions_params_from(c);
    (void)fbsched::io::weather_params_from(c);
    (void)fbsched::io::observatory_params_from(c);
    (void)fbsched::io::scheduler_params_from(c);
    (void)fbsched::io::sim_params_from(c);
    (void)fbsched::train::td_params_from(c);
    (void)fbsched::train::objective_params_from(c);
    (void)fbsched::train::de_params_from(c, 6);
  });
}
