// Target-of-opportunity events (issue 26): `fbsched too-events` draws them at rubin's rates, reproducibly,
// in a file too.events reads; the solar-system ones where rubin puts them (by solar elongation); each event's
// outlook says when it could first be observed or why it never could; and a probability map's credible
// region is tiled with the fewest pointings on hand-made maps where the minimum is known.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_run.hpp"
#include "common/db_rows.hpp"
#include "fbsched/astro/ephemeris.hpp"
#include "fbsched/astro/frame.hpp"
#include "fbsched/io/config.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/io/too_events.hpp"
#include "fbsched/scheduler/scheduler.hpp"
#include "fbsched/sky/grid.hpp"

namespace fbsched {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

TEST(TooEvents, DrawnAtRubinsRatesReproduciblyAndReadable) {
  const std::string dir = test::scratch("too_events");
  std::filesystem::create_directories(dir);
  const std::string a = dir + "/a.json", b = dir + "/b.json", c = dir + "/c.json";
  ASSERT_EQ(test::run("too-events --seed 3 --years 10 --quiet --out " + a).status, 0);
  ASSERT_EQ(test::run("too-events --seed 3 --years 10 --quiet --out " + b).status, 0);
  ASSERT_EQ(test::run("too-events --seed 4 --years 10 --quiet --out " + c).status, 0);
  EXPECT_EQ(slurp(a), slurp(b));  // the same seed, the same events
  EXPECT_NE(slurp(a), slurp(c));
  const nlohmann::json ev = read_json(a);
  std::map<std::string, int> n;
  const double start = 60980.5;  // the default survey start
  int south = 0, uniform = 0;
  const astro::Site site = io::site_from(io::Config());
  for (const auto& e : ev) {
    ++n[e["kind"].get<std::string>()];
    const double mjd = e["mjd"];
    EXPECT_GE(mjd, start);
    EXPECT_LT(mjd, start + 3652.5);
    const std::string kind = e["kind"];
    if (kind.rfind("GW", 0) == 0 || kind.rfind("BBH", 0) == 0 || kind.rfind("lensed", 0) == 0) {
      EXPECT_GE(mjd, 61557.0) << "inside O5";
      EXPECT_LE(mjd, 62502.0) << "inside O5";
    }
    if (kind.rfind("SSO", 0) != 0) {
      ++uniform;
      south += e["dec_deg"].get<double>() < 0.0;
    } else {
      // rubin's placement: by solar elongation at the alert (43.3 +- 2.05 deg near the Sun in twilight,
      // 90 to 160 deg at night), with a pixel's width of slack.
      const astro::Body sun = astro::sun_position(astro::make_frame(site, mjd));
      const double elong =
          astro::rad2deg(astro::separation(astro::unit_vector(astro::deg2rad(e["ra_deg"].get<double>()),
                                                              astro::deg2rad(e["dec_deg"].get<double>())),
                                           sun.icrs_unit));
      if (kind == "SSO_twilight") {
        EXPECT_GT(elong, 43.3 - 5 * 2.05 - 1.0) << e.dump();
        EXPECT_LT(elong, 43.3 + 5 * 2.05 + 1.0) << e.dump();
      } else {
        EXPECT_GT(elong, 89.0) << e.dump();
        EXPECT_LT(elong, 161.0) << e.dump();
      }
      EXPECT_DOUBLE_EQ(e["radius_deg"].get<double>(), 2.0);
    }
  }
  // 3 x rubin's counts over O5 (wholly inside ten years from 2025-11), 160 neutrino and 900 solar-system
  // alerts per ten years, three quarters of them in twilight.
  const std::map<std::string, int> expected = {
      {"GW_case_A", 27},        {"GW_case_B", 45},        {"GW_case_C", 72},  {"GW_case_D", 18},
      {"GW_case_E", 36},        {"BBH_case_A", 27},       {"BBH_case_B", 18}, {"BBH_case_C", 18},
      {"lensed_BNS_case_A", 3}, {"lensed_BNS_case_B", 3}, {"neutrino", 160},  {"SSO_twilight", 675},
      {"SSO_night", 225}};
  EXPECT_EQ(n, expected);
  // Uniform on the sphere: half of them south of the equator (binomial, 4 sigma over ~430 events).
  EXPECT_NEAR(static_cast<double>(south) / uniform, 0.5, 4.0 * 0.5 / std::sqrt(uniform));
  // The radius is rubin's: a flat disc of the case's area.
  for (const auto& e : ev) {
    if (e["kind"] == "GW_case_E") {
      EXPECT_NEAR(e["radius_deg"].get<double>(), std::sqrt(500.0 / M_PI), 1e-9);
    }
  }
  // The file is what too.events reads.
  const std::string cfg = test::write_temp("too_events/c.yaml", "too: {events: " + a + "}\n");
  EXPECT_EQ(test::run("--config " + cfg + " config").status, 0);
  // A year inside O5 from --start; unknown kinds are refused in one line, and nothing is written.
  ASSERT_EQ(
      test::run("too-events --seed 3 --start 2028-01-01 --years 1 --kinds gw --quiet --out " + c).status, 0);
  for (const auto& e : read_json(c)) EXPECT_NE(e["kind"].get<std::string>().rfind("SSO", 0), 0u);
  const auto r = test::run("too-events --kinds gw,comets --out " + dir + "/d.json");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("unknown kind 'comets'"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/d.json"));
}

// Night 1 of the default survey starts at about MJD 60982.00.
TEST(TooEvents, EachEventsOutlookSaysWhenOrWhyNot) {
  const std::string dir = test::scratch("too_outlook");
  std::filesystem::create_directories(dir);
  const std::string events = test::write_temp(
      "too_outlook/e.json",
      "[{\"id\": \"UP\", \"mjd\": 60982.04, \"ra_deg\": 320.0, \"dec_deg\": -25.0, \"radius_deg\": 1.0, "
      "\"sequence\": \"solar_system\"},\n"
      " {\"id\": \"NORTH\", \"mjd\": 60981.0, \"ra_deg\": 100.0, \"dec_deg\": 80.0, \"radius_deg\": 1.0, "
      "\"sequence\": \"solar_system\"},\n"
      " {\"id\": \"DAY\", \"mjd\": 60981.5, \"ra_deg\": 320.0, \"dec_deg\": -25.0, \"radius_deg\": 0.0, "
      "\"expiry_days\": 0.1, \"sequence\": \"neutrino\"}]\n");
  const std::string cfg = test::write_temp("too_outlook/c.yaml", "too: {events: " + events + "}\n");
  const std::string db = dir + "/s.db";
  ASSERT_EQ(test::run("--config " + cfg + " simulate --nights 3 --quiet --out " + db).status, 0);
  const auto out = test::rows(db, "SELECT id, tiles, outlook FROM too_events ORDER BY id");
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].rfind("DAY|1|never observable: no night time", 0), 0u) << out[0];
  EXPECT_EQ(out[1].rfind("NORTH|1|never observable: it never rises above airmass 2.92", 0), 0u) << out[1];
  EXPECT_EQ(out[2].rfind("UP|1|observable at alert", 0), 0u) << out[2];
  // The metrics count them: three alerted, one observable (at alert) and followed up within the hour.
  const auto m = test::run("metrics --json " + db);
  ASSERT_EQ(m.status, 0) << m.out;
  const auto too = nlohmann::json::parse(m.out)["too"]["events"];
  EXPECT_EQ(too["events"], 3);
  EXPECT_EQ(too["observable"], 1);
  EXPECT_EQ(too["observable_at_alert"], 1);
  EXPECT_EQ(too["first_visit_within_1h_of_alert"], 1);
  EXPECT_EQ(too["completed"], 1);
  // The report shows them among the interruptions.
  ASSERT_EQ(test::run("report " + db + " --out " + dir + "/report").status, 0);
  std::ifstream page(dir + "/report/index.html");
  const std::string html((std::istreambuf_iterator<char>(page)), {});
  EXPECT_NE(html.find("<h3>Targets of opportunity</h3>"), std::string::npos);
  EXPECT_NE(html.find("<td style=\"text-align:left\">all</td><td>3</td><td>1</td><td>1</td><td>1</td>"),
            std::string::npos);
}

