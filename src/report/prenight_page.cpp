// Tonight's forecast page (prenight_page.hpp): for an operator in the afternoon, what the scheduler expects
// to do tonight under the weather realisations, hour by hour and band by band, and which follow-ups wait.
#include "fbsched/report/prenight_page.hpp"

#include <fmt/format.h>

#include <cmath>

#include "fbsched/metrics/metrics_json.hpp"
#include "fbsched/report/html.hpp"
#include "fbsched/sky/bands.hpp"
#include "fbsched/util/files.hpp"

namespace fbsched::report {

std::vector<std::string> write_prenight_page(const std::string& out_dir, const nlohmann::json& f) {
  PageFiles page(out_dir);
  util::write_file_atomically(page.path("prenight.json"), f.dump(1) + "\n");
  const int n = f["realisations"].get<int>();
  std::string body = fmt::format("<h1>Tonight's forecast: night {}</h1>\n", f["night"].get<int>());
  body += fmt::format(
      "<p>From {} to {} UTC (the Sun at -12 deg). {} weather realisations of tonight from the survey's "
      "state: "
      "median {} visits (10-90 percent: {} to {}), median {} filter changes.</p>\n",
      html_escape(f["start_utc"].get<std::string>()), html_escape(f["end_utc"].get<std::string>()), n,
      fmt_num(f["visits"]["median"], "{:.0f}"), fmt_num(f["visits"]["p10"], "{:.0f}"),
      fmt_num(f["visits"]["p90"], "{:.0f}"), fmt_num(f["filter_changes_median"], "{:.0f}"));
  // The timeline: one row per band, one column per UTC hour; each cell the expected visits, shaded by the
  // probability that the band is observed in that hour.
  body +=
      "<h2>Timeline (UTC hour by band)</h2>\n<p>Each cell: the expected number of visits in that hour and "
      "band (mean over the realisations); the shading is the probability that any is taken.</p>\n";
  body += "<table><tr><th>band</th>";
  for (const auto& h : f["hours"]) body += "<th>" + html_escape(h["start_utc"].get<std::string>()) + "</th>";
  body += "</tr>\n";
  for (char b : metrics::band_letters(f)) {
    const std::string k(1, b);
    body += "<tr><th>" + k + "</th>";
    for (const auto& h : f["hours"]) {
      const double p = h["probability"][k].get<double>(), e = h["expected_visits"][k].get<double>();
      const int shade = static_cast<int>(std::lround(255.0 - 150.0 * p));
      body += fmt::format("<td style=\"background:rgb({0},{0},255)\" title=\"probability {1:.2f}\">{2}</td>",
                          shade, p, e >= 0.05 ? fmt::format("{:.1f}", e) : std::string());
    }
    body += "</tr>\n";
  }
  body += "</table>\n";
  body += "<h2>Expected visits by region and band</h2>\n<table><tr><th>region</th>";
  for (char b : metrics::band_letters(f)) body += fmt::format("<th>{}</th>", b);
  body += "<th>total</th></tr>\n";
  for (auto it = f["regions_expected_visits"].begin(); it != f["regions_expected_visits"].end(); ++it) {
    if (it.key() == "none" && it.value()["total"].get<double>() == 0.0) continue;  // outside every region
    body += "<tr><td style=\"text-align:left\">" + html_escape(it.key()) + "</td>";
    for (char b : metrics::band_letters(f))
      body += "<td>" + fmt_num(it.value()[std::string(1, b)], "{:.1f}") + "</td>";
    body += "<td>" + fmt_num(it.value()["total"], "{:.1f}") + "</td></tr>\n";
  }
  body += "</table>\n";
  body += "<h2>Follow-ups pending</h2>\n";
  if (f["pending_follow_ups"].empty()) {
    body += "<p>No target of opportunity has visits owed tonight.</p>\n";
  } else {
    body +=
        "<table><tr><th>event</th><th>kind</th><th>sequence</th><th>alert (UTC)</th><th>visits so far</th>"
        "<th>of</th><th>expected tonight</th><th>outlook</th></tr>\n";
    for (const auto& p : f["pending_follow_ups"])
      body += fmt::format(
          "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td "
          "style=\"text-align:left\">{}</td></tr>\n",
          html_escape(p["id"]), html_escape(p["kind"]), html_escape(p["sequence"]),
          html_escape(p["alert_utc"]), fmt_num(p["visits_so_far"]), fmt_num(p["visits_planned"]),
          fmt_num(p["expected_tonight"], "{:.1f}"), html_escape(p["outlook"]));
    body += "</table>\n";
  }
  body +=
      "<h2>Realisations</h2>\n<table><tr><th>weather seed</th><th>visits</th><th>filter changes</th>"
      "<th>dome open (h)</th><th>night</th></tr>\n";
  for (const auto& r : f["runs"])
    body += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                        fmt_num(r["seed"]), fmt_num(r["visits"]), fmt_num(r["filter_changes"]),
                        fmt_num(r["open_h"], "{:.1f}"), html_escape(r["status"]));
  body += "</table>\n";
  return page.write_index(page_html({"fbsched prenight", 1100, false}, body));
}

}  // namespace fbsched::report
