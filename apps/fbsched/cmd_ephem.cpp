#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

#include "commands.hpp"
#include "fbsched/astro/almanac.hpp"
#include "fbsched/astro/ephemeris.hpp"
#include "fbsched/astro/time.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/setup/validate.hpp"

namespace fbsched::app {
namespace {

double deg(double rad) {
  return astro::rad2deg(rad);
}

std::string when(double mjd) {
  if (std::isnan(mjd)) return "-";
  return fmt::format("{}  (MJD {:.5f})", astro::format_iso(mjd), mjd);
}

void run_ephem(const GlobalOptions& global, const std::optional<std::string>& time_text, bool json) {
  const io::Config config = setup::load_validated_config(global.config_path);
  const astro::Site site = io::site_from(config);
  const astro::AlmanacOptions opts = io::almanac_options_from(config);
  const double mjd = time_text ? astro::parse_time_mjd(*time_text) : io::survey_start_from(config);
  const astro::Frame frame = astro::make_frame(site, mjd, opts.dut1_s);
  const astro::SunMoon sm = astro::sun_moon(frame);
  const astro::Almanac almanac(site, opts);
  const astro::NightTimes n = almanac.night_containing(mjd);
  const astro::NightClock clock(almanac, io::survey_start_from(config));

  if (json) {
    auto body = [](const astro::Body& b) {
      return nlohmann::json{{"ra_deg", deg(b.ra_rad)},
                            {"dec_deg", deg(b.dec_rad)},
                            {"alt_deg", deg(b.alt_rad)},
                            {"az_deg", deg(b.az_rad)},
                            {"distance_au", b.distance_au}};
    };
    nlohmann::json j;
    j["mjd"] = mjd;
    j["iso"] = astro::format_iso(mjd, 3);
    j["site"] = site.name;
    j["lst_deg"] = deg(frame.last_rad);
    j["sun"] = body(sm.sun);
    j["moon"] = body(sm.moon);
    j["moon"]["illumination"] = sm.illumination;
    j["moon"]["phase_angle_deg"] = deg(sm.phase_angle_rad);
    j["moon"]["elongation_deg"] = deg(sm.elongation_rad);
    j["night"] = {{"index", clock.night_index(mjd)},
                  {"noon_start_mjd", n.noon_start_mjd},
                  {"noon_end_mjd", n.noon_end_mjd},
                  {"sunset_mjd", n.sunset_mjd},
                  {"sunrise_mjd", n.sunrise_mjd},
                  {"evening_twilight12_mjd", n.evening_night_mjd},
                  {"morning_twilight12_mjd", n.morning_night_mjd},
                  {"evening_twilight18_mjd", n.evening_twilight18_mjd},
                  {"morning_twilight18_mjd", n.morning_twilight18_mjd},
                  {"moonrise_mjd", n.moonrise_mjd},
                  {"moonset_mjd", n.moonset_mjd}};
    fmt::print("{}\n", j.dump(2));
    return;
  }
  fmt::print("Site {}  lat {:.6f}  lon {:.6f}  height {:.0f} m\n", site.name, site.latitude_deg,
             site.longitude_deg, site.height_m);
  fmt::print("Time {}  (MJD {:.6f})   LST {:.4f} deg ({:.4f} h)\n\n", astro::format_iso(mjd, 1), mjd,
             deg(frame.last_rad), deg(frame.last_rad) / 15.0);
  fmt::print("{:<6} {:>11} {:>11} {:>10} {:>10}\n", "body", "RA (deg)", "Dec (deg)", "alt (deg)", "az (deg)");
  fmt::print("{:<6} {:>11.5f} {:>11.5f} {:>10.4f} {:>10.4f}\n", "Sun", deg(sm.sun.ra_rad),
             deg(sm.sun.dec_rad), deg(sm.sun.alt_rad), deg(sm.sun.az_rad));
  fmt::print("{:<6} {:>11.5f} {:>11.5f} {:>10.4f} {:>10.4f}\n", "Moon", deg(sm.moon.ra_rad),
             deg(sm.moon.dec_rad), deg(sm.moon.alt_rad), deg(sm.moon.az_rad));
  fmt::print("Moon illumination {:.1f}%  phase angle {:.2f} deg  Sun-Moon elongation {:.2f} deg\n\n",
             100.0 * sm.illumination, deg(sm.phase_angle_rad), deg(sm.elongation_rad));
  fmt::print("Night {} (local noon {} to {})\n", clock.night_index(mjd), astro::format_iso(n.noon_start_mjd),
             astro::format_iso(n.noon_end_mjd));
  fmt::print("  {:<24} {}\n", "sunset", when(n.sunset_mjd));
  fmt::print("  {:<24} {}\n", "evening twilight -12", when(n.evening_night_mjd));
  fmt::print("  {:<24} {}\n", "evening twilight -18", when(n.evening_twilight18_mjd));
  fmt::print("  {:<24} {}\n", "morning twilight -18", when(n.morning_twilight18_mjd));
  fmt::print("  {:<24} {}\n", "morning twilight -12", when(n.morning_night_mjd));
  fmt::print("  {:<24} {}\n", "sunrise", when(n.sunrise_mjd));
  fmt::print("  {:<24} {}\n", "moonrise", when(n.moonrise_mjd));
  fmt::print("  {:<24} {}\n", "moonset", when(n.moonset_mjd));
}

}  // namespace

void add_ephem_command(CLI::App& app, const GlobalOptions& global) {
  auto* cmd = app.add_subcommand("ephem", "Sun, Moon, sidereal time and the night's events at the site");
  auto time_text = std::make_shared<std::optional<std::string>>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("--mjd,--date", *time_text, "MJD (UTC) or ISO date; default: the survey start");
  cmd->add_flag("--json", *json, "Machine-readable output");
  cmd->callback([&global, time_text, json] { run_ephem(global, *time_text, *json); });
}

}  // namespace fbsched::app
