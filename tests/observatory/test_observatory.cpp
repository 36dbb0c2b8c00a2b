// The observatory model: slews (readout overlap, settle, dome, closed loop, filter change), cable wrap,
// limits and their reasons, the vectorised f1 against single moves, visit time, filters and rotator.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fbsched/astro/angles.hpp"
#include "fbsched/io/config.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/observatory/observatory.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::observatory {
namespace {

using astro::deg2rad;
constexpr int kR = 2, kG = 1, kU = 0, kY = 5;

Observatory lsst() {
  return Observatory(io::observatory_params_from(io::Config()));
}

TelescopeState at(double alt_deg, double az_deg, double cumaz_deg, int band = kR,
                  BandMask loaded = kAllBands) {
  TelescopeState s;
  s.alt_rad = deg2rad(alt_deg);
  s.az_rad = astro::wrap_2pi(deg2rad(az_deg));
  s.cumaz_rad = deg2rad(cumaz_deg);
  s.band = band;
  s.loaded = loaded;
  return s;
}

TEST(Observatory, SamePlaceSameBandIsTheReadout) {
  const Observatory obs = lsst();
  const Slew s = obs.slew(at(60, 10, 10), deg2rad(60), deg2rad(10), kR);
  ASSERT_TRUE(s.reachable());
  EXPECT_DOUBLE_EQ(s.slew_s, 2.0);  // readout 2.0 s overlaps the (null) slew
  // Also when the cumulative azimuth is a turn away from the azimuth.
  const Slew w = obs.slew(at(60, 200, -160), deg2rad(60), deg2rad(200), kR);
  EXPECT_DOUBLE_EQ(w.slew_s, 2.0);
  EXPECT_NEAR(astro::rad2deg(w.cumaz_rad), -160.0, 1e-4);
}

TEST(Observatory, BandChangeAddsExactlyTheChangeTime) {
  const Observatory obs = lsst();
  EXPECT_DOUBLE_EQ(obs.slew(at(60, 10, 10), deg2rad(60), deg2rad(10), kG).slew_s, 122.0);
  const Slew same = obs.slew(at(50, 10, 10), deg2rad(62), deg2rad(40), kR);
  const Slew change = obs.slew(at(50, 10, 10), deg2rad(62), deg2rad(40), kG);
  EXPECT_EQ(change.filter_s, 120.0);
  EXPECT_NEAR(change.slew_s - same.slew_s, 120.0, 1e-4);
}

TEST(Observatory, ShortMoveIsMountPlusSettle) {
  // 2 deg in altitude, 2 deg in azimuth: inside the field of view, so the lax dome does not move; the
  // altitude axis (1.7824 s) is slower than the azimuth one (1.2... s); plus 3 s settle.
  const Observatory obs = lsst();
  const Slew s = obs.slew(at(60, 10, 10), deg2rad(62), deg2rad(12), kR);
  EXPECT_EQ(s.dome_s, 0.0);
  EXPECT_NEAR(s.slew_s, 1.7823884 + 3.0, 1e-4);
}

TEST(Observatory, LaxDomeOutsideFieldOfView) {
  // 20 deg in azimuth: dome min(max(0, (20 + 1.75)/1.5), max(1.75/1.75, 20/1.5)) = 13.333 s > mount 7.107 s.
  const Observatory obs = lsst();
  const Slew s = obs.slew(at(60, 10, 10), deg2rad(60), deg2rad(350), kR);
  EXPECT_NEAR(s.dome_s, 20.0 / 1.5, 1e-4);
  EXPECT_NEAR(s.telescope_s, 20.0 / 7.0 + 1.25 + 3.0, 1e-4);
  EXPECT_NEAR(s.slew_s, 20.0 / 1.5, 1e-4);
}

TEST(Observatory, FullDomeModel) {
  io::Config c = io::Config::from_text("observatory:\n  dome_model: full\n", "test");
  const Observatory obs(io::observatory_params_from(c));
  // 20 deg: trapezoid 20/1.5 + 1.5/0.75 = 15.333 s, plus 1 s dome settle.
  const Slew s = obs.slew(at(60, 10, 10), deg2rad(60), deg2rad(350), kR);
  EXPECT_NEAR(s.slew_s, 16.3333, 1e-3);
  // Even a small move waits for the dome: 2 deg -> 2 sqrt(2/0.75) + 1 = 4.266 s vs the mount's 4.78 s.
  const Slew t = obs.slew(at(60, 10, 10), deg2rad(60), deg2rad(12), kR);
  EXPECT_NEAR(t.dome_s, 2.0 * std::sqrt(2.0 / 0.75) + 1.0, 1e-4);
}

TEST(Observatory, ClosedLoopAfterLargeAltitudeMove) {
  const Observatory obs = lsst();
  const Slew small = obs.slew(at(40, 100, 100), deg2rad(48.9), deg2rad(100), kR);
  const Slew large = obs.slew(at(40, 100, 100), deg2rad(49.1), deg2rad(100), kR);
  EXPECT_EQ(small.closed_loop_s, 0.0);
  EXPECT_EQ(large.closed_loop_s, 36.0);
  EXPECT_GT(large.slew_s - small.slew_s, 36.0);
}

TEST(Observatory, CableWrapTakesTheShortWayAcrossZero) {
  const Observatory obs = lsst();
  // From az 355 (cumulative -5) to az 5: through 0, 10 deg.
  const Slew s = obs.slew(at(60, 355, -5), deg2rad(60), deg2rad(5), kR);
  EXPECT_NEAR(astro::rad2deg(s.cumaz_rad), 5.0, 1e-4);
  EXPECT_NEAR(s.telescope_s, 10.0 / 7.0 + 1.25 + 3.0, 1e-4);
  // From az 10 (cumulative 10) to 350: back through 0 to -10.
  EXPECT_NEAR(astro::rad2deg(obs.slew(at(60, 10, 10), deg2rad(60), deg2rad(350), kR).cumaz_rad), -10.0, 1e-4);
}

TEST(Observatory, CableWrapForbidsTheShortWay) {
  const Observatory obs = lsst();
  // At cumulative 240 (az 240), az 260 is 20 deg away but 260 > 250: go the long way round to -100.
  const Slew up = obs.slew(at(60, 240, 240), deg2rad(60), deg2rad(260), kR);
  EXPECT_NEAR(astro::rad2deg(up.cumaz_rad), -100.0, 1e-4);
  EXPECT_NEAR(up.telescope_s, 340.0 / 7.0 + 1.25 + 3.0, 1e-3);
  // At cumulative -240 (az 120), az 100 is 20 deg back at -260 < -250: go forward 340 deg to 100.
  const Slew down = obs.slew(at(60, 120, -240), deg2rad(60), deg2rad(100), kR);
  EXPECT_NEAR(astro::rad2deg(down.cumaz_rad), 100.0, 1e-4);
  // Inside the wrap either way is allowed: at 200, az 190 goes 10 deg back.
  EXPECT_NEAR(astro::rad2deg(obs.slew(at(60, 200, 200), deg2rad(60), deg2rad(190), kR).cumaz_rad), 190.0,
              1e-4);
}

TEST(Observatory, NarrowWrapCanMakeATargetUnreachable) {
  io::Config c = io::Config::from_text(
      "observatory:\n  cumulative_azimuth_min_deg: -90\n  cumulative_azimuth_max_deg: 90\n", "test");
  const Observatory obs(io::observatory_params_from(c));
  const Slew s = obs.slew(at(60, 0, 0), deg2rad(60), deg2rad(180), kR);
  EXPECT_EQ(s.reason, Unreachable::cable_wrap);
  EXPECT_TRUE(std::isnan(s.slew_s));
  EXPECT_NE(obs.reason_text(s.reason, deg2rad(60), kR).find("cable wrap"), std::string::npos);
}

TEST(Observatory, LimitsAndUnloadedBandsAreReasonsNotNumbers) {
  const Observatory obs = lsst();
  const BandMask ugriz = 0x1F;
  const Slew low = obs.slew(at(60, 0, 0), deg2rad(19.9), 0.0, kR);
  const Slew high = obs.slew(at(60, 0, 0), deg2rad(86.6), 0.0, kR);
  const Slew unloaded = obs.slew(at(60, 0, 0, kR, ugriz), deg2rad(60), 0.0, kY);
  EXPECT_EQ(low.reason, Unreachable::altitude_low);
  EXPECT_EQ(high.reason, Unreachable::altitude_high);
  EXPECT_EQ(unloaded.reason, Unreachable::band_not_loaded);
  for (const Slew& s : {low, high, unloaded}) EXPECT_TRUE(std::isnan(s.slew_s));
  EXPECT_EQ(obs.reason_text(low.reason, deg2rad(19.9), kR),
            "altitude 19.90 deg is below the 20.00 deg limit");
  EXPECT_EQ(obs.reason_text(unloaded.reason, 0, kY), "filter y is not loaded");
  EXPECT_TRUE(obs.slew(at(60, 0, 0, kR, ugriz), deg2rad(60), 0.0, kU).reachable());
}

TEST(Observatory, ReverseMoveTakesTheSameTime) {
  const Observatory obs = lsst();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> alt(20.0, 86.5), az(0.0, 360.0);
  for (int i = 0; i < 500; ++i) {
    const double alt1 = alt(rng), az1 = az(rng), alt2 = alt(rng), az2 = az(rng);
    const TelescopeState a = at(alt1, az1, az1 > 180 ? az1 - 360 : az1);
    const Slew go = obs.slew(a, deg2rad(alt2), deg2rad(az2), kR);
    ASSERT_TRUE(go.reachable());
    const TelescopeState b = obs.arrive(a, go, deg2rad(alt2), deg2rad(az2), kR);
    // After a move the wrap forced the long way round, the way back is free to take the short one.
    if (std::fabs(b.cumaz_rad - a.cumaz_rad) > astro::kPi) continue;
    const Slew back = obs.slew(b, deg2rad(alt1), deg2rad(az1), kR);
    EXPECT_NEAR(back.slew_s, go.slew_s, 1e-3) << alt1 << " " << az1 << " -> " << alt2 << " " << az2;
    EXPECT_NEAR(back.cumaz_rad, a.cumaz_rad, 1e-5);
  }
}

TEST(Observatory, SlewGrowsWithDistance) {
  const Observatory obs = lsst();
  double prev = 0.0;
  for (double daz = 0.0; daz <= 180.0; daz += 0.5) {
    const double t = obs.slew(at(50, 0, 0), deg2rad(50), deg2rad(daz), kR).slew_s;
    EXPECT_GE(t, prev) << daz;
    prev = t;
  }
  prev = 0.0;
  for (double dalt = 0.0; dalt <= 36.0; dalt += 0.25) {
    const double t = obs.slew(at(50, 0, 0), deg2rad(50 + dalt), 0.0, kR).slew_s;
    EXPECT_GE(t, prev) << dalt;
    prev = t;
  }
}

TEST(Observatory, SpeedScaleSlowsTheMount) {
  io::Config c = io::Config::from_text("observatory:\n  speed_scale_percent: 50\n", "test");
  const Observatory half(io::observatory_params_from(c));
  // 10 deg in altitude at half of (3.5, 3.5, 14): 10/1.75 + 1.75/1.75 + 1.75/7 = 6.964 s, + 3 s settle; the
  // lax dome needs max(10/1.75, ...) — take the mount part only.
  const Slew s = half.slew(at(50, 0, 0), deg2rad(58), 0.0, kR);
  EXPECT_NEAR(s.telescope_s, 8.0 / 1.75 + 1.0 + 0.25 + 3.0, 1e-4);
}

// The vectorised map against single moves, every band, for random targets and starting states.
void expect_map_matches_single_moves(const Observatory& obs, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> alt(-10.0, 90.0), az(0.0, 360.0), cum(-250.0, 250.0);
  const int n = 4000;
  std::vector<float> alt_rad(n), az_rad(n);
  for (int c = 0; c < n; ++c) {
    alt_rad[c] = static_cast<float>(deg2rad(alt(rng)));
    az_rad[c] = static_cast<float>(deg2rad(az(rng)));
  }
  SlewMap map;
  for (int trial = 0; trial < 20; ++trial) {
    const double cumaz = cum(rng);
    TelescopeState s = at(std::uniform_real_distribution<double>(20, 86.5)(rng), cumaz, cumaz, trial % 6,
                          trial % 2 ? BandMask{0x1F} : BandMask{0x3E});
    s.loaded |= static_cast<BandMask>(1u << s.band);
    obs.slew_map(s, alt_rad.data(), az_rad.data(), n, map);
    for (int c = 0; c < n; ++c)
      for (int b = 0; b < sky::kNumBands; ++b) {
        const Slew one = obs.slew(s, alt_rad[c], az_rad[c], b);
        ASSERT_EQ(map.reason(b, c), one.reason) << c << " " << b;
        if (one.reachable())
          ASSERT_EQ(map.slew_s[b][c], static_cast<float>(one.slew_s)) << c << " " << b;
        else
          ASSERT_TRUE(std::isnan(map.slew_s[b][c]));
      }
  }
}

TEST(Observatory, VectorisedMatchesSingleMovesBitForBit) {
  expect_map_matches_single_moves(lsst(), 3);
}

TEST(Observatory, VisitTime) {
  const Observatory obs = lsst();
  EXPECT_DOUBLE_EQ(obs.exposure_time_s(kR), 30.0);
  EXPECT_DOUBLE_EQ(obs.visit_time_s(kR), 34.0);  // 30 + 2 x 1 shutter + 1 x 2 readout
  io::Config c = io::Config::from_text(
      "bands:\n  u: {exposure_s: 38, nexp: 1}\nobservatory:\n  readout_s: 3.07\n", "test");
  const Observatory one(io::observatory_params_from(c));
  EXPECT_DOUBLE_EQ(one.visit_time_s(kU), 39.0);
  EXPECT_NEAR(one.visit_time_s(kR), 30.0 + 2.0 + 3.07, 1e-12);
}

TEST(Observatory, FiltersFollowTheMoon) {
  const Observatory obs = lsst();
  EXPECT_EQ(band_mask_text(obs.filters_for_illumination(0.9), sky::BandNames()), "grizy");
  EXPECT_EQ(band_mask_text(obs.filters_for_illumination(0.1), sky::BandNames()), "ugriz");
  EXPECT_EQ(band_mask_text(obs.filters_for_illumination(0.4), sky::BandNames()), "ugriz");
}

TEST(Observatory, RotatorFoldsIntoRange) {
  const Observatory obs = lsst();
  for (double rot_sky = -360.0; rot_sky <= 360.0; rot_sky += 7.5)
    for (double pa = -180.0; pa <= 180.0; pa += 15.0) {
      const double r = obs.rot_tel_for_sky(deg2rad(rot_sky), deg2rad(pa));
      EXPECT_GE(r, deg2rad(-90.0) - 1e-12);
      EXPECT_LE(r, deg2rad(90.0) + 1e-12);
      // Equal to pa - rot_sky up to a half turn.
      EXPECT_NEAR(std::remainder(r - deg2rad(pa - rot_sky), astro::kPi), 0.0, 1e-9);
    }
  // A rotator move of 60 deg on (3.5, 1, 4): slower than a small mount move.
  const Slew s = obs.slew(at(60, 10, 10), deg2rad(60.5), deg2rad(10), kR, deg2rad(60.0));
  EXPECT_NEAR(s.rotator_s, jerk_move_time_s(60.0, {3.5, 1.0, 4.0}), 1e-4);
  EXPECT_NEAR(s.slew_s, s.rotator_s, 1e-4);
}

TEST(Observatory, ConfigErrorsNameTheKey) {
  auto msg = [](const std::string& yaml) {
    try {
      io::observatory_params_from(io::Config::from_text(yaml, "t.yaml"));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(msg("observatory:\n  dome_model: tight\n").find("observatory.dome_model"), std::string::npos);
  EXPECT_NE(msg("observatory:\n  bright_moon_filters: [u, g, r, i, z, y]\n").find("slots"),
            std::string::npos);
  EXPECT_NE(msg("observatory:\n  dark_moon_filters: [u, q]\n").find("dark_moon_filters"), std::string::npos);
  EXPECT_NE(msg("observatory:\n  altitude_min_deg: 80\n  altitude_max_deg: 70\n").find("altitude_max_deg"),
            std::string::npos);
  EXPECT_NE(msg("observatory:\n  altitude_axis: {speed_deg_s: -1}\n").find("speed_deg_s"), std::string::npos);
}

}  // namespace
}  // namespace fbsched::observatory

namespace fbsched::observatory {
namespace {

// An equatorial mount (issue 27): its axes are declination and hour angle at the site's latitude.
Observatory equatorial(double lat_deg) {
  io::Config c = io::Config::from_text(
      fmt::format("site: {{latitude_deg: {}}}\nobservatory: {{mount: equatorial, dome_model: lax}}\n",
                  lat_deg),
      "eq.yaml");
  return Observatory(io::observatory_params_from(c));
}

// (alt, az) of (HA, dec) at latitude phi, independently of the mount's own conversion (Meeus 1998, ch. 13).
void alt_az_of(double ha_deg, double dec_deg, double lat_deg, double& alt_deg, double& az_deg) {
  const double h = deg2rad(ha_deg), d = deg2rad(dec_deg), p = deg2rad(lat_deg);
  const double sa = std::sin(p) * std::sin(d) + std::cos(p) * std::cos(d) * std::cos(h);
  alt_deg = astro::rad2deg(std::asin(sa));
  // Azimuth from north through east.
  az_deg = astro::rad2deg(std::atan2(-std::cos(d) * std::sin(h),
                                     std::cos(p) * std::sin(d) - std::sin(p) * std::cos(d) * std::cos(h)));
  if (az_deg < 0.0) az_deg += 360.0;
}

TEST(EquatorialMount, SlewIsTheSlowerOfTheDecAndHourAngleMoves) {
  const double lat = 33.356;  // Palomar
  const Observatory obs = equatorial(lat);
  const ObservatoryParams& p = obs.params();
  std::mt19937_64 g(27);
  std::uniform_real_distribution<double> ha(-60.0, 60.0), dec(-20.0, 80.0);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double ha1 = ha(g), dec1 = dec(g), ha2 = ha(g), dec2 = dec(g);
    double alt1, az1, alt2, az2;
    alt_az_of(ha1, dec1, lat, alt1, az1);
    alt_az_of(ha2, dec2, lat, alt2, az2);
    if (alt1 < p.altitude_min_deg + 1.0 || alt2 < p.altitude_min_deg + 1.0 || alt1 > 85.0 || alt2 > 85.0)
      continue;
    const Slew s = obs.slew(at(alt1, az1, az1), deg2rad(alt2), deg2rad(az2), kR);
    ASSERT_TRUE(s.reachable());
    const double mount = std::max(jerk_move_time_s(std::fabs(dec2 - dec1), p.altitude_axis),
                                  jerk_move_time_s(std::fabs(ha2 - ha1), p.azimuth_axis));
    // Float arithmetic on the mount's side: a few ms.
    EXPECT_NEAR(s.telescope_s, std::max(mount + p.settle_s, p.readout_s), 0.02) << trial;
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

TEST(EquatorialMount, AlongARowOfDeclinationOnlyTheHourAngleAxisTurns) {
  // Two fields at the same declination 10 deg apart in hour angle: an alt/az mount moves both its axes, the
  // equatorial one only its hour-angle axis, and the move is that axis's alone.
  const double lat = 33.356;
  const Observatory eq = equatorial(lat);
  double alt1, az1, alt2, az2;
  alt_az_of(-5.0, 60.0, lat, alt1, az1);
  alt_az_of(5.0, 60.0, lat, alt2, az2);
  const Slew s = eq.slew(at(alt1, az1, az1), deg2rad(alt2), deg2rad(az2), kR);
  const double ha_only = jerk_move_time_s(10.0, eq.params().azimuth_axis) + eq.params().settle_s;
  EXPECT_NEAR(s.telescope_s, std::max(ha_only, eq.params().readout_s), 0.02);
}

TEST(EquatorialMount, VectorisedMatchesSingleMovesBitForBit) {
  expect_map_matches_single_moves(equatorial(33.356), 5);
}

}  // namespace
}  // namespace fbsched::observatory
