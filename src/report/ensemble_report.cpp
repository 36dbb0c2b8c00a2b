#include "fbsched/report/ensemble_report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "fbsched/metrics/figures.hpp"
#include "fbsched/metrics/paper.hpp"
#include "fbsched/report/html.hpp"
#include "fbsched/report/plot.hpp"
#include "fbsched/sky/bands.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::report {
namespace fs = std::filesystem;
namespace {

nlohmann::json read_json(const std::string& path, const char* what) {
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("{}: cannot read {} (is it the --out of fbsched ensemble?)", path, what));
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: not an ensemble {} ({})", path, what, e.what()));
  }
}

double num(const nlohmann::json& v) {
  return v.is_number() ? v.get<double>() : NAN;
}

// The paper's value for a figure name, when it has one (Tables 5 and 6, Modified Feature-Based).
double paper_value(const std::string& name) {
  const nlohmann::json& p = metrics::paper_results();
  const auto& t5 = p["table5"]["modified_feature_based"];
  if (name == "open_shutter_fraction" || name == "median_airmass") return num(t5[name]);
  // regions.R.b.coadd_median
  const std::string pre = "regions.", post = ".coadd_median";
  if (name.rfind(pre, 0) == 0 && name.size() > pre.size() + post.size() &&
      name.compare(name.size() - post.size(), post.size(), post) == 0) {
    const std::string mid = name.substr(pre.size(), name.size() - pre.size() - post.size());
    const auto dot = mid.find('.');
    if (dot == std::string::npos) return NAN;
    const std::string region = mid.substr(0, dot), band = mid.substr(dot + 1);
    const auto& t6 = p["table6"]["modified_feature_based"];
    if (t6.contains(region) && t6[region].contains(band)) return num(t6[region][band][0]);
  }
  return NAN;
}

std::string interval(const nlohmann::json& e, const char* f) {
  const auto& ci = e["ci95"];
  if (ci.is_null() || ci[0].is_null()) return "&ndash;";
  return fmt::format("[{}, {}]", fmt_num(ci[0], f), fmt_num(ci[1], f));
}

const char* format_for(const std::string& name) {
  return name.find("visits") != std::string::npos && name.find("coadd") == std::string::npos ? "{:.0f}"
                                                                                             : "{:.3f}";
}

}  // namespace

