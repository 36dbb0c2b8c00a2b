#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fbsched/astro/almanac.hpp"
#include "fbsched/astro/angles.hpp"

namespace fbsched::astro {
namespace {

TEST(Almanac, FindRootConvergesOnSmoothFunctions) {
  auto f = [](double x) { return std::cos(x) - x; };
  const double r = find_root(f, 0.0, 1.0, f(0.0), f(1.0), 1e-12);
  EXPECT_NEAR(r, 0.7390851332151607, 1e-10);
}

TEST(Almanac, EventsAreOrderedAndAtTheirAltitudes) {
  const Almanac a{Site{}};
  std::mt19937_64 g(3);
  std::uniform_real_distribution<double> u(60980.0, 64630.0);
  for (int i = 0; i < 20; ++i) {
    const NightTimes n = a.night_containing(u(g));
    EXPECT_LT(n.noon_start_mjd, n.sunset_mjd);
    EXPECT_LT(n.sunset_mjd, n.evening_night_mjd);
    EXPECT_LT(n.evening_night_mjd, n.evening_twilight18_mjd);
    EXPECT_LT(n.evening_twilight18_mjd, n.morning_twilight18_mjd);
    EXPECT_LT(n.morning_twilight18_mjd, n.morning_night_mjd);
    EXPECT_LT(n.morning_night_mjd, n.sunrise_mjd);
    EXPECT_LT(n.sunrise_mjd, n.noon_end_mjd);
    // Better than 5 s: the Sun's altitude changes by < 0.0042 deg/s at this latitude.
    EXPECT_NEAR(rad2deg(a.sun_alt_rad(n.evening_night_mjd)), -12.0, 5 * 0.0042);
    EXPECT_NEAR(rad2deg(a.sun_alt_rad(n.morning_twilight18_mjd)), -18.0, 5 * 0.0042);
    if (!std::isnan(n.moonrise_mjd)) {
      EXPECT_NEAR(rad2deg(a.moon_alt_rad(n.moonrise_mjd)), -0.8333, 5 * 0.0042);
    }
  }
}

TEST(NightClock, FirstNightIsTheFirstEveningAfterTheStart) {
  const Almanac a{Site{}};
  // The default start 2025-11-01T12:00 UTC is morning in Chile: night 0 is that evening.
  const NightClock clock(a, 60980.5);
  EXPECT_EQ(clock.night_index(60981.125), 0);  // 2025-11-02T03:00 UTC
  EXPECT_EQ(clock.night_index(60982.125), 1);
  EXPECT_EQ(clock.night_index(60980.75), 0);  // 18:00 UTC, after local noon: night 0's afternoon
  EXPECT_EQ(clock.night_index(60980.6), -1);  // 10:24 local, before the first night's window opens
  EXPECT_NEAR(clock.window_start(0), 60980.0 + Site{}.local_noon_day_fraction(), 1e-12);
  // Starting after that sunset, the first night is the next evening.
  const NightClock late(a, 60981.2);
  EXPECT_EQ(late.night_index(60982.125), 0);
}

}  // namespace
}  // namespace fbsched::astro