// A CSV probability map at nside with the given pixels' probabilities (the rest 0).
std::string write_map(const std::string& name, int nside, const std::map<int, double>& prob) {
  std::string text = "hpid,prob\n";
  for (int p = 0; p < 12 * nside * nside; ++p) {
    auto it = prob.find(p);
    text += std::to_string(p) + "," + (it == prob.end() ? "0" : fmt::format("{:.17g}", it->second)) + "\n";
  }
  return test::write_temp(name, text);
}

TEST(TooMap, TheCredibleRegionIsTiledWithTheFewestPointings) {
  std::filesystem::create_directories(test::scratch("too_map"));
  // Two blobs far apart: each the cells within 1.7 deg of a centre cell (one field of view, 1.75 deg, covers
  // a blob from its centre, and no pointing covers both), with 50 and 46 percent; 4 percent spread thinly
  // elsewhere, outside the 95.5 percent region (which takes every blob pixel: without the last one it holds
  // 91 percent). The fewest pointings are the two centres, and the greedy cover finds exactly them.
  const sky::SkyGrid grid = sky::SkyGrid::healpix(64);
  const int c1 = grid.cell_at(astro::deg2rad(200.0), astro::deg2rad(-30.0));
  const int c2 = grid.cell_at(astro::deg2rad(230.0), astro::deg2rad(-30.0));
  std::map<int, double> prob;
  std::vector<int> blob1, blob2;
  grid.query_disc(grid.ra_rad(c1), grid.dec_rad(c1), astro::deg2rad(1.7), blob1);
  grid.query_disc(grid.ra_rad(c2), grid.dec_rad(c2), astro::deg2rad(1.7), blob2);
  ASSERT_GT(blob1.size(), 5u);
  for (int c : blob1) prob[c] = 0.50 / static_cast<double>(blob1.size());
  for (int c : blob2) prob[c] = 0.46 / static_cast<double>(blob2.size());
  for (int k = 0; k < 100; ++k) prob[40000 + k] = 0.0004;
  const std::string path = write_map("too_map/two.csv", 64, prob);
  const io::CredibleRegion r = io::read_credible_region(path, 0.955);
  EXPECT_EQ(r.pixels.size(), blob1.size() + blob2.size());
  EXPECT_NEAR(r.area_deg2, static_cast<double>(r.pixels.size()) * 41252.96 / 49152.0, 1e-3);
  scheduler::TooEvent e;
  e.map_nside = r.nside;
  e.map_pixels = r.pixels;
  std::vector<int> tiles = scheduler::too_tiles_for(grid, e, 1.75);
  std::sort(tiles.begin(), tiles.end());
  EXPECT_EQ(tiles, (std::vector<int>{std::min(c1, c2), std::max(c1, c2)}));
  // A coarser map (nside 16, 3.7 deg pixels) on a coarser grid (nside 32): every grid cell of every
  // credible pixel is inside a tile's field.
  const sky::SkyGrid g32 = sky::SkyGrid::healpix(32);
  const T_Healpix_Base<int> map16(16, RING, SET_NSIDE);
  const int p1 = map16.ang2pix(pointing(M_PI / 2 + astro::deg2rad(30.0), astro::deg2rad(200.0)));
  e.map_nside = 16;
  e.map_pixels = io::read_credible_region(write_map("too_map/one.csv", 16, {{p1, 1.0}}), 0.9).pixels;
  ASSERT_EQ(e.map_pixels.size(), 1u);
  const std::vector<int> t16 = scheduler::too_tiles_for(g32, e, 1.75);
  for (int c = 0; c < g32.size(); ++c) {
    if (map16.ang2pix(pointing(M_PI / 2 - g32.dec_rad(c), g32.ra_rad(c))) != p1) continue;
    bool covered = false;
    for (int t : t16)
      covered |= astro::separation(g32.ra_rad(t), g32.dec_rad(t), g32.ra_rad(c), g32.dec_rad(c)) <=
                 astro::deg2rad(1.75) + 1e-9;
    EXPECT_TRUE(covered) << c;
  }
  // A map through too.events: its region's pixels are kept with the event, and bad maps are named.
  const std::string events =
      test::write_temp("too_map/e.json", "[{\"id\": \"M1\", \"mjd\": 60982.04, \"map\": \"" + path +
                                             "\", \"sequence\": \"solar_system\"}]");
  const std::string cfg = test::write_temp("too_map/c.yaml", "too: {events: " + events + "}\n");
  EXPECT_EQ(test::run("--config " + cfg + " config").status, 0);
  const std::string bad = test::write_temp("too_map/bad.csv", "hpid,probability\n0,1\n");
  const std::string bad_events =
      test::write_temp("too_map/bad.json", "[{\"id\": \"M2\", \"mjd\": 60982.04, \"map\": \"" + bad +
                                               "\", \"sequence\": \"solar_system\"}]");
  const std::string bad_cfg = test::write_temp("too_map/bad.yaml", "too: {events: " + bad_events + "}\n");
  const auto res = test::run("--config " + bad_cfg + " config");
  EXPECT_NE(res.status, 0);
  EXPECT_NE(res.out.find("event M2: "), std::string::npos) << res.out;
  EXPECT_EQ(std::count(res.out.begin(), res.out.end(), '\n'), 1) << res.out;
}

}  // namespace
}  // namespace fbsched
