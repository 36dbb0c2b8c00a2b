// `fbsched slew --csv FILE`: the observatory model's slew time for each move of a CSV file, for checking our
// kinematics against another telescope model move by move (issue 3).
#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "fbsched/astro/angles.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/observatory/observatory.hpp"
#include "fbsched/setup/validate.hpp"
#include "fbsched/util/csv.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::app {
namespace {

struct SlewArgs {
  std::string csv_path;
  std::string dome;  // empty: from the configuration
  double speed_scale_percent = NAN;
  std::string loaded;  // empty: every band of the telescope
};

// --loaded: distinct band letters, at most six (the default: every filter reachable, whatever the
// configured carousel holds, as the slew table of REFERENCE.md section 4 assumes).
observatory::BandMask parse_bands(const std::string& text, const sky::BandNames& names) {
  if (text.empty()) throw Error("--loaded: no filter given");
  observatory::BandMask m = 0;
  for (char ch : text) {
    int b = -1;
    try {
      b = names.index(ch);
    } catch (const Error& e) {
      throw Error(fmt::format("--loaded '{}': {}", text, e.what()));
    }
    const auto bit = static_cast<observatory::BandMask>(1u << b);
    if (m & bit) throw Error(fmt::format("--loaded '{}': filter {} given twice", text, ch));
    m |= bit;
  }
  return m;
}

void run_slew(const GlobalOptions& global, const SlewArgs& a) {
  const io::Config config = setup::load_validated_config(global.config_path);
  observatory::ObservatoryParams params = io::observatory_params_from(config);
  if (!a.dome.empty())
    params.dome_model = a.dome == "full" ? observatory::DomeModel::full : observatory::DomeModel::lax;
  if (!std::isnan(a.speed_scale_percent)) params.speed_scale_percent = a.speed_scale_percent;
  const observatory::Observatory obs(params);
  const observatory::BandMask loaded =
      parse_bands(a.loaded.empty() ? params.band_names.list("") : a.loaded, params.band_names);

  const util::CsvTable t = util::read_csv(a.csv_path);
  const int c_alt1 = t.column("alt1_deg"), c_az1 = t.column("az1_deg"), c_b1 = t.column("band1");
  const int c_alt2 = t.column("alt2_deg"), c_az2 = t.column("az2_deg"), c_b2 = t.column("band2");
  const int c_cum = t.find_column("cumaz1_deg");

  auto band_of = [&](std::size_t r, int c) {
    try {
      return params.band_names.index(t.rows[r][c]);
    } catch (const Error&) {
      t.fail_row(r, fmt::format("unknown band '{}' in column {}", t.rows[r][c], t.header[c]));
    }
  };
  auto altitude = [&](std::size_t r, int c) {
    const double v = t.number(r, c);
    if (!(v >= -90.0 && v <= 90.0))
      t.fail_row(r, fmt::format("{} {} is out of range [-90, 90]", t.header[c], v));
    return v;
  };
  auto azimuth = [&](std::size_t r, int c) {
    const double v = t.number(r, c);
    if (!std::isfinite(v)) t.fail_row(r, fmt::format("{} must be finite", t.header[c]));
    return v;
  };

  // Every row is checked before anything is printed: bad input never gives partial output.
  std::string out = fmt::format("{},slew_s,reason\n", fmt::join(t.header, ","));
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    observatory::TelescopeState s;
    const double alt1 = altitude(r, c_alt1), az1 = azimuth(r, c_az1);
    if (alt1 < params.altitude_min_deg || alt1 > params.altitude_max_deg)
      t.fail_row(r, fmt::format("alt1_deg {} is outside the mount's altitude limits [{}, {}]", alt1,
                                params.altitude_min_deg, params.altitude_max_deg));
    s.alt_rad = astro::deg2rad(alt1);
    s.az_rad = astro::wrap_2pi(astro::deg2rad(az1));
    double cumaz1 = 0.0;
    if (c_cum >= 0) {
      cumaz1 = azimuth(r, c_cum);
      if (cumaz1 < params.cumaz_min_deg || cumaz1 > params.cumaz_max_deg)
        t.fail_row(r, fmt::format("cumaz1_deg {} is outside the cable wrap [{}, {}]", cumaz1,
                                  params.cumaz_min_deg, params.cumaz_max_deg));
      const double off = std::remainder(cumaz1 - az1, 360.0);
      if (std::fabs(off) > 1e-6)
        t.fail_row(r, fmt::format("cumaz1_deg {} is not az1_deg {} + k 360", cumaz1, az1));
    } else {
      // The equivalent of az1 nearest the middle of the cable wrap.
      const double mid = 0.5 * (params.cumaz_min_deg + params.cumaz_max_deg);
      cumaz1 = mid + std::remainder(az1 - mid, 360.0);
      if (cumaz1 < params.cumaz_min_deg || cumaz1 > params.cumaz_max_deg)
        t.fail_row(r, fmt::format("az1_deg {} is outside the cable wrap; give cumaz1_deg", az1));
    }
    s.cumaz_rad = astro::deg2rad(cumaz1);
    s.band = band_of(r, c_b1);
    s.loaded = loaded | static_cast<observatory::BandMask>(1u << s.band);
    const double alt2 = altitude(r, c_alt2), az2 = azimuth(r, c_az2);
    const int band2 = band_of(r, c_b2);
    const observatory::Slew m = obs.slew(s, astro::deg2rad(alt2), astro::deg2rad(az2), band2);
    out += fmt::format("{},", fmt::join(t.rows[r], ","));
    if (m.reachable())
      out += fmt::format("{:.3f},\n", m.slew_s);
    else
      out += fmt::format(",{}\n", obs.reason_text(m.reason, astro::deg2rad(alt2), band2));
  }
  fmt::print("{}", out);
}

}  // namespace

void add_slew_command(CLI::App& app, const GlobalOptions& global) {
  auto args = std::make_shared<SlewArgs>();
  CLI::App* cmd = app.add_subcommand("slew", "Slew time of each move in a CSV file (observatory model)");
  cmd->add_option("--csv", args->csv_path,
                  "CSV with alt1_deg,az1_deg,band1,alt2_deg,az2_deg,band2[,cumaz1_deg]")
      ->required();
  cmd->add_option("--dome", args->dome, "Dome model (default: the configuration's)")
      ->check(CLI::IsMember({"lax", "full"}));
  cmd->add_option("--speed-scale", args->speed_scale_percent,
                  "Mount speed, acceleration and jerk in percent of the configured axes")
      ->check(CLI::Validator(
          [](const std::string& text) -> std::string {
            // CLI::Range lets NaN through (every comparison with it is false).
            char* end = nullptr;
            const double v = std::strtod(text.c_str(), &end);
            if (text.empty() || end != text.c_str() + text.size() || !(v >= 1.0 && v <= 1000.0))
              return "'" + text + "' is not a number from 1 to 1000";
            return "";
          },
          "PERCENT"));
  cmd->add_option("--loaded", args->loaded,
                  "Filters in the camera (default: every band of the telescope; band1 is always loaded)");
  cmd->callback([&global, args] { run_slew(global, *args); });
}

}  // namespace fbsched::app
