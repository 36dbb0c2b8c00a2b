#include "fbsched/report/compare_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "fbsched/io/visit_table_reader.hpp"
#include "fbsched/metrics/metrics_json.hpp"
#include "fbsched/report/flags.hpp"
#include "fbsched/report/html.hpp"
#include "fbsched/report/plot.hpp"
#include "fbsched/sky/grid.hpp"
#include "fbsched/util/error.hpp"
#include "fbsched/util/files.hpp"

namespace fbsched::report {
namespace fs = std::filesystem;
namespace {

// One table row: label, A, B, B - A (shaded when they differ).
std::string row(const std::string& label, const nlohmann::json& a, const nlohmann::json& b, const char* f) {
  std::string d = "&ndash;";
  bool differs = false;
  if (a.is_number() && b.is_number()) {
    const double x = b.get<double>() - a.get<double>();
    differs = x != 0.0;
    d = fmt::format(fmt::runtime(std::string("{:+") + (f + 2)), x);
  }
  return fmt::format("<tr><td style=\"text-align:left\">{}</td><td>{}</td><td>{}</td><td{}>{}</td></tr>\n",
                     html_escape(label), fmt_num(a, f), fmt_num(b, f), differs ? " class=\"diff\"" : "", d);
}

std::string flags_html(const std::vector<std::string>& flags, const std::string& who) {
  if (flags.empty()) return fmt::format("<p class=\"ok\">{}: nothing looks wrong.</p>\n", who);
  std::string s = fmt::format("<div class=\"flags\"><b>{}, look at:</b><ul>", who);
  for (const auto& f : flags) s += "<li>" + html_escape(f) + "</li>";
  return s + "</ul></div>\n";
}

// Two surveys of different lengths (a ten-year survey against a 30-night one): their totals and depths
// differ for that reason alone, and the page says so before any table.
std::string span_warning_html(std::size_t nights_a, std::size_t nights_b) {
  const double lo = static_cast<double>(std::min(nights_a, nights_b)),
               hi = static_cast<double>(std::max(nights_a, nights_b));
  // (A night or two apart is a last cloudy night, not another survey length.)
  if (lo >= 0.8 * hi || hi - lo < 10.0) return "";
  return fmt::format(
      "<div class=\"flags\"><b>Different lengths:</b> A spans {} nights and B {}; visits, depths and "
      "coverage differ for that reason alone. Compare surveys of the same length.</div>\n",
      nights_a, nights_b);
}

}  // namespace

std::vector<std::string> write_compare_report(const std::string& a_db, const std::string& b_db,
                                              const std::string& out_dir,
                                              const metrics::MetricsParams& params,
                                              const io::ReadOptions& read_options) {
  io::ReadOptions read = read_options;
  read.band_names = params.band_names;
  const metrics::VisitTable ta = io::read_visit_table(a_db, read), tb = io::read_visit_table(b_db, read);
  const metrics::SurveyMetrics ma = metrics::compute_metrics(ta, params),
                               mb = metrics::compute_metrics(tb, params);
  const nlohmann::json ja = metrics::to_json(ma), jb = metrics::to_json(mb);
  PageFiles page(out_dir);
  auto out = [&](const std::string& name) { return page.path(name); };
  util::write_file_atomically(out("compare.json"),
                              nlohmann::json{{"a", {{"database", a_db}, {"metrics", ja}}},
                                             {"b", {{"database", b_db}, {"metrics", jb}}},
                                             {"difference", metrics::difference(ja, jb)}}
                                      .dump(1) +
                                  "\n");

  // Tables.
  const char* head = "<table><tr><th></th><th>A</th><th>B</th><th>B - A</th></tr>\n";
  std::string t5 = head;
  t5 += row("visits", ja["visits"], jb["visits"], "{:.0f}");
  t5 += row("open-shutter fraction", ja["open_shutter_fraction"], jb["open_shutter_fraction"], "{:.4f}");
  t5 += row("median airmass", ja["median_airmass"], jb["median_airmass"], "{:.4f}");
  t5 += row("median FWHMeff (arcsec)", ja["median_fwhm_eff"], jb["median_fwhm_eff"], "{:.4f}");
  for (char b : ma.band_names.list("")) {
    const std::string k(1, b);
    t5 += row(k + " visits", ja["bands"][k]["visits"], jb["bands"][k]["visits"], "{:.0f}");
    t5 += row(k + " co-added depth median (mag)", ja["bands"][k]["coadd_median"],
              jb["bands"][k]["coadd_median"], "{:.3f}");
  }
  t5 += "</table>\n";
  std::string t6 = head;
  for (const auto& r : ma.region_names) {
    if (!jb["regions"].contains(r)) continue;
    for (char b : ma.band_names.list("")) {
      const std::string k(1, b);
      t6 += row(r + " " + k + " co-added depth median (mag)", ja["regions"][r][k]["coadd_median"],
                jb["regions"][r][k]["coadd_median"], "{:.3f}");
    }
    t6 += row(r + " pair fraction", ja["regions"][r]["pair_fraction_median"],
              jb["regions"][r]["pair_fraction_median"], "{:.3f}");
    t6 += row(r + " inter-night gap (days)", ja["regions"][r]["internight_gap_median_days"],
              jb["regions"][r]["internight_gap_median_days"], "{:.2f}");
  }
  t6 += "</table>\n";

  // Difference maps on one symmetric scale for every band (the 98th percentile of |B - A| over all bands).
  auto figure = [&](const std::string& file, const std::string& caption) { page.figure(file, caption); };
  const sky::SkyGrid grid = sky::SkyGrid::healpix(ma.nside);
  std::vector<double> all;
  for (int b = 0; b < sky::kNumBands; ++b)
    for (int c = 0; c < grid.size(); ++c) {
      const double d = static_cast<double>(mb.coadd_map[b][c]) - ma.coadd_map[b][c];
      if (std::isfinite(d)) all.push_back(std::fabs(d));
    }
  double scale = 0.1;
  if (!all.empty()) {
    std::sort(all.begin(), all.end());
    scale = std::max(1e-3, all[all.size() * 98 / 100]);
  }
  auto region_at = [&](double lon, double lat) {
    return static_cast<int>(ma.region_of_cell[grid.cell_at(lon, lat)]);
  };
  page.raw("<h2>Co-added depth, B - A</h2>\n");
  for (int b = 0; b < sky::kNumBands; ++b) {
    if (!ma.band_names.present(b)) continue;
    const std::string name = fmt::format("coadd_diff_{}.png", ma.band_names[b]);
    mollweide_map(
        out(name), fmt::format("co-added depth B - A, {}", ma.band_names[b]), "mag",
        [&](double lon, double lat) {
          const int c = grid.cell_at(lon, lat);
          return static_cast<double>(mb.coadd_map[b][c]) - static_cast<double>(ma.coadd_map[b][c]);
        },
        region_at, -scale, scale, 900, diverging);
    figure(name, fmt::format(
                     "Co-added depth of B minus A in {} per cell, on the same scale (+-{:.2f} mag) for every "
                     "band: orange where B is deeper, blue where A is; grey where either has no visit.",
                     ma.band_names[b], scale));
  }
  page.raw("<h2>Where the visits were made</h2>\n<div class=\"row\">");
  for (const auto& [tag, m] : {std::pair<const char*, const metrics::SurveyMetrics*>{"A", &ma}, {"B", &mb}}) {
    const std::string name = fmt::format("altaz_all_{}.png", tag);
    polar_density(out(name), fmt::format("{}: visits by altitude and azimuth", tag), m->altaz[sky::kNumBands],
                  metrics::SurveyMetrics::kAltBins, metrics::SurveyMetrics::kAzBins, "visits / deg\u00b2");
    page.raw(fmt::format("<img src=\"{}\" alt=\"alt/az density of {}\" style=\"max-width:49%\">", name, tag));
  }
  page.raw(
      "</div><p class=\"caption\">Alt/az density of all visits of A (left) and B (right), visits per square "
      "degree, zenith at the centre, north up, east to the left (the sky seen looking up).</p>\n");

  const std::string body = fmt::format(
      R"(<h1>Two surveys side by side</h1>
<p>A: <code>{}</code> ({} visits over {} nights). B: <code>{}</code> ({} visits over {} nights). Differences are B - A;
shaded cells differ. One survey weather realisation each: for how large a difference must be to mean anything, run
<code>fbsched ensemble --compare</code>.</p>
{}{}{}
<h2>Survey (paper Table 5 layout)</h2>
{}
<h2>Co-added depth, pairs and gaps per region (paper Table 6 layout)</h2>
{}
{}
)",
      html_escape(a_db), ma.visits, ma.visits_per_night.size(), html_escape(b_db), mb.visits,
      mb.visits_per_night.size(), span_warning_html(ma.visits_per_night.size(), mb.visits_per_night.size()),
      flags_html(survey_flags(ja, static_cast<int>(ma.visits_per_night.size()), ta.skipped_rows), "A"),
      flags_html(survey_flags(jb, static_cast<int>(mb.visits_per_night.size()), tb.skipped_rows), "B"), t5,
      t6, page.figures());
  return page.write_index(page_html({"fbsched survey comparison"}, body));
}

}  // namespace fbsched::report
