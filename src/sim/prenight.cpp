// Tonight's forecast (prenight.hpp): each realisation a simulator of its own seed with the survey so far
// replayed into it, tonight's night run, and the nights' visits summarised. The realisations differ only in
// their weather (and dithers), so they share the sky snapshots (SkyCache), as ensembles do.
#include "fbsched/sim/prenight.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "fbsched/astro/angles.hpp"
#include "fbsched/astro/time.hpp"
#include "fbsched/sim/conditions_cache.hpp"
#include "fbsched/util/error.hpp"
#include "fbsched/util/limits.hpp"
#include "fbsched/util/parallel.hpp"

namespace fbsched::sim {

namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace

PrenightForecast prenight(const SurveyModel& model, const SimParams& params,
                          const std::vector<VisitRow>& visits,
                          const std::vector<ExplanationRow>& explanations,
                          const std::vector<scheduler::TooEvent>& received, const PrenightOptions& o) {
  if (o.seeds.empty()) throw Error("prenight: give at least one realisation");
  if (o.seeds.size() > 256)
    throw Error(fmt::format("prenight: {} realisations, more than 256", o.seeds.size()));
  if (o.night < 0) throw Error(fmt::format("prenight: night {} is before the survey's first night", o.night));
  // The survey so far: visits of earlier nights (a forecast is of the whole night).
  std::vector<VisitRow> before;
  for (const VisitRow& v : visits)
    if (v.night < o.night) before.push_back(v);
  std::vector<ExplanationRow> why;
  {
    std::vector<std::int64_t> ids;
    for (const VisitRow& v : before) ids.push_back(v.id);
    std::sort(ids.begin(), ids.end());
    for (const ExplanationRow& e : explanations)
      if (std::binary_search(ids.begin(), ids.end(), e.id)) why.push_back(e);
  }
  SimParams sp = params;
  sp.prefetch = false;  // the realisations are the parallelism
  sp.explanations = false;
  auto sky = std::make_shared<SkyCache>();
  const int n = static_cast<int>(o.seeds.size());
  std::vector<NightResult> nights(static_cast<std::size_t>(n));
  std::vector<std::vector<std::string>> too_ids(static_cast<std::size_t>(n));
  std::vector<PendingFollowUp> pending;
  PrenightForecast f;
  f.night = o.night;
  util::parallel_map(n, o.threads, [&](int r) {
    Simulator sim(model, o.seeds[static_cast<std::size_t>(r)], sp);
    sim.use_sky_cache(sky);
    for (const scheduler::TooEvent& e : received) sim.add_too_event(e);
    sim.replay(before, why);
    nights[static_cast<std::size_t>(r)] = sim.run_night(o.night);
    if (r == 0) {
      // The follow-ups with visits owed tonight: events alerted by tonight's end, not expired unbegun, and
      // with their last step not over at tonight's start.
      const astro::NightTimes nt = sim.night_times(o.night);
      f.start_mjd = nt.evening_night_mjd;
      f.end_mjd = nt.morning_night_mjd;
      const scheduler::TooParams& too = sim.scheduler().params().too;
      for (std::size_t k = 0; k < too.events.size(); ++k) {
        const scheduler::TooEvent& e = too.events[k];
        const scheduler::TooSequence& seq = too.sequences[e.sequence];
        const bool begun = sim.feature_state().too_begun(static_cast<int>(k));
        const double last_end = e.mjd + seq.steps.back().delay_h / 24.0 + 1.0;
        if (!(e.mjd < nt.morning_night_mjd && last_end > nt.evening_night_mjd)) continue;
        if (!begun && nt.evening_night_mjd >= e.mjd + e.expiry_days) continue;
        PendingFollowUp p;
        p.id = e.id;
        p.sequence = seq.name;
        p.kind = e.kind;
        p.alert_mjd = e.mjd;
        const int tiles = static_cast<int>(sim.scheduler().too_tiles(static_cast<int>(k)).size());
        p.visits_planned = seq.visits_per_tile() * tiles;
        for (const VisitRow& v : before)
          p.visits_so_far += v.target_name == e.id && v.reason.rfind("too", 0) == 0;
        p.outlook = sim.too_outlook(static_cast<int>(k)).text;
        pending.push_back(std::move(p));
      }
    }
    return 0.0;
  });
  // The hour bins: whole UTC hours from the one holding the night's start to the one holding its end.
  if (std::isfinite(f.start_mjd) && std::isfinite(f.end_mjd)) {
    for (double h = std::floor(f.start_mjd * 24.0) / 24.0; h < f.end_mjd; h += 1.0 / 24.0)
      f.hour_start_mjd.push_back(h);
  }
  const std::size_t hours = f.hour_start_mjd.size();
  f.hour_probability.assign(hours, {});
  f.hour_expected.assign(hours, {});
  f.band_names = model.observatory.params().band_names;
  const sky::Footprint& fp = model.footprint;
  for (int k = 0; k < fp.num_regions(); ++k) f.region_names.push_back(fp.region(k).name);
  f.region_names.push_back("none");
  f.region_expected.assign(f.region_names.size(), {});
  std::map<std::string, double> too_tonight;
  std::vector<double> counts, changes;
  for (int r = 0; r < n; ++r) {
    const NightResult& nr = nights[static_cast<std::size_t>(r)];
    PrenightRun run;
    run.seed = o.seeds[static_cast<std::size_t>(r)];
    run.visits = static_cast<long>(nr.visits.size());
    run.open_h = nr.row.open_s / 3600.0;
    run.status = nr.row.status;
    std::vector<std::array<bool, sky::kNumBands>> seen(hours);
    char prev = 0;
    for (const VisitRow& v : nr.visits) {
      const int b = f.band_names.index(v.band);
      if (prev != 0 && v.band != prev) ++run.filter_changes;
      prev = v.band;
      if (hours > 0) {
        const auto h = static_cast<std::size_t>(
            std::clamp((v.mjd - f.hour_start_mjd[0]) * 24.0, 0.0, static_cast<double>(hours) - 1.0));
        f.hour_expected[h][b] += 1.0 / n;
        seen[h][b] = true;
      }
      const int region =
          fp.region_of(model.grid.cell_at(astro::deg2rad(v.ra_deg), astro::deg2rad(v.dec_deg)));
      f.region_expected[region >= 0 ? region : f.region_names.size() - 1][b] += 1.0 / n;
      if (v.reason.rfind("too", 0) == 0) too_tonight[v.target_name] += 1.0 / n;
    }
    for (std::size_t h = 0; h < hours; ++h)
      for (int b = 0; b < sky::kNumBands; ++b) f.hour_probability[h][b] += seen[h][b] ? 1.0 / n : 0.0;
    counts.push_back(static_cast<double>(run.visits));
    changes.push_back(run.filter_changes);
    f.runs.push_back(run);
  }
  f.visits_median = quantile(counts, 0.5);
  f.visits_p10 = quantile(counts, 0.1);
  f.visits_p90 = quantile(counts, 0.9);
  f.filter_changes_median = quantile(changes, 0.5);
  for (PendingFollowUp& p : pending) p.expected_tonight = too_tonight[p.id];
  f.pending = std::move(pending);
  return f;
}

nlohmann::json prenight_json(const sim::PrenightForecast& f) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json j;
  j["night"] = f.night;
  j["start_mjd"] = num(f.start_mjd);
  j["end_mjd"] = num(f.end_mjd);
  j["start_utc"] = std::isfinite(f.start_mjd) ? astro::format_iso(f.start_mjd) : "";
  j["end_utc"] = std::isfinite(f.end_mjd) ? astro::format_iso(f.end_mjd) : "";
  j["realisations"] = f.runs.size();
  j["band_names"] = f.band_names.list("");
  j["visits"] = {{"median", num(f.visits_median)}, {"p10", num(f.visits_p10)}, {"p90", num(f.visits_p90)}};
  j["filter_changes_median"] = num(f.filter_changes_median);
  nlohmann::json runs = nlohmann::json::array();
  for (const sim::PrenightRun& r : f.runs)
    runs.push_back({{"seed", r.seed},
                    {"visits", r.visits},
                    {"filter_changes", r.filter_changes},
                    {"open_h", r.open_h},
                    {"status", r.status}});
  j["runs"] = runs;
  nlohmann::json hours = nlohmann::json::array();
  for (std::size_t h = 0; h < f.hour_start_mjd.size(); ++h) {
    nlohmann::json p, e;
    for (int b = 0; b < sky::kNumBands; ++b) {
      if (!f.band_names.present(b)) continue;
      p[f.band_names.str(b)] = f.hour_probability[h][b];
      e[f.band_names.str(b)] = f.hour_expected[h][b];
    }
    hours.push_back({{"start_mjd", f.hour_start_mjd[h]},
                     {"start_utc", astro::format_iso(f.hour_start_mjd[h]).substr(11, 5)},
                     {"probability", p},
                     {"expected_visits", e}});
  }
  j["hours"] = hours;
  nlohmann::json regions = nlohmann::json::object();
  for (std::size_t k = 0; k < f.region_names.size(); ++k) {
    nlohmann::json e;
    double total = 0.0;
    for (int b = 0; b < sky::kNumBands; ++b) {
      if (!f.band_names.present(b)) continue;
      e[f.band_names.str(b)] = f.region_expected[k][b];
      total += f.region_expected[k][b];
    }
    e["total"] = total;
    regions[f.region_names[k]] = e;
  }
  j["regions_expected_visits"] = regions;
  nlohmann::json pending = nlohmann::json::array();
  for (const sim::PendingFollowUp& p : f.pending)
    pending.push_back({{"id", p.id},
                       {"sequence", p.sequence},
                       {"kind", p.kind},
                       {"alert_mjd", p.alert_mjd},
                       {"alert_utc", astro::format_iso(p.alert_mjd)},
                       {"visits_so_far", p.visits_so_far},
                       {"visits_planned", p.visits_planned},
                       {"expected_tonight", p.expected_tonight},
                       {"outlook", p.outlook}});
  j["pending_follow_ups"] = pending;
  return j;
}

int prenight_night(const Simulator& sim, const astro::Site& site, const std::string& text) {
  if (!text.empty() && text.find_first_not_of("0123456789") == std::string::npos) {
    if (text.size() > 6 || std::stoi(text) >= limits::kMaxNights)
      throw Error(fmt::format("night {}: beyond the longest survey ({} nights)", text, limits::kMaxNights));
    return std::stoi(text);
  }
  double mjd = NAN;
  try {
    mjd = astro::parse_time_mjd(text);
  } catch (const Error& e) {
    throw Error(fmt::format("night '{:.40}': not a night index or a date ({})", text, e.what()));
  }
  // A date alone is 00:00 UTC; its local noon begins the local day whose evening begins the night.
  const int night = sim.night_of(std::floor(mjd) + site.local_noon_day_fraction() + 1e-6);
  if (night >= limits::kMaxNights)
    throw Error(
        fmt::format("night '{:.40}': beyond the longest survey ({} nights)", text, limits::kMaxNights));
  return night;
}

}  // namespace fbsched::sim
