#include "fbsched/io/run_info.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

namespace fbsched::io {

InfoRows run_info(const io::Config& config, std::uint64_t seed, double start_mjd,
                  const scheduler::Scheduler& s) {
  InfoRows info;
  for (const auto& [k, v] : config.flatten()) info.emplace_back("config." + k, v);
  // The whole configuration as YAML, so that `report` and `metrics` judge the survey by its own telescope
  // without --config (issue 27).
  info.emplace_back("config_yaml", config.dump());
  info.emplace_back("seed", std::to_string(seed));
  info.emplace_back("start_mjd", fmt::format("{:.9f}", start_mjd));
  info.emplace_back("fbsched_version", FBSCHED_VERSION);
  info.emplace_back("basis_functions", nlohmann::json(s.basis_function_names()).dump());
  info.emplace_back("theta", nlohmann::json(s.params().theta).dump());
  info.emplace_back("constraints", nlohmann::json(s.constraint_names()).dump());
  return info;
}

InfoRows policy_info(int night, const scheduler::Scheduler& s) {
  const std::string p = fmt::format("policy.from_night.{:06d}.", night);
  return {{p + "basis_functions", nlohmann::json(s.basis_function_names()).dump()},
          {p + "theta", nlohmann::json(s.params().theta).dump()},
          {p + "constraints", nlohmann::json(s.constraint_names()).dump()}};
}

}  // namespace fbsched::io
