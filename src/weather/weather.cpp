#include "fbsched/weather/weather.hpp"

#include <fmt/format.h>

#include "fbsched/util/error.hpp"
#include "fbsched/util/registry.hpp"

namespace fbsched::weather {
namespace {

util::Registry<SeeingFactory>& seeing_registry() {
  static util::Registry<SeeingFactory> reg("seeing model", [] {
    register_seeing_model("lognormal", [](const SeeingModelParams& p, std::uint64_t seed, double noon) {
      return std::unique_ptr<SeeingSource>(new LogNormalSeeing(p, seed, noon));
    });
    register_seeing_model("csv", [](const SeeingModelParams& p, std::uint64_t, double) {
      if (p.csv.empty()) throw Error("seeing.model is csv but seeing.csv names no file");
      return std::unique_ptr<SeeingSource>(new ReplaySeeing(p.csv));
    });
  });
  return reg;
}

util::Registry<CloudFactory>& cloud_registry() {
  static util::Registry<CloudFactory> reg("cloud model", [] {
    register_cloud_model("markov", [](const CloudModelParams& p, std::uint64_t seed) {
      return std::unique_ptr<CloudSource>(new MarkovClouds(p, seed));
    });
    register_cloud_model("csv", [](const CloudModelParams& p, std::uint64_t) {
      if (p.csv.empty()) throw Error("clouds.model is csv but clouds.csv names no file");
      return std::unique_ptr<CloudSource>(new ReplayClouds(p.csv));
    });
  });
  return reg;
}

}  // namespace

void register_seeing_model(const std::string& name, SeeingFactory factory, bool replace) {
  seeing_registry().add(name, std::move(factory), replace);
}

void register_cloud_model(const std::string& name, CloudFactory factory, bool replace) {
  cloud_registry().add(name, std::move(factory), replace);
}

std::unique_ptr<SeeingSource> make_seeing(const SeeingModelParams& p, std::uint64_t seed,
                                          double noon_fraction) {
  return seeing_registry().get(p.model)(p, seed, noon_fraction);
}

std::unique_ptr<CloudSource> make_clouds(const CloudModelParams& p, std::uint64_t seed) {
  return cloud_registry().get(p.model)(p, seed);
}

Weather::Weather(const WeatherParams& params, std::uint64_t seed, double noon_fraction)
    : params_(params),
      seeing_(make_seeing(params.seeing, seed, noon_fraction)),
      clouds_(make_clouds(params.clouds, seed)),
      downtime_(params.downtime, seed),
      wind_(params.wind, seed, noon_fraction) {}

}  // namespace fbsched::weather
