// Round axis ticks (issues 16 and 17): steps of 1, 2, 2.5 or 5 x 10^k, inside the data, few enough, and
// labels that do not overlap at the sizes the report uses.
#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <random>

#include "fbsched/report/ticks.hpp"

using fbsched::report::nice_ticks;
using fbsched::report::Ticks;

namespace {

// The mantissa of a step: 1, 2, 2.5 or 5.
bool round_step(double step) {
  const double m = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
  for (double r : {1.0, 2.0, 2.5, 5.0})
    if (std::fabs(m - r) < 1e-9) return true;
  return false;
}

}  // namespace

TEST(Ticks, TheExamplesFromTheReport) {
  // Nights 0-3653: 0, 1000, 2000, 3000 (not 913.2, 1826, 2740).
  Ticks t = nice_ticks(0, 3653, 5);
  EXPECT_EQ(t.values, (std::vector<double>{0, 1000, 2000, 3000}));
  EXPECT_EQ(t.label(2000), "2000");
  // A depth colour bar 22.87-24.99 mag: 23.0, 23.5, 24.0, 24.5 with one decimal.
  t = nice_ticks(22.87, 24.99, 5);
  EXPECT_EQ(t.step, 0.5);
  EXPECT_EQ(t.values.front(), 23.0);
  EXPECT_EQ(t.label(t.values[1]), "23.5");
  // Visits 0-559.1: 0, 100, ..., 500 or 0, 200, 400.
  t = nice_ticks(0, 559.1, 6);
  EXPECT_TRUE(round_step(t.step));
  EXPECT_EQ(t.values.front(), 0.0);
  EXPECT_LE(t.values.size(), 6u);
  // Negative ranges and zero: no "-0".
  t = nice_ticks(-0.3, 0.3, 7);
  EXPECT_EQ(t.step, 0.1);
  EXPECT_EQ(t.label(t.values[3]), "0.0");
  // A range between two round values still gets two ticks.
  t = nice_ticks(1.01, 1.09, 2);
  EXPECT_GE(t.values.size(), 2u);
  for (double v : t.values) EXPECT_TRUE(v >= 1.01 - 1e-12 && v <= 1.09 + 1e-12) << v;
  // Degenerate input.
  EXPECT_EQ(nice_ticks(5, 5, 4).values, std::vector<double>{5});
  EXPECT_TRUE(nice_ticks(NAN, 1, 4).values.empty());
}

TEST(Ticks, RandomRangesGiveRoundStepsInsideTheDataAndNotTooMany) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> exponent(-4.0, 6.0), unit(-1.0, 1.0);
  std::uniform_int_distribution<int> count(2, 12);
  for (int i = 0; i < 20000; ++i) {
    const double scale = std::pow(10.0, exponent(rng));
    double lo = unit(rng) * scale, hi = lo + std::fabs(unit(rng)) * scale + 1e-9 * scale;
    const int n = count(rng);
    const Ticks t = nice_ticks(lo, hi, n);
    ASSERT_GE(t.values.size(), 2u) << lo << " " << hi << " " << n;
    ASSERT_TRUE(round_step(t.step)) << t.step;
    if (n >= 4) {  // fewer may need one more tick to have two
      ASSERT_LE(t.values.size(), static_cast<std::size_t>(n))
          << std::setprecision(17) << lo << " " << hi << " " << n << " step " << t.step;
    }
    for (std::size_t k = 0; k < t.values.size(); ++k) {
      ASSERT_GE(t.values[k], lo - 1e-9 * t.step);
      ASSERT_LE(t.values[k], hi + 1e-9 * t.step);
      if (k > 0) {
        ASSERT_NEAR(t.values[k] - t.values[k - 1], t.step, 1e-9 * t.step);
      }
      // The label holds the value to the step's precision.
      ASSERT_NEAR(std::stod(t.label(t.values[k])), t.values[k], 0.01 * t.step);
    }
  }
}

// At the report's sizes (10 px labels, one tick per 80 px of an axis 560-940 px long), the widest label is
// narrower than the gap between ticks, for the ranges the report draws.
TEST(Ticks, LabelsDoNotOverlapAtTheSizesUsed) {
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 10, 10);
  cairo_t* cr = cairo_create(s);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 10);
  const std::vector<std::pair<double, double>> ranges = {{0, 3653},      {0, 365},    {0, 1e6},
                                                         {22.07, 23.65}, {0, 0.5},    {1.0, 3.0},
                                                         {0.35, 1.45},   {-120, 120}, {0, 2e6}};
  for (double axis_px : {560.0, 820.0, 940.0})
    for (const auto& [lo, hi] : ranges) {
      const Ticks t = nice_ticks(lo, hi, std::max(2, static_cast<int>(axis_px / 80.0)));
      const double gap_px = axis_px * t.step / (hi - lo);
      for (double v : t.values) {
        cairo_text_extents_t e;
        cairo_text_extents(cr, t.label(v).c_str(), &e);
        EXPECT_LT(e.width + 4.0, gap_px)
            << t.label(v) << " on " << lo << "-" << hi << " over " << axis_px << " px";
      }
    }
  cairo_destroy(cr);
  cairo_surface_destroy(s);
}
