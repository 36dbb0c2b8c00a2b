#include "fbsched/weather/weather.hpp"

#include <fmt/format.h>

#include <map>
#include <mutex>

#include "fbsched/util/error.hpp"

namespace fbsched::weather {
namespace {

template <typename Factory>
struct Registry {
  std::mutex mutex;
  std::map<std::string, Factory> factories;
};

Registry<SeeingFactory>& seeing_registry() {
  static Registry<SeeingFactory> reg;
  static std::once_flag once;
  std::call_once(once, [] {
    reg.factories["lognormal"] = [](const SeeingModelParams& p, std::uint64_t seed, double noon) {
      return std::unique_ptr<SeeingSource>(new LogNormalSeeing(p, seed, noon));
    };
    reg.factories["csv"] = [](const SeeingModelParams& p, std::uint64_t, double) {
      if (p.csv.empty()) throw Error("seeing.model is csv but seeing.csv names no file");
      return std::unique_ptr<SeeingSource>(new ReplaySeeing(p.csv));
    };
  });
  return reg;
}

Registry<CloudFactory>& cloud_registry() {
  static Registry<CloudFactory> reg;
  static std::once_flag once;
  std::call_once(once, [] {
    reg.factories["markov"] = [](const CloudModelParams& p, std::uint64_t seed) {
      return std::unique_ptr<CloudSource>(new MarkovClouds(p, seed));
    };
    reg.factories["csv"] = [](const CloudModelParams& p, std::uint64_t) {
      if (p.csv.empty()) throw Error("clouds.model is csv but clouds.csv names no file");
      return std::unique_ptr<CloudSource>(new ReplayClouds(p.csv));
    };
  });
  return reg;
}

template <typename Factory>
const Factory& lookup(Registry<Factory>& reg, const std::string& kind, const std::string& name) {
  std::lock_guard lock(reg.mutex);
  auto it = reg.factories.find(name);
  if (it == reg.factories.end()) {
    std::string known;
    for (const auto& [k, v] : reg.factories) known += (known.empty() ? "" : ", ") + k;
    throw Error(fmt::format("unknown {} model '{}' (known: {})", kind, name, known));
  }
  return it->second;
}

}  // namespace

void register_seeing_model(const std::string& name, SeeingFactory factory) {
  auto& reg = seeing_registry();
  std::lock_guard lock(reg.mutex);
  reg.factories[name] = std::move(factory);
}

void register_cloud_model(const std::string& name, CloudFactory factory) {
  auto& reg = cloud_registry();
  std::lock_guard lock(reg.mutex);
  reg.factories[name] = std::move(factory);
}

std::unique_ptr<SeeingSource> make_seeing(const SeeingModelParams& p, std::uint64_t seed,
                                          double noon_fraction) {
  return lookup(seeing_registry(), "seeing", p.model)(p, seed, noon_fraction);
}

std::unique_ptr<CloudSource> make_clouds(const CloudModelParams& p, std::uint64_t seed) {
  return lookup(cloud_registry(), "cloud", p.model)(p, seed);
}

Weather::Weather(const WeatherParams& params, std::uint64_t seed, double noon_fraction)
    : params_(params),
      seeing_(make_seeing(params.seeing, seed, noon_fraction)),
      clouds_(make_clouds(params.clouds, seed)),
      downtime_(params.downtime, seed) {}

}  // namespace fbsched::weather
