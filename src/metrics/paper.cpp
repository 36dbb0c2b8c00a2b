#include "fbsched/metrics/paper.hpp"

#include <cmath>

namespace fbsched::metrics {
namespace {

nlohmann::json diff(const nlohmann::json& ours, const nlohmann::json& paper) {
  return ours.is_number() && paper.is_number() ? nlohmann::json(ours.get<double>() - paper.get<double>())
                                               : nlohmann::json(nullptr);
}

nlohmann::json at(const nlohmann::json& j, std::initializer_list<const char*> path) {
  const nlohmann::json* p = &j;
  for (const char* k : path) {
    if (!p->is_object() || !p->contains(k)) return nullptr;
    p = &(*p)[k];
  }
  return *p;
}

}  // namespace

const nlohmann::json& paper_results() {
  static const nlohmann::json j = nlohmann::json::parse(paper_results_text());
  return j;
}

nlohmann::json paper_comparison(const nlohmann::json& m, double tolerance_mag) {
  const nlohmann::json& p = paper_results();
  nlohmann::json out;
  out["source"] = p["source"];
  const nlohmann::json& fb5 = p["table5"]["modified_feature_based"];
  const nlohmann::json& v4_5 = p["table5"]["opsim_v4"];
  for (const char* k : {"open_shutter_fraction", "median_airmass"})
    out["table5"][k] = {{"ours", m.value(k, nlohmann::json())},
                        {"paper", fb5[k]},
                        {"difference", diff(m.value(k, nlohmann::json()), fb5[k])},
                        {"opsim_v4", v4_5[k]}};
  for (const char* b : {"g", "r"}) {
    const nlohmann::json t = at(m, {"bands", b, "median_throughput"});
    const nlohmann::json ours = t.is_number() ? nlohmann::json(100.0 * t.get<double>()) : nlohmann::json();
    const std::string key = std::string("median_throughput_percent_") + b;
    out["table5"][key] = {{"ours", ours},
                          {"paper", fb5["median_throughput_percent"][b]},
                          {"difference", diff(ours, fb5["median_throughput_percent"][b])},
                          {"opsim_v4", v4_5["median_throughput_percent"][b]}};
  }
  int cells = 0, short_cells = 0;
  const nlohmann::json& fb6 = p["table6"]["modified_feature_based"];
  const nlohmann::json& v4_6 = p["table6"]["opsim_v4"];
  for (auto r = fb6.begin(); r != fb6.end(); ++r)
    for (auto b = r.value().begin(); b != r.value().end(); ++b) {
      const nlohmann::json med = at(m, {"regions", r.key().c_str(), b.key().c_str(), "coadd_median"});
      const nlohmann::json var = at(m, {"regions", r.key().c_str(), b.key().c_str(), "coadd_variance"});
      const nlohmann::json d = diff(med, b.value()[0]);
      ++cells;
      if (!d.is_number() || d.get<double>() < -tolerance_mag) ++short_cells;
      out["table6"][r.key()][b.key()] = {{"ours_median", med},
                                         {"paper_median", b.value()[0]},
                                         {"difference", d},
                                         {"ours_variance", var},
                                         {"paper_variance", b.value()[1]},
                                         {"opsim_v4_median", v4_6[r.key()][b.key()][0]}};
    }
  out["table6_cells"] = cells;
  out["table6_short"] = short_cells;
  out["tolerance_mag"] = tolerance_mag;
  return out;
}

}  // namespace fbsched::metrics