std::vector<std::string> write_ensemble_report(const std::string& dir, const std::string& out_dir) {
  const nlohmann::json s = read_json((fs::path(dir) / "summary.json").string(), "summary.json");
  if (!s.contains("figures") || !s.contains("seeds") || !s.contains("configurations"))
    throw Error(fmt::format("{}/summary.json is not an ensemble summary", dir));
  const bool two = s.contains("compare");
  std::vector<std::string> labels;
  for (auto it = s["configurations"].begin(); it != s["configurations"].end(); ++it)
    labels.push_back(it.key());
  // Each configuration's realisations, in the summary's seed order.
  std::map<std::string, std::vector<metrics::Realisation>> runs;
  for (const auto& label : labels)
    for (const auto& seed : s["seeds"]) {
      const std::string path =
          (fs::path(dir) / "realisations" / fmt::format("{}_seed{}.json", label, seed.get<std::uint64_t>()))
              .string();
      runs[label].push_back(metrics::Realisation::from_json(read_json(path, "realisation record")));
    }
  PageFiles page(out_dir);
  auto out = [&](const std::string& name) { return page.path(name); };
  auto figure = [&](const std::string& file, const std::string& caption) { page.figure(file, caption); };
  const auto& fa = s["figures"];
  const nlohmann::json fb = two ? s["figures_compare"] : nlohmann::json::object();

  // The table of headline figures.
  std::string table = "<table><tr><th>figure</th><th>A mean</th><th>A 95% interval</th><th>A std</th>";
  if (two)
    table +=
        "<th>B mean</th><th>B 95% interval</th><th>B - A</th><th>B - A 95% interval</th><th>p</th><th>q</th>";
  // The paper's values are for ten years (3,653 nights): beside an ensemble of another length they would
  // mislead, so they are shown only for ensembles of (about) ten years.
  const int nights = s.value("nights", 0);
  // ... and beside a survey of the paper's footprint only (paper_comparable; an older summary without the
  // figure: comparable).
  auto comparable = [&](const nlohmann::json& figures) {
    return !figures.contains("paper_comparable") || !figures["paper_comparable"]["mean"].is_number() ||
           figures["paper_comparable"]["mean"].get<double>() == 1.0;
  };
  const bool paper_footprint = comparable(fa) && (!two || comparable(fb));
  const bool paper_length = nights >= 3600 && nights <= 3700 && paper_footprint;
  auto paper_value_here = [&](const std::string& name) { return paper_length ? paper_value(name) : NAN; };
  table += paper_length ? "<th>paper (ten years)</th></tr>\n" : "</tr>\n";
  const std::vector<std::string> headline = metrics::headline_figures(fa);
  for (const auto& name : headline) {
    const char* f = format_for(name);
    const auto& e = fa[name];
    table += fmt::format("<tr><td style=\"text-align:left\">{}</td><td>{}</td><td>{}</td><td>{}</td>",
                         html_escape(name), fmt_num(e["mean"], f), interval(e, f), fmt_num(e["std"], f));
    if (two) {
      if (fb.contains(name) && s["compare"].contains(name)) {
        const auto& c = s["compare"][name];
        // Bold: significant after the false-discovery-rate correction; pale: only before it.
        const bool sig = c["significant"].get<bool>();
        const bool uncorrected = c.value("significant_uncorrected", false);
        const char* cls = sig ? " class=\"sig\"" : uncorrected ? " class=\"sigu\"" : "";
        table += fmt::format("<td>{}</td><td>{}</td><td{}>{}</td><td{}>{}</td><td>{}</td><td>{}</td>",
                             fmt_num(fb[name]["mean"], f), interval(fb[name], f), cls,
                             fmt_num(c["diff_mean"], "{:+.4f}"), cls, interval(c, "{:+.4f}"),
                             fmt_num(c.value("p_value", nlohmann::json()), "{:.3g}"),
                             fmt_num(c.value("q_value", nlohmann::json()), "{:.3g}"));
      } else {
        table += "<td></td><td></td><td></td><td></td><td></td><td></td>";
      }
    }
    const double pv = paper_value_here(name);
    table += paper_length ? fmt::format("<td>{}</td></tr>\n",
                                        std::isfinite(pv) ? fmt::format("{:.3f}", pv) : "&ndash;")
                          : std::string("</tr>\n");
  }
  table = "<div style=\"overflow-x:auto\">" + table + "</table></div>\n";
  if (!paper_footprint)
    table +=
        "<p>The paper's values describe an LSST survey of its own footprint (its five regions, no rolling); "
        "this ensemble's footprint is another, so they are not shown beside it.</p>\n";
  else if (!paper_length)
    table += fmt::format(
        "<p>The paper's values are for a ten-year survey (3,653 nights); this ensemble is {} nights long, so "
        "they are not shown beside it.</p>\n",
        nights);

  // Co-added depth per region and band with error bars, beside the paper.
  std::vector<std::string> cells, cell_names;
  for (const char* r : {"WFD", "NES", "SCP", "GP"})
    for (char b : sky::kBandNames) {
      const std::string name = fmt::format("regions.{}.{}.coadd_median", r, b);
      if (fa.contains(name) && fa[name]["n"].get<int>() > 0) {
        cells.push_back(fmt::format("{} {}", r, b));
        cell_names.push_back(name);
      }
    }
  if (!cells.empty()) {
    std::vector<ErrorSeries> series;
    for (const auto& label : labels) {
      const auto& fx = label == labels[0] ? fa : fb;
      ErrorSeries e{label, {}, {}, {}};
      for (const auto& name : cell_names) {
        const auto& x = fx.contains(name) ? fx[name] : nlohmann::json::object();
        e.mean.push_back(num(x.value("mean", nlohmann::json())));
        e.lo.push_back(x.contains("ci95") ? num(x["ci95"][0]) : NAN);
        e.hi.push_back(x.contains("ci95") ? num(x["ci95"][1]) : NAN);
      }
      series.push_back(e);
    }
    Series paper{"paper, ten years", {}};
    for (const auto& name : cell_names) paper.values.push_back(paper_value_here(name));
    errorbar_plot(out("depth_intervals.png"),
                  "co-added depth median per region and band, mean and 95% interval", "mag", cells, series,
                  paper_length ? &paper : nullptr, std::max(700, 45 * static_cast<int>(cells.size())));
    figure(
        "depth_intervals.png",
        fmt::format("Median co-added 5-sigma depth per region and band: the mean over {} realisations (dots) "
                    "and its 95 percent interval (bars){}{}.",
                    s["realisations"].get<int>(), two ? ", configuration A then B" : "",
                    paper_length ? "; open diamonds are the paper's ten-year Table 6"
                    : paper_footprint
                        ? "; the paper's ten-year values are not drawn beside an ensemble of another "
                          "length"
                        : "; the paper's values, of another footprint, are not drawn"));
    if (two) {
      ErrorSeries d{"B - A", {}, {}, {}};
      for (const auto& name : cell_names) {
        const auto& c = s["compare"].contains(name) ? s["compare"][name] : nlohmann::json::object();
        d.mean.push_back(num(c.value("diff_mean", nlohmann::json())));
        d.lo.push_back(c.contains("ci95") ? num(c["ci95"][0]) : NAN);
        d.hi.push_back(c.contains("ci95") ? num(c["ci95"][1]) : NAN);
      }
      errorbar_plot(out("depth_differences.png"), "co-added depth, B - A paired by seed, with 95% interval",
                    "mag", cells, {d}, nullptr, std::max(700, 45 * static_cast<int>(cells.size())));
      figure(
          "depth_differences.png",
          "The paired difference B - A of the median co-added depth per region and band, with its 95 percent "
          "interval; a bar that does not cross 0 is a difference the weather does not explain.");
    }
  }
  // Each headline figure's distribution over the realisations.
  for (const std::string name :
       {"open_shutter_fraction", "median_airmass", "regions.WFD.pair_fraction_median", "visits",
        "regions.WFD.r.coadd_median", "regions.WFD.internight_gap_median_days"}) {
    if (!fa.contains(name)) continue;
    std::vector<Series> rows;
    for (const auto& label : labels) {
      Series r{label, {}};
      for (const auto& x : runs[label]) {
        auto it = x.figures.find(name);
        r.values.push_back(it == x.figures.end() ? NAN : it->second);
      }
      rows.push_back(r);
    }
    std::string file = "dist_" + name + ".png";
    for (char& c : file)
      if (c == '.' && &c != &file[file.size() - 4]) c = '_';
    const double pv = paper_value_here(name);
    strip_plot(out(file), name + " over the realisations", name, rows, pv, std::isfinite(pv) ? "paper" : "");
    figure(file, fmt::format("{}: one dot per realisation (weather seed), the bar at the mean{}.", name,
                             std::isfinite(pv) ? "; the dashed line is the paper's ten-year value" : ""));
  }

  std::string configs;
  for (const auto& label : labels)
    configs += fmt::format("<li>{}: <code>{}</code> (hash {})</li>", label,
                           html_escape(s["configurations"][label]["config"].get<std::string>()),
                           html_escape(s["configurations"][label]["hash"].get<std::string>()));
  const std::string body = fmt::format(
      R"(<h1>Ensemble report</h1>
<p>{} realisations (weather seeds {}) of {} nights from MJD {:.1f}; {} 95 percent intervals for the mean over
realisations{}. Ensemble directory: <code>{}</code>.</p>
<ul>{}</ul>
<h2>Headline figures</h2>
{}
{}
<h2>Figures</h2>
{}
)",
      s["realisations"].get<int>(), html_escape(s["seeds"].dump()), s.value("nights", 0),
      s.value("start_mjd", 0.0), s["method"].get<std::string>() == "student_t" ? "Student t" : "bootstrap",
      two ? "; B - A is paired by seed; p is the paired t test's, q the Benjamini-Hochberg "
            "false-discovery-rate "
            "q-value over every figure compared; a difference in bold is significant after that correction, "
            "a pale "
            "one only before it (its interval excludes 0)"
          : "",
      html_escape(dir), configs, table,
      "<p>The standard deviation across seeds is the weather's noise: a difference between two single runs "
      "smaller than about twice it means nothing.</p>",
      page.figures());
  return page.write_index(page_html({"fbsched ensemble report", 1100, true}, body));
}

}  // namespace fbsched::report
