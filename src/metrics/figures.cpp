#include "fbsched/metrics/figures.hpp"

#include <fmt/format.h>

#include <cmath>

#include "fbsched/sky/bands.hpp"

namespace fbsched::metrics {
namespace {

void flatten_into(const nlohmann::json& j, const std::string& prefix, Figures& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      flatten_into(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
  } else if (j.is_number()) {
    out[prefix] = j.get<double>();
  } else if (j.is_null()) {
    out[prefix] = std::nan("");
  }  // arrays (histograms), strings and booleans are not figures
}

nlohmann::json num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

Figures flatten_figures(const nlohmann::json& metrics) {
  Figures f;
  flatten_into(metrics, "", f);
  // Whether the paper's tables stand beside the survey (metrics_json.cpp), as 1 or 0: an ensemble's mean is
  // 1 only when every realisation is comparable.
  if (metrics.contains("paper_comparable") && metrics["paper_comparable"].is_boolean())
    f["paper_comparable"] = metrics["paper_comparable"].get<bool>() ? 1.0 : 0.0;
  return f;
}

nlohmann::json Realisation::to_json() const {
  nlohmann::json f = nlohmann::json::object();
  for (const auto& [k, v] : figures) f[k] = num(v);
  return {
      {"configuration", label}, {"seed", seed}, {"ensemble", ensemble}, {"wall_s", wall_s}, {"figures", f}};
}

Realisation Realisation::from_json(const nlohmann::json& j) {
  Realisation r;
  r.label = j.at("configuration").get<std::string>();
  r.seed = j.at("seed").get<std::uint64_t>();
  r.wall_s = j.value("wall_s", 0.0);
  r.ensemble = j.value("ensemble", std::string());
  for (auto it = j.at("figures").begin(); it != j.at("figures").end(); ++it)
    r.figures[it.key()] = it.value().is_number() ? it.value().get<double>() : std::nan("");
  return r;
}

std::vector<std::string> headline_figures(const nlohmann::json& figures) {
  std::vector<std::string> names = {"visits", "open_shutter_fraction", "median_airmass", "median_fwhm_eff"};
  // The bands the figures have: the LSST's in their order, then any other telescope's (issue 27).
  std::string bands(sky::kBandNames.begin(), sky::kBandNames.end());
  for (auto it = figures.begin(); it != figures.end(); ++it) {
    const std::string& k = it.key();
    if (k.size() == 14 && k.rfind("bands.", 0) == 0 && k.substr(7) == ".visits" &&
        bands.find(k[6]) == std::string::npos)
      bands += k[6];
  }
  for (char b : bands) names.push_back(fmt::format("bands.{}.visits", b));
  for (const char* r : {"WFD", "NES", "SCP", "GP"}) {
    names.push_back(fmt::format("regions.{}.pair_fraction_median", r));
    names.push_back(fmt::format("regions.{}.internight_gap_median_days", r));
  }
  for (const char* r : {"WFD", "NES", "SCP", "GP"})
    for (char b : bands) names.push_back(fmt::format("regions.{}.{}.coadd_median", r, b));
  std::vector<std::string> present;
  for (const auto& n : names)
    if (figures.contains(n) && figures[n]["n"].get<int>() > 0) present.push_back(n);
  return present;
}

}  // namespace fbsched::metrics
