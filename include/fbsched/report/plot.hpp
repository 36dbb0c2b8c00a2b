#pragma once
// Minimal plotting on cairo for the survey report: sky maps in Mollweide projection with a colour bar and
// region outlines, histograms, line plots and heat maps, written as PNG. No Python, no external resources.
#include <array>
#include <functional>
#include <string>
#include <vector>

namespace fbsched::report {

struct Rgb {
  double r, g, b;
};
// A perceptually uniform map (viridis, by interpolation of 9 anchors), t in [0, 1].
Rgb viridis(double t);

// The Mollweide projection of (RA, Dec) in radians: x in [-2 sqrt2, 2 sqrt2], y in [-sqrt2, sqrt2]; RA 0 at
// the centre and increasing to the left (the astronomical convention), RA 180 deg on both limbs.
struct MollweideXY {
  double x, y;
};
MollweideXY mollweide_xy(double lon_rad, double lat_rad);

// An alt/az polar plot's coordinates of a direction, in units of the horizon's radius: the zenith at (0, 0),
// north up (+y), east to the left (-x), as the sky is seen looking up from below.
struct PolarXY {
  double x, y;
};
PolarXY polar_xy(double alt_deg, double az_deg);
// Visits per square degree in altitude (rows from the horizon up) x azimuth (from north through east) bins
// as a polar plot with a colour bar; vmax <= 0: the largest density.
void polar_density(const std::string& path, const std::string& title, const std::vector<long>& counts,
                   int alt_bins, int az_bins, const std::string& unit, double vmax = 0.0, int size = 460);

// value(lon_rad, lat_rad) -> value (NaN: no data, drawn grey); region(lon, lat) -> id (outlines where it
// changes).
void mollweide_map(const std::string& path, const std::string& title, const std::string& unit,
                   const std::function<double(double, double)>& value,
                   const std::function<int(double, double)>& region, double vmin, double vmax,
                   int width = 900, Rgb (*colour)(double) = viridis);

struct Series {
  std::string label;
  std::vector<double> values;
};
// Histograms of one or more series over [lo, hi] with nbins, overlaid.
void histogram(const std::string& path, const std::string& title, const std::string& xlabel,
               const std::vector<Series>& series, double lo, double hi, int nbins, int width = 640,
               int height = 400);
// y against x as a line with markers (the controllability slices); non-finite points are skipped.
void xy_plot(const std::string& path, const std::string& title, const std::string& xlabel,
             const std::string& ylabel, const std::vector<double>& x, const std::vector<double>& y,
             int width = 640, int height = 400);
// Per category (e.g. region and band), each series' mean with its interval as an error bar, side by side;
// a reference (the paper's values) as open diamonds. NaN entries are not drawn.
struct ErrorSeries {
  std::string label;
  std::vector<double> mean, lo, hi;  // one per category
};
void errorbar_plot(const std::string& path, const std::string& title, const std::string& ylabel,
                   const std::vector<std::string>& categories, const std::vector<ErrorSeries>& series,
                   const Series* reference = nullptr, int width = 1000, int height = 400);
// Each series' values (one per realisation) as dots along a row, with a bar at their mean; a reference
// value (NaN: none) as a dashed line.
void strip_plot(const std::string& path, const std::string& title, const std::string& xlabel,
                const std::vector<Series>& series, double reference, const std::string& reference_label,
                int width = 640);

// A diverging map for differences (blue - white - orange), t in [0, 1] with 0.5 white.
Rgb diverging(double t);
// Visits per night as bars with their running median over observed nights; nights closed by weather
// (status 1) and scheduled downtime (status 2) shaded behind.
void night_plot(const std::string& path, const std::string& title, const std::vector<double>& visits,
                const std::vector<int>& status, int median_nights = 15, int width = 900, int height = 340);
// The same-night revisit gaps over log-spaced edges (minutes) with the pair window shaded.
void gap_histogram(const std::string& path, const std::string& title, const std::vector<double>& edges_min,
                   const std::vector<long>& counts, double window_lo_min, double window_hi_min,
                   int width = 640, int height = 400);

}  // namespace fbsched::report
