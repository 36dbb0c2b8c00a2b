// `fbsched metrics RUN.db [OTHER.db] [--nside N] [--json]`: the paper's Tables 5 and 6 and cadence figures
// for a survey database (ours or rubin_scheduler's), or two side by side with differences (issue 6).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/io/visit_table_reader.hpp"
#include "fbsched/metrics/metrics.hpp"
#include "fbsched/metrics/metrics_json.hpp"
#include "fbsched/metrics/paper.hpp"
#include "fbsched/setup/validate.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::app {
namespace {

struct MetricsArgs {
  std::vector<std::string> dbs;
  int nside = 64;
  bool json = false;
  bool paper = false;
  bool skip_bad_rows = false;
};

std::string cell(const nlohmann::json& v, const char* f = "{:.3f}") {
  if (v.is_null()) return "-";
  if (v.is_number_integer()) return std::to_string(v.get<long>());
  return fmt::format(fmt::runtime(f), v.get<double>());
}

// A band either survey asks for or takes (metrics survey_bands; issue 27), and a region with cells: the
// rows of another telescope's survey are its own.
bool survey_band(const std::vector<nlohmann::json>& runs, const std::string& k) {
  for (const auto& r : runs)
    if (!r.contains("survey_bands") ||
        std::find(r["survey_bands"].begin(), r["survey_bands"].end(), k) != r["survey_bands"].end())
      return true;
  return false;
}
bool region_has_cells(const std::vector<nlohmann::json>& runs, const std::string& region) {
  for (const auto& r : runs)
    if (!r["regions"].contains(region) || r["regions"][region].value("cells", 1) > 0) return true;
  return false;
}

void print_tables(const std::vector<nlohmann::json>& runs, const std::vector<std::string>& names) {
  const bool two = runs.size() == 2;
  auto row = [&](const std::string& label, const std::function<nlohmann::json(const nlohmann::json&)>& get,
                 const char* f = "{:.3f}") {
    std::string line = fmt::format("  {:<28}", label);
    for (const auto& r : runs) line += fmt::format(" {:>12}", cell(get(r), f));
    if (two) {
      const auto a = get(runs[0]), b = get(runs[1]);
      line += fmt::format(" {:>12}", a.is_number() && b.is_number()
                                         ? fmt::format("{:+.3f}", b.get<double>() - a.get<double>())
                                         : "-");
    }
    fmt::print("{}\n", line);
  };
  std::string head = fmt::format("  {:<28}", "");
  for (const auto& n : names) head += fmt::format(" {:>12}", n.size() > 12 ? n.substr(n.size() - 12) : n);
  if (two) head += fmt::format(" {:>12}", "difference");
  fmt::print("Survey (paper Table 5 layout)\n{}\n", head);
  row("visits", [](const auto& j) { return j["visits"]; });
  row("open-shutter fraction", [](const auto& j) { return j["open_shutter_fraction"]; });
  row("median airmass", [](const auto& j) { return j["median_airmass"]; });
  row("median FWHMeff (arcsec)", [](const auto& j) { return j["median_fwhm_eff"]; });
  for (char b : metrics::band_letters(runs[0])) {
    const std::string k(1, b);
    if (!survey_band(runs, k)) continue;
    row(k + " visits", [k](const auto& j) { return j["bands"][k]["visits"]; });
    row(k + " median throughput", [k](const auto& j) { return j["bands"][k]["median_throughput"]; });
    row(k + " co-added depth median", [k](const auto& j) { return j["bands"][k]["coadd_median"]; });
  }
  fmt::print("\nStrategy: pairs, the SRD's area and depth, deep drilling\n");
  // The pair window of the metrics is MAF's pair-fraction convention (REFERENCE.md section 10), not the
  // scheduler's W1-W2: the label says which.
  const nlohmann::json& w = runs[0]["pairs"]["window_min"];
  const std::string window = w.is_array() && w.size() == 2
                                 ? fmt::format("{:g}-{:g} min", w[0].get<double>(), w[1].get<double>())
                                 : "window";
  const nlohmann::json& sw = runs[0]["pairs"].value("scheduler_window_min", nlohmann::json());
  const std::string sched_window =
      sw.is_array() && sw.size() == 2 && sw[0].is_number() && sw[1].is_number()
          ? fmt::format("{:g}-{:g} min", sw[0].get<double>(), sw[1].get<double>())
          : "";
  row("same-night pairs " + window, [](const auto& j) { return j["pairs"]["window_pairs"]; });
  row("pairs in two bands (share)", [](const auto& j) { return j["pairs"]["two_band_share"]; });
  row(
      "pair gap median (min)", [](const auto& j) { return j["pairs"]["gap_median_min"]; }, "{:.1f}");
  row(
      "fOArea (deg2, >= 825 visits)", [](const auto& j) { return j["srd"]["fo_area_deg2"]; }, "{:.0f}");
  row(
      "fONv (median, best 18000 deg2)", [](const auto& j) { return j["srd"]["fo_nv"]; }, "{:.0f}");
  for (auto it = runs[0]["dd_visits"].begin(); it != runs[0]["dd_visits"].end(); ++it) {
    const std::string f = it.key();
    row("DD " + f + " visits", [f](const auto& j) {
      return j["dd_visits"].contains(f) ? j["dd_visits"][f]["total"] : nlohmann::json(nullptr);
    });
    row("DD " + f + " bands with visits", [f](const auto& j) {
      if (!j["dd_visits"].contains(f)) return nlohmann::json(nullptr);
      int bands = 0;
      for (char b : metrics::band_letters(j)) bands += j["dd_visits"][f].value(std::string(1, b), 0L) > 0;
      return nlohmann::json(bands);
    });
  }
  if (runs[0].contains("rolling")) {
    auto rolling = [](const char* k) {
      return [k](const nlohmann::json& j) {
        return j.contains("rolling") ? j["rolling"][k] : nlohmann::json(nullptr);
      };
    };
    row("rolling: high / uniform season", rolling("high_to_uniform"));
    row("rolling: low / uniform season", rolling("low_to_uniform"));
    row("rolling: strips' r depth spread", rolling("strip_r_coadd_spread"));
  }
  if (runs[0].contains("twilight_near_sun")) {
    auto tw = [](const char* k) {
      return [k](const nlohmann::json& j) {
        return j.contains("twilight_near_sun") ? j["twilight_near_sun"][k] : nlohmann::json(nullptr);
      };
    };
    row("twilight near-Sun visits", tw("visits"));
    row("twilight visits a year", tw("visits_per_year"), "{:.0f}");
    row("twilight elongation med (deg)", tw("solar_elongation_median_deg"), "{:.1f}");
    row("twilight elongation p90 (deg)", tw("solar_elongation_p90_deg"), "{:.1f}");
    row("twilight airmass median", tw("airmass_median"));
    row("twilight airmass p90", tw("airmass_p90"));
  }
  if (runs[0].contains("too")) {
    auto too = [](const char* k) {
      return [k](const nlohmann::json& j) {
        return j.contains("too") && j["too"]["events"].contains(k) ? j["too"]["events"][k]
                                                                   : nlohmann::json(nullptr);
      };
    };
    row("ToO follow-up visits",
        [](const auto& j) { return j.contains("too") ? j["too"]["visits"] : nullptr; });
    row("ToO share of observing time",
        [](const auto& j) { return j.contains("too") ? j["too"]["time_share"] : nullptr; });
    row("ToO events alerted", too("events"));
    row("ToO observable before expiry", too("observable"));
    row("ToO observable at alert", too("observable_at_alert"));
    row("ToO at alert, seen within 1 h", too("first_visit_within_1h_of_alert"));
    row("ToO events followed up", too("begun"));
    row("ToO sequences completed", too("completed"));
    row("ToO first visit delay med (h)", too("first_visit_delay_median_h"), "{:.2f}");
  }
  fmt::print("\nCo-added depth by region, median / variance (paper Table 6 layout)\n");
  // A region of the first survey the second's footprint lacks (another footprint) prints as "-".
  auto region = [](const nlohmann::json& j, const std::string& r, const std::string& k, const char* field) {
    if (!j["regions"].contains(r)) return nlohmann::json(nullptr);
    const nlohmann::json& x = j["regions"][r];
    if (k.empty()) return x.contains(field) ? x[field] : nlohmann::json(nullptr);
    return x.contains(k) && x[k].contains(field) ? x[k][field] : nlohmann::json(nullptr);
  };
  for (auto it = runs[0]["regions"].begin(); it != runs[0]["regions"].end(); ++it) {
    const std::string r = it.key();
    if (!region_has_cells(runs, r)) continue;
    for (char b : metrics::band_letters(runs[0])) {
      const std::string k(1, b);
      if (!survey_band(runs, k)) continue;
      row(r + " " + k + " median", [&, r, k](const auto& j) { return region(j, r, k, "coadd_median"); });
      row(
          r + " " + k + " variance", [&, r, k](const auto& j) { return region(j, r, k, "coadd_variance"); },
          "{:.4f}");
      row(
          r + " " + k + " visits/cell", [&, r, k](const auto& j) { return region(j, r, k, "visits_median"); },
          "{:.1f}");
    }
    row(r + " pair fraction " + window,
        [&, r](const auto& j) { return region(j, r, "", "pair_fraction_median"); });
    if (!sched_window.empty())
      row(r + " pair fraction " + sched_window + " (W1-W2)",
          [&, r](const auto& j) { return region(j, r, "", "pair_fraction_scheduler_window_median"); });
    row(
        r + " inter-night gap (d)",
        [&, r](const auto& j) { return region(j, r, "", "internight_gap_median_days"); }, "{:.1f}");
  }
}

// Table 5 and Table 6 beside the paper's published numbers (Modified Feature-Based, and OpSim V4 for
// context).
void print_paper(const nlohmann::json& cmp, const std::string& name) {
  fmt::print("\nBeside the paper ({}): {}\n", name, cmp["source"].get<std::string>());
  fmt::print("  {:<30} {:>9} {:>9} {:>9} {:>9}\n", "Table 5", "ours", "paper", "ours-pap", "OpSim V4");
  for (auto it = cmp["table5"].begin(); it != cmp["table5"].end(); ++it) {
    const nlohmann::json& v = it.value();
    fmt::print("  {:<30} {:>9} {:>9} {:>9} {:>9}\n", it.key(), cell(v["ours"]), cell(v["paper"]),
               v["difference"].is_number() ? fmt::format("{:+.3f}", v["difference"].get<double>()) : "-",
               cell(v["opsim_v4"]));
  }
  fmt::print("  {:<30} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}\n", "Table 6 co-added depth", "ours", "paper",
             "ours-pap", "var ours", "var pap", "OpSim V4");
  for (auto r = cmp["table6"].begin(); r != cmp["table6"].end(); ++r)
    for (auto b = r.value().begin(); b != r.value().end(); ++b) {
      const nlohmann::json& v = b.value();
      const bool short_of =
          !v["difference"].is_number() || v["difference"].get<double>() < -cmp["tolerance_mag"].get<double>();
      fmt::print("  {:<30} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}{}\n", r.key() + " " + b.key(),
                 cell(v["ours_median"], "{:.2f}"), cell(v["paper_median"], "{:.2f}"),
                 v["difference"].is_number() ? fmt::format("{:+.2f}", v["difference"].get<double>()) : "-",
                 cell(v["ours_variance"], "{:.3f}"), cell(v["paper_variance"], "{:.2f}"),
                 cell(v["opsim_v4_median"], "{:.2f}"), short_of ? "  short" : "");
    }
  fmt::print("  {} of {} region-band cells more than {:.2f} mag shallower than the paper\n",
             cmp["table6_short"].get<int>(), cmp["table6_cells"].get<int>(),
             cmp["tolerance_mag"].get<double>());
}

void run_metrics(const GlobalOptions& global, const MetricsArgs& a) {
  if (a.dbs.empty() || a.dbs.size() > 2) throw Error("give one database, or two to compare");
  const io::Config config = setup::load_config_for_database(global.config_path, a.dbs[0]);
  const metrics::MetricsParams p = io::metrics_params_from(config, a.nside);
  std::vector<nlohmann::json> runs;
  for (const auto& db : a.dbs) {
    const metrics::VisitTable t = io::read_visit_table(db, {a.skip_bad_rows, p.band_names});
    if (t.skipped_rows > 0)
      fmt::print(stderr, "fbsched: warning: {}: skipped {} bad rows (first: {})\n", db, t.skipped_rows,
                 t.first_skipped);
    runs.push_back(metrics::to_json(metrics::compute_metrics(t, p)));
    runs.back()["skipped_rows"] = t.skipped_rows;
  }
  if (a.paper)
    for (auto& r : runs) r["paper"] = metrics::paper_comparison(r);
  if (a.json) {
    if (runs.size() == 1) {
      fmt::print("{}\n", runs[0].dump(2));
    } else {
      nlohmann::json j;
      j["runs"] = {{{"database", a.dbs[0]}, {"metrics", runs[0]}},
                   {{"database", a.dbs[1]}, {"metrics", runs[1]}}};
      j["difference"] = metrics::difference(runs[0], runs[1]);
      fmt::print("{}\n", j.dump(2));
    }
    return;
  }
  if (runs.size() == 2) {
    // Surveys of different lengths differ for that reason alone (issue 28).
    const double na = runs[0].value("nights", 0.0), nb = runs[1].value("nights", 0.0);
    if (std::min(na, nb) < 0.8 * std::max(na, nb) && std::max(na, nb) - std::min(na, nb) >= 10.0)
      fmt::print(stderr,
                 "fbsched: warning: the two surveys span {:.0f} and {:.0f} nights: their figures differ for "
                 "that reason alone\n",
                 na, nb);
  }
  print_tables(runs, a.dbs);
  if (a.paper)
    for (std::size_t i = 0; i < runs.size(); ++i) {
      print_paper(runs[i]["paper"], a.dbs[i]);
      if (!runs[i].value("paper_comparable", true))
        fmt::print(
            "  Note: the paper's tables describe an LSST survey of its own footprint (WFD, GP, SCP, NES, DD; "
            "no\n"
            "  rolling); this survey's telescope or footprint is another, so the differences above are not\n"
            "  shortfalls of it.\n");
    }
}

}  // namespace

void add_metrics_command(CLI::App& app, const GlobalOptions& global) {
  auto args = std::make_shared<MetricsArgs>();
  CLI::App* cmd = app.add_subcommand("metrics", "Survey metrics of an OpSim database, or two compared");
  cmd->add_option("db", args->dbs, "One database, or two to compare")->required()->expected(1, 2);
  cmd->add_option("--nside", args->nside, "Evaluation HEALPix nside, a power of two up to 512 (default 64)");
  cmd->add_flag("--skip-bad-rows", args->skip_bad_rows,
                "Leave out visits with a bad value (NULL, text, out of range) and say how many");
  cmd->add_flag("--json", args->json, "JSON output with stable keys");
  cmd->add_flag("--paper", args->paper,
                "Tables 5 and 6 beside the paper's published numbers (JSON: under the key 'paper')");
  cmd->callback([&global, args] { run_metrics(global, *args); });
}

}  // namespace fbsched::app
