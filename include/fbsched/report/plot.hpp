#pragma once
// Minimal plotting on cairo for the survey report: sky maps in Mollweide projection with a colour bar and
// region outlines, histograms, line plots and heat maps, written as PNG. No Python, no external resources.
#include <array>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace fbsched::report {

struct Rgb {
  double r, g, b;
};
// A perceptually uniform map (viridis, by interpolation of 9 anchors), t in [0, 1].
Rgb viridis(double t);
// The community's band colours (Rubin's plot conventions, RTN-045, for a white background): u #1600ea,
// g #31de1f, r #b52626, i #370201, z #ba52ff, y #61a2b3; any other name: mid grey.
Rgb band_colour(const std::string& band);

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
// The same for several sets of counts (one per band) as panels of one figure, `columns` across, each with
// its own colour bar (the bands' densities differ tenfold); labels name the panels.
void polar_panels(const std::string& path, const std::string& title,
                  const std::vector<std::vector<long>>& counts, const std::vector<std::string>& labels,
                  int alt_bins, int az_bins, const std::string& unit, int columns = 3, int panel = 300);

// value(lon_rad, lat_rad) -> value (NaN: no data, drawn grey); region(lon, lat) -> id (outlines where it
// changes).
void mollweide_map(const std::string& path, const std::string& title, const std::string& unit,
                   const std::function<double(double, double)>& value,
                   const std::function<int(double, double)>& region, double vmin, double vmax,
                   int width = 900, Rgb (*colour)(double) = viridis);

// A map of a small footprint: the tangent point (ra0, dec0), the half width of the square field and the
// graticule's step in Dec (graticule_step_deg of the width).
struct ZoomView {
  double ra0_rad = 0.0, dec0_rad = 0.0, half_width_deg = 10.0, step_deg = 5.0;
};
// A round graticule step for a field span_deg across: at most six lines.
double graticule_step_deg(double span_deg);
// As mollweide_map, on a gnomonic projection of the square field of view (RA increasing to the left).
void zoom_map(const std::string& path, const std::string& title, const std::string& unit,
              const std::function<double(double, double)>& value,
              const std::function<int(double, double)>& region, double vmin, double vmax,
              const ZoomView& view, int width = 700, Rgb (*colour)(double) = viridis);

struct Series {
  std::string label;
  std::vector<double> values;
};
// Histograms of one or more series over [lo, hi] with nbins, overlaid; each value counts `weight` (e.g. a
// cell's area in deg2, with ylabel saying so); values outside [lo, hi] go into the end bins, which are then
// marked as holding the tails. A series named by a band is drawn in its band colour (band_colour).
void histogram(const std::string& path, const std::string& title, const std::string& xlabel,
               const std::vector<Series>& series, double lo, double hi, int nbins, int width = 640,
               int height = 400, const std::string& ylabel = "count", double weight = 1.0);
// The range of the finite values of every series, padded by `pad` of its width on both sides (lo - 0.5,
// lo + 0.5 around a single value; fallback when there is none): a histogram's axis fitted to its data.
std::pair<double, double> data_range(const std::vector<Series>& series, double pad, double fallback_lo,
                                     double fallback_hi);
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
// A night's status in night_plot: observed, closed by weather, downtime by kind (or of a kind not known).
enum NightStatus : int {
  kNightObserved = 0,
  kNightWeather = 1,
  kNightDowntime = 2,
  kNightScheduledDowntime = 3,
  kNightUnscheduledDowntime = 4
};
// Visits per night as bars with their running median over observed nights; nights closed by weather and by
// downtime (of each kind) shaded behind, with a legend entry for each kind present.
void night_plot(const std::string& path, const std::string& title, const std::vector<double>& visits,
                const std::vector<int>& status, int median_nights = 15, int width = 900, int height = 340);
// The same-night revisit gaps over log-spaced edges (minutes) with the pair window shaded.
void gap_histogram(const std::string& path, const std::string& title, const std::vector<double>& edges_min,
                   const std::vector<long>& counts, double window_lo_min, double window_hi_min,
                   int width = 640, int height = 400);

}  // namespace fbsched::report
