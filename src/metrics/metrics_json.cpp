#include "fbsched/metrics/metrics_json.hpp"

#include <cmath>
#include <set>
#include <string>

namespace fbsched::metrics {

namespace {

nlohmann::json num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

std::string band_letters(const nlohmann::json& metrics) {
  if (metrics.contains("band_names") && metrics["band_names"].is_string())
    return metrics["band_names"].get<std::string>();
  return std::string(sky::kBandNames.begin(), sky::kBandNames.end());
}

long dd_band_visits(const nlohmann::json& metrics, const std::string& field, const std::string& band) {
  const nlohmann::json none = nlohmann::json::object();
  const nlohmann::json& seq = metrics.contains("dd_sequences") ? metrics["dd_sequences"] : none;
  if (seq.contains(field) && seq[field].contains(band) && seq[field][band].contains("visits"))
    return seq[field][band].value("visits", 0L);
  const nlohmann::json& all = metrics.contains("dd_visits") ? metrics["dd_visits"] : none;
  return all.contains(field) ? all[field].value(band, 0L) : 0L;
}

nlohmann::json to_json(const SurveyMetrics& m) {
  nlohmann::json j;
  j["visits"] = m.visits;
  j["nights"] = m.visits_per_night.size();  // the survey's span: the last night's index + 1
  j["open_shutter_fraction"] = num(m.open_shutter_fraction);
  j["median_airmass"] = num(m.median_airmass);
  j["median_fwhm_eff"] = num(m.median_fwhm_eff);
  for (int b = 0; b < sky::kNumBands; ++b) {
    if (!m.band_names.present(b)) continue;
    const auto& s = m.bands[b];
    j["bands"][m.band_names.str(b)] = {{"visits", s.visits},
                                       {"median_throughput", num(s.median_throughput)},
                                       {"coadd_median", num(s.coadd.median)},
                                       {"coadd_variance", num(s.coadd.variance)}};
  }
  for (const auto& name : m.region_names) {
    const auto& r = m.regions.at(name);
    nlohmann::json jr;
    for (int b = 0; b < sky::kNumBands; ++b) {
      if (!m.band_names.present(b)) continue;
      const auto& rb = r.bands[b];
      jr[m.band_names.str(b)] = {
          {"coadd_median", num(rb.coadd.median)},   {"coadd_variance", num(rb.coadd.variance)},
          {"visits_median", num(rb.visits.median)}, {"visits_p5", num(rb.visits.p5)},
          {"visits_p95", num(rb.visits.p95)},       {"cells_visited", rb.cells_visited},
          {"target_weight", r.target_weight[b]}};
    }
    jr["cells_never_observable"] = r.cells_never_observable;
    jr["never_observable_dec_deg"] = {num(r.never_observable_dec_min_deg),
                                      num(r.never_observable_dec_max_deg)};
    jr["pair_fraction_median"] = num(r.pair_fraction_median);
    jr["pair_fraction_scheduler_window_median"] = num(r.pair_fraction_scheduler_window_median);
    jr["internight_gap_median_days"] = num(r.internight_gap_median_d);
    jr["cells"] = r.cells;
    jr["cells_visited"] = r.cells_visited;
    j["regions"][name] = jr;
  }
  nlohmann::json gaps = nlohmann::json::array();
  for (std::size_t k = 0; k < m.revisit_gap_counts.size(); ++k)
    gaps.push_back({{"from_min", m.revisit_gap_edges_min[k]}, {"count", m.revisit_gap_counts[k]}});
  j["same_night_revisit_gaps"] = gaps;
  j["pairs"] = {
      {"window_min", {m.pair_window_min[0], m.pair_window_min[1]}},
      {"scheduler_window_min", {num(m.scheduler_pair_window_min[0]), num(m.scheduler_pair_window_min[1])}},
      {"window_pairs", m.window_pairs},
      {"two_band_share", num(m.two_band_pair_share)},
      {"gap_median_min", num(m.pair_gap_median_min)}};
  j["srd"] = {{"fo_area_deg2", num(m.fo_area_deg2)}, {"fo_nv", num(m.fo_nv)}};
  j["reach"] = {{"site_lat_deg", num(m.site_lat_deg)}, {"airmass_max", num(m.airmass_max)}};
  j["telescope"] = m.site_name;
  j["band_names"] = m.band_names.list("");
  // The paper's Tables 5 and 6 describe an LSST survey of its own five regions (WFD, GP, SCP, NES and the DD
  // fields) without rolling: a survey of another telescope, or of another footprint (the Rubin baseline's
  // Magellanic Clouds, bulge and Virgo, its rolling strips), is not set beside them.
  {
    static const std::set<std::string> kPaperRegions = {"WFD", "GP", "SCP", "NES", "DD"};
    bool paper_footprint = !m.rolling.has_value();
    for (const std::string& r : m.region_names)
      paper_footprint = paper_footprint && kPaperRegions.count(r) > 0;
    j["paper_comparable"] = m.site_name == "LSST" && paper_footprint;
  }
  {
    nlohmann::json bands = nlohmann::json::array();
    for (int b = 0; b < sky::kNumBands; ++b) {
      if (!m.band_names.present(b)) continue;
      if (m.survey_band[b]) bands.push_back(m.band_names.str(b));
    }
    j["survey_bands"] = bands;
  }
  nlohmann::json dd = nlohmann::json::object();
  for (const auto& [name, per_band] : m.dd_visits) {
    nlohmann::json f;
    long total = 0;
    for (int b = 0; b < sky::kNumBands; ++b) {
      if (!m.band_names.present(b)) continue;
      f[m.band_names.str(b)] = per_band[b];
      total += per_band[b];
    }
    f["total"] = total;
    dd[name] = f;
  }
  j["dd_visits"] = dd;
  // Per field and band: the nights its sequences were begun in, and the visits one sequence takes.
  nlohmann::json seq = nlohmann::json::object();
  for (const auto& [name, nights] : m.dd_nights) {
    const auto& per = m.dd_sequence_visits.at(name);
    const auto& taken = m.dd_sequence_taken.at(name);
    for (int b = 0; b < sky::kNumBands; ++b) {
      if (!m.band_names.present(b)) continue;
      seq[name][m.band_names.str(b)] = {
          {"nights", nights[b]}, {"visits_per_sequence", per[b]}, {"visits", taken[b]}};
    }
  }
  j["dd_sequences"] = seq;
  if (m.twilight) {
    const auto& w = *m.twilight;
    j["twilight_near_sun"] = {{"visits", w.visits},
                              {"visits_per_year", num(w.per_year)},
                              {"solar_elongation_median_deg", num(w.elong_median_deg)},
                              {"solar_elongation_p90_deg", num(w.elong_p90_deg)},
                              {"airmass_median", num(w.airmass_median)},
                              {"airmass_p90", num(w.airmass_p90)}};
  }
  if (m.too) {
    const auto& o = *m.too;
    auto count = [&](const SurveyMetrics::Too::Count& c) {
      return nlohmann::json{{"events", c.events},
                            {"observable", c.observable},
                            {"observable_at_alert", c.observable_at_alert},
                            {"begun", c.begun},
                            {"first_visit_within_1h_of_alert", c.first_within_1h},
                            {"completed", c.completed},
                            {"first_visit_delay_median_h", num(c.first_delay_median_h)}};
    };
    nlohmann::json kinds = nlohmann::json::object();
    for (const auto& [k, c] : o.by_kind) kinds[k] = count(c);
    j["too"] = {{"visits", o.visits},
                {"time_share", num(o.time_share)},
                {"events", count(o.all)},
                {"by_kind", kinds}};
  }
  if (m.rolling) {
    const auto& r = *m.rolling;
    nlohmann::json depth = nlohmann::json::array();
    for (double d : r.strip_r_depth) depth.push_back(num(d));
    j["rolling"] = {{"high_season_visits_per_cell", num(r.high)},
                    {"low_season_visits_per_cell", num(r.low)},
                    {"uniform_season_visits_per_cell", num(r.uniform)},
                    {"high_to_uniform", num(r.high_to_uniform)},
                    {"low_to_uniform", num(r.low_to_uniform)},
                    {"high_season_internight_gap_median_days", num(r.high_internight_gap_d)},
                    {"low_season_internight_gap_median_days", num(r.low_internight_gap_d)},
                    {"strip_r_coadd_median", depth},
                    {"strip_r_coadd_spread", num(r.strip_r_depth_spread)}};
  }
  return j;
}

nlohmann::json difference(const nlohmann::json& a, const nlohmann::json& b) {
  if (a.is_object() && b.is_object()) {
    nlohmann::json d = nlohmann::json::object();
    for (auto it = a.begin(); it != a.end(); ++it)
      if (b.contains(it.key())) d[it.key()] = difference(it.value(), b[it.key()]);
    return d;
  }
  if (a.is_array() && b.is_array() && a.size() == b.size()) {
    nlohmann::json d = nlohmann::json::array();
    for (std::size_t i = 0; i < a.size(); ++i) d.push_back(difference(a[i], b[i]));
    return d;
  }
  if (a.is_number() && b.is_number()) return b.get<double>() - a.get<double>();
  return nullptr;
}

}  // namespace fbsched::metrics
