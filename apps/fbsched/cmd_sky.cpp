#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "fbsched/astro/time.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/setup/validate.hpp"
#include "fbsched/sky/conditions.hpp"
#include "fbsched/weather/weather.hpp"

namespace fbsched::app {
namespace {

double deg(double rad) {
  return astro::rad2deg(rad);
}

struct SkyArgs {
  std::string time_text;
  double ra_deg = NAN;
  double dec_deg = NAN;
  double fwhm500 = NAN;
  std::uint64_t seed = 1;
  bool json = false;
};

void run_sky(const GlobalOptions& global, const SkyArgs& a) {
  const io::Config config = setup::load_validated_config(global.config_path);
  const double mjd = astro::parse_time_mjd(a.time_text);
  if (!(a.dec_deg >= -90.0 && a.dec_deg <= 90.0))
    throw Error(fmt::format("--dec {} is out of range [-90, 90]", a.dec_deg));
  if (!(a.ra_deg >= 0.0 && a.ra_deg < 360.0))
    throw Error(fmt::format("--ra {} is out of range [0, 360)", a.ra_deg));
  const sky::ConditionsParams params = io::conditions_params_from(config);
  const sky::BandNames names = io::band_names_from(config);
  // A one-cell grid: conditions at the requested point only.
  const sky::SkyGrid grid = sky::SkyGrid::fields({0}, {a.ra_deg}, {a.dec_deg});
  const sky::ConditionsModel model(grid, params);
  weather::Weather wx(io::weather_params_from(config), a.seed, params.site.local_noon_day_fraction());
  double fwhm500 = a.fwhm500;
  if (std::isnan(fwhm500)) fwhm500 = wx.fwhm500_arcsec(mjd);
  if (!(fwhm500 > 0.0 && fwhm500 < 10.0))
    throw Error(fmt::format("--fwhm500 {} is out of range (0, 10)", fwhm500));
  const double cloud = wx.cloud_fraction(mjd);
  const sky::PointConditions p =
      model.at(mjd, astro::deg2rad(a.ra_deg), astro::deg2rad(a.dec_deg), fwhm500, cloud);
  // The twilight fits hold for the Sun up to +15 deg (REFERENCE.md section 5, rubin_sim twilight_func.py):
  // above it (daylight) there is no sky brightness and no depth to give (it printed -65.8 mag and m5 -20).
  constexpr double kSkyModelMaxSunAltDeg = 15.0;
  const bool daylight = deg(p.sun_moon.sun.alt_rad) > kSkyModelMaxSunAltDeg;
  const bool shown = p.alt_rad > 0.0 && !daylight;

  if (a.json) {
    nlohmann::json j;
    j["mjd"] = mjd;
    j["ra_deg"] = a.ra_deg;
    j["dec_deg"] = a.dec_deg;
    j["alt_deg"] = deg(p.alt_rad);
    j["az_deg"] = deg(p.az_rad);
    j["airmass"] = std::isfinite(p.airmass) ? nlohmann::json(p.airmass) : nlohmann::json(nullptr);
    j["hour_angle_h"] = deg(p.ha_rad) / 15.0;
    j["parallactic_angle_deg"] = deg(p.parallactic_rad);
    j["moon_separation_deg"] = deg(p.moon_sep_rad);
    j["moon_alt_deg"] = deg(p.sun_moon.moon.alt_rad);
    j["moon_illumination"] = p.sun_moon.illumination;
    j["sun_alt_deg"] = deg(p.sun_moon.sun.alt_rad);
    j["fwhm500_arcsec"] = fwhm500;
    j["cloud"] = cloud;
    j["dome_open"] = cloud < wx.params().clouds.close_fraction;
    if (daylight) j["note"] = "daylight: the Sun is above the sky model's range (+15 deg)";
    for (int b = 0; b < sky::kNumBands; ++b) {
      if (!names.present(b)) continue;
      auto num = [&](double v) {
        return std::isfinite(v) && shown ? nlohmann::json(v) : nlohmann::json(nullptr);
      };
      j["bands"][names.str(b)] = {{"sky_mag", num(p.sky_mag[b])},
                                  {"fwhm_eff_arcsec", num(p.fwhm_eff_arcsec[b])},
                                  {"fwhm_geom_arcsec", num(p.fwhm_geom_arcsec[b])},
                                  {"m5", num(p.m5[b])}};
    }
    fmt::print("{}\n", j.dump(2));
    return;
  }
  fmt::print("Time {}  (MJD {:.6f})\n", astro::format_iso(mjd, 1), mjd);
  fmt::print("Target RA {:.5f}  Dec {:.5f} deg\n", a.ra_deg, a.dec_deg);
  fmt::print("  alt {:.3f} deg  az {:.3f} deg  airmass {}  hour angle {:+.3f} h  parallactic {:.2f} deg\n",
             deg(p.alt_rad), deg(p.az_rad), std::isfinite(p.airmass) ? fmt::format("{:.4f}", p.airmass) : "-",
             deg(p.ha_rad) / 15.0, deg(p.parallactic_rad));
  fmt::print("  Sun alt {:.2f} deg   Moon alt {:.2f} deg, {:.1f}% lit, {:.2f} deg away\n",
             deg(p.sun_moon.sun.alt_rad), deg(p.sun_moon.moon.alt_rad), 100.0 * p.sun_moon.illumination,
             deg(p.moon_sep_rad));
  fmt::print("  seeing FWHM500 {:.3f} arcsec{}   cloud {:.2f} ({})\n\n", fwhm500,
             std::isnan(a.fwhm500) ? " (seeded model)" : "", cloud,
             cloud < wx.params().clouds.close_fraction ? "dome open" : "dome closed");
  fmt::print("{:<5} {:>12} {:>14} {:>15} {:>8}\n", "band", "sky (mag/\")", "FWHMeff (\")", "FWHMgeom (\")",
             "m5");
  for (int b = 0; b < sky::kNumBands; ++b) {
    if (!names.present(b)) continue;
    if (!shown) {
      fmt::print("{:<5} {:>12} {:>14} {:>15} {:>8}\n", names[b], "-", "-", "-", "-");
      continue;
    }
    fmt::print("{:<5} {:>12.3f} {:>14.3f} {:>15.3f} {:>8.3f}\n", names[b], p.sky_mag[b], p.fwhm_eff_arcsec[b],
               p.fwhm_geom_arcsec[b], p.m5[b]);
  }
  if (!(p.alt_rad > 0.0))
    fmt::print("(target below the horizon)\n");
  else if (daylight)
    fmt::print("(daylight: the Sun is at {:.1f} deg, above the sky model's range of -20 to +{:g} deg)\n",
               deg(p.sun_moon.sun.alt_rad), kSkyModelMaxSunAltDeg);
}

}  // namespace

void add_sky_command(CLI::App& app, const GlobalOptions& global) {
  auto* cmd =
      app.add_subcommand("sky", "Conditions at one point: alt, az, airmass, sky, seeing and m5 per band");
  auto a = std::make_shared<SkyArgs>();
  cmd->add_option("--mjd,--date", a->time_text, "MJD (UTC) or ISO date")->required();
  cmd->add_option("--ra", a->ra_deg, "Right ascension (ICRS), degrees")->required();
  cmd->add_option("--dec", a->dec_deg, "Declination (ICRS), degrees")->required();
  cmd->add_option("--fwhm500", a->fwhm500, "Fix the zenith seeing FWHM at 500 nm (arcsec)");
  cmd->add_option("--seed", a->seed, "Seed of the weather model (default 1)")->check(seed_value());
  cmd->add_flag("--json", a->json, "Machine-readable output");
  cmd->callback([&global, a] { run_sky(global, *a); });
}

}  // namespace fbsched::app
