#include "fbsched/report/plot.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "fbsched/report/ticks.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::report {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A figure's canvas, by the file's extension: .png (an image), .svg or .pdf (vector, through cairo; a sky
// map's pixels are an embedded image under vector lines and text).
struct Surface {
  cairo_surface_t* s = nullptr;
  cairo_surface_t* image =
      nullptr;  // the pixels of a raster layer (the PNG itself, or one under the vectors)
  cairo_t* cr = nullptr;
  std::string path;
  bool vector = false;
  Surface(std::string p, int w, int h) : path(std::move(p)) {
    auto ends = [&](const char* e) {
      const std::string x(e);
      return path.size() >= x.size() && path.compare(path.size() - x.size(), x.size(), x) == 0;
    };
    if (ends(".svg")) {
      s = cairo_svg_surface_create(path.c_str(), w, h);
      vector = true;
    } else if (ends(".pdf")) {
      s = cairo_pdf_surface_create(path.c_str(), w, h);
      vector = true;
    } else {
      s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
    }
    if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) throw Error(fmt::format("cannot write {}", path));
    cr = cairo_create(s);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    if (!vector) image = s;
  }
  ~Surface() {
    cairo_destroy(cr);
    if (image && image != s) cairo_surface_destroy(image);
    cairo_surface_destroy(s);
  }
  // The raster layer's pixels (RGB24), white to start with.
  cairo_surface_t* raster(int w, int h) {
    if (!image) {
      image = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
      cairo_t* c = cairo_create(image);
      cairo_set_source_rgb(c, 1, 1, 1);
      cairo_paint(c);
      cairo_destroy(c);
    }
    return image;
  }
  // After writing into raster(): the pixels go under whatever is drawn next.
  void commit_raster() {
    cairo_surface_mark_dirty(image);
    if (vector) {
      cairo_set_source_surface(cr, image, 0, 0);
      cairo_paint(cr);
    }
  }
  void save() {
    if (vector) {
      cairo_surface_finish(s);
      if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) throw Error(fmt::format("cannot write {}", path));
      return;
    }
    cairo_surface_flush(s);
    if (cairo_surface_write_to_png(s, path.c_str()) != CAIRO_STATUS_SUCCESS)
      throw Error(fmt::format("cannot write {}", path));
  }
};

void text(cairo_t* cr, double x, double y, const std::string& t, double size = 12, double align = 0.0) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, t.c_str(), &e);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_move_to(cr, x - align * e.width, y);
  cairo_show_text(cr, t.c_str());
}

void colour_bar(cairo_t* cr, double x, double y, double w, double h, double vmin, double vmax,
                const std::string& unit, Rgb (*colour)(double) = viridis) {
  for (int i = 0; i < static_cast<int>(w); ++i) {
    const Rgb c = colour(i / w);
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_rectangle(cr, x + i, y, 1.5, h);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, x, y, w, h);
  cairo_stroke(cr);
  // Round values inside the scale, one label per ~70 px.
  const Ticks t = nice_ticks(vmin, vmax, std::max(2, static_cast<int>(w / 70.0)));
  for (double v : t.values) {
    const double xv = x + w * (v - vmin) / (vmax - vmin);
    cairo_move_to(cr, xv, y + h);
    cairo_line_to(cr, xv, y + h + 4);
    cairo_stroke(cr);
    text(cr, xv, y + h + 16, t.label(v), 11, 0.5);
  }
  text(cr, x + w + 8, y + h, unit, 11);
}

// Plot frame: returns the inner rectangle and draws axes with 5 ticks each.
struct Frame {
  double x0, y0, w, h;
  double xmin, xmax, ymin, ymax;
  double px(double x) const { return x0 + (x - xmin) / (xmax - xmin) * w; }
  double py(double y) const { return y0 + h - (y - ymin) / (ymax - ymin) * h; }
};

Frame axes(cairo_t* cr, int width, int height, double xmin, double xmax, double ymin, double ymax,
           const std::string& title, const std::string& xlabel, const std::string& ylabel,
           bool numeric_x = true, bool numeric_y = true) {
  // Round ticks inside the axes: about one per 80 px across and one per 40 px up. The left margin makes
  // room for the widest y label beside the rotated axis title, so the two never overlap.
  const double inner_h = height - 75.0;
  const Ticks ty = nice_ticks(ymin, ymax, std::max(2, static_cast<int>(inner_h / 40.0)));
  double label_w = 0.0;
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 10);
  for (double yv : numeric_y ? ty.values : std::vector<double>{}) {
    cairo_text_extents_t e;
    cairo_text_extents(cr, ty.label(yv).c_str(), &e);
    label_w = std::max(label_w, e.x_advance);
  }
  const double x0 = std::max(60.0, 32.0 + label_w);
  Frame f{x0, 30, width - x0 - 20.0, inner_h, xmin, xmax, ymin, ymax};
  text(cr, width / 2.0, 18, title, 14, 0.5);
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, f.x0, f.y0, f.w, f.h);
  cairo_stroke(cr);
  const Ticks tx = nice_ticks(xmin, xmax, std::max(2, static_cast<int>(f.w / 80.0)));
  for (double xv : numeric_x ? tx.values : std::vector<double>{}) {
    cairo_move_to(cr, f.px(xv), f.y0 + f.h);
    cairo_line_to(cr, f.px(xv), f.y0 + f.h + 4);
    cairo_stroke(cr);
    text(cr, f.px(xv), f.y0 + f.h + 16, tx.label(xv), 10, 0.5);
  }
  for (double yv : numeric_y ? ty.values : std::vector<double>{}) {
    cairo_move_to(cr, f.x0 - 4, f.py(yv));
    cairo_line_to(cr, f.x0, f.py(yv));
    cairo_stroke(cr);
    text(cr, f.x0 - 6, f.py(yv) + 4, ty.label(yv), 10, 1.0);
  }
  text(cr, f.x0 + f.w / 2, height - 12.0, xlabel, 12, 0.5);
  cairo_save(cr);
  cairo_move_to(cr, 14, f.y0 + f.h / 2);
  cairo_rotate(cr, -kPi / 2);
  cairo_set_font_size(cr, 12);
  cairo_show_text(cr, ylabel.c_str());
  cairo_restore(cr);
  return f;
}

// Okabe & Ito (2008), "Color Universal Design": distinguishable with every common colour-vision deficiency.
const Rgb kSeriesColours[] = {{0.80, 0.47, 0.65}, {0.00, 0.45, 0.70}, {0.00, 0.62, 0.45},
                              {0.90, 0.62, 0.00}, {0.84, 0.37, 0.00}, {0.34, 0.71, 0.91}};

// A series' colour: its band's (band_colour) when it is named by one, else the k-th Okabe-Ito colour.
Rgb series_colour(std::size_t k, const std::string& label) {
  if (label.size() == 1 && std::string("ugrizy").find(label[0]) != std::string::npos)
    return band_colour(label);
  return kSeriesColours[k % 6];
}

}  // namespace

Rgb band_colour(const std::string& band) {
  // RTN-045 (Rubin Observatory plot conventions, https://rtn-045.lsst.io/), white background.
  auto hex = [](unsigned v) {
    return Rgb{((v >> 16) & 255) / 255.0, ((v >> 8) & 255) / 255.0, (v & 255) / 255.0};
  };
  if (band == "u") return hex(0x1600ea);
  if (band == "g") return hex(0x31de1f);
  if (band == "r") return hex(0xb52626);
  if (band == "i") return hex(0x370201);
  if (band == "z") return hex(0xba52ff);
  if (band == "y") return hex(0x61a2b3);
  return {0.5, 0.5, 0.5};
}

MollweideXY mollweide_xy(double lon_rad, double lat_rad) {
  // RA 0 at the centre, increasing to the left: the map's horizontal coordinate runs against RA.
  double l = std::fmod(lon_rad, 2 * kPi);
  if (l < 0) l += 2 * kPi;
  if (l > kPi) l -= 2 * kPi;
  // 2 t + sin 2t = pi sin(lat), by Newton's method (converges in a few steps away from the poles).
  double t = lat_rad;
  const double target = kPi * std::sin(lat_rad);
  for (int i = 0; i < 50 && std::fabs(std::cos(t)) > 1e-12; ++i) {
    const double dt = (2 * t + std::sin(2 * t) - target) / (2 + 2 * std::cos(2 * t));
    t -= dt;
    if (std::fabs(dt) < 1e-12) break;
  }
  return {-2.0 * std::sqrt(2.0) / kPi * l * std::cos(t), std::sqrt(2.0) * std::sin(t)};
}

PolarXY polar_xy(double alt_deg, double az_deg) {
  const double r = (90.0 - alt_deg) / 90.0;
  const double a = az_deg * kPi / 180.0;
  // North up, east to the left: the sky as seen looking up from below (the convention of a sky chart).
  return {-r * std::sin(a), r * std::cos(a)};
}

namespace {

// Visits per square degree of each (altitude, azimuth) bin: a bin's visits over its solid angle (the bins
// near the zenith are small); and the largest.
std::vector<double> polar_bins_density(const std::vector<long>& counts, int alt_bins, int az_bins,
                                       double* top) {
  std::vector<double> density(counts.size(), 0.0);
  *top = 0.0;
  const double deg2 = (180.0 / kPi) * (180.0 / kPi);
  for (int i = 0; i < alt_bins; ++i)
    for (int j = 0; j < az_bins; ++j) {
      const double a0 = 90.0 * i / alt_bins * kPi / 180.0, a1 = 90.0 * (i + 1) / alt_bins * kPi / 180.0;
      const double sr = (std::sin(a1) - std::sin(a0)) * (2 * kPi / az_bins);
      const double d = counts[static_cast<std::size_t>(i) * az_bins + j] / (sr * deg2);
      density[static_cast<std::size_t>(i) * az_bins + j] = d;
      *top = std::max(*top, d);
    }
  return density;
}

// One polar plot of densities centred at (cx, cy) with horizon radius R, coloured up to vm.
void draw_polar(cairo_t* cr, double cx, double cy, double R, const std::vector<double>& density, int alt_bins,
                int az_bins, double vm, double font) {
  for (int i = 0; i < alt_bins; ++i)
    for (int j = 0; j < az_bins; ++j) {
      const double d = density[static_cast<std::size_t>(i) * az_bins + j];
      const Rgb c = d > 0.0 ? viridis(d / vm) : Rgb{0.96, 0.96, 0.96};
      cairo_set_source_rgb(cr, c.r, c.g, c.b);
      const double alt0 = 90.0 * i / alt_bins, alt1 = 90.0 * (i + 1) / alt_bins;
      const double az0 = 360.0 * j / az_bins, az1 = 360.0 * (j + 1) / az_bins;
      // The wedge's outline through polar_xy (screen y grows downwards).
      const int steps = 4;
      for (int k = 0; k <= steps; ++k) {
        const PolarXY p = polar_xy(alt0, az0 + (az1 - az0) * k / steps);
        k == 0 ? cairo_move_to(cr, cx + R * p.x, cy - R * p.y)
               : cairo_line_to(cr, cx + R * p.x, cy - R * p.y);
      }
      for (int k = steps; k >= 0; --k) {
        const PolarXY p = polar_xy(alt1, az0 + (az1 - az0) * k / steps);
        cairo_line_to(cr, cx + R * p.x, cy - R * p.y);
      }
      cairo_close_path(cr);
      cairo_fill_preserve(cr);
      cairo_set_line_width(cr, 0.6);
      cairo_stroke(cr);
    }
  // Altitude circles every 30 deg and the cardinal points.
  cairo_set_line_width(cr, 0.8);
  for (int alt = 0; alt < 90; alt += 30) {
    cairo_set_source_rgba(cr, 0.3, 0.3, 0.3, 0.8);
    cairo_new_path(cr);
    cairo_arc(cr, cx, cy, R * (90.0 - alt) / 90.0, 0, 2 * kPi);
    cairo_stroke(cr);
    text(cr, cx + 3, cy - R * (90.0 - alt) / 90.0 + font + 2, fmt::format("{}\u00b0", alt), font);
  }
  cairo_new_path(cr);
  for (const auto& [az, name] :
       std::vector<std::pair<double, const char*>>{{0, "N"}, {90, "E"}, {180, "S"}, {270, "W"}}) {
    const PolarXY p = polar_xy(-8.0, az);
    text(cr, cx + R * p.x, cy - R * p.y + 5, name, font + 4, 0.5);
  }
}

}  // namespace

void polar_density(const std::string& path, const std::string& title, const std::vector<long>& counts,
                   int alt_bins, int az_bins, const std::string& unit, double vmax, int size) {
  const int width = size, height = size + 70;
  Surface s(path, width, height);
  const double cx = width / 2.0, cy = 30 + size / 2.0 - 10, R = size / 2.0 - 40;
  double top = 0.0;
  const std::vector<double> density = polar_bins_density(counts, alt_bins, az_bins, &top);
  const double vm = vmax > 0.0 ? vmax : (top > 0.0 ? top : 1.0);
  draw_polar(s.cr, cx, cy, R, density, alt_bins, az_bins, vm, 9);
  text(s.cr, width / 2.0, 18, title, 14, 0.5);
  text(s.cr, 8, height - 48, "zenith at the centre, north up, east left (as seen looking up)", 9);
  colour_bar(s.cr, width * 0.15, height - 40, width * 0.6, 12, 0.0, vm, unit);
  s.save();
}

void polar_panels(const std::string& path, const std::string& title,
                  const std::vector<std::vector<long>>& counts, const std::vector<std::string>& labels,
                  int alt_bins, int az_bins, const std::string& unit, int columns, int panel) {
  const int n = static_cast<int>(counts.size()), cols = std::max(1, std::min(columns, std::max(1, n)));
  const int rows = (n + cols - 1) / cols, panel_h = panel + 46;
  const int width = cols * panel, height = 48 + rows * panel_h;
  Surface s(path, width, height);
  text(s.cr, width / 2.0, 20, title, 14, 0.5);
  text(s.cr, width / 2.0, 36,
       "zenith at the centre, north up, east left (as seen looking up); each panel its own scale", 10, 0.5);
  for (int k = 0; k < n; ++k) {
    const double x = (k % cols) * panel, y = 48 + (k / cols) * panel_h;
    const double cx = x + panel / 2.0, cy = y + panel / 2.0, R = panel / 2.0 - 26;
    double top = 0.0;
    const std::vector<double> density = polar_bins_density(counts[k], alt_bins, az_bins, &top);
    const double vm = top > 0.0 ? top : 1.0;
    draw_polar(s.cr, cx, cy, R, density, alt_bins, az_bins, vm, 8);
    const std::string label = k < static_cast<int>(labels.size()) ? labels[k] : std::string();
    if (const std::string band = label.substr(0, label.find(' ')); band.size() == 1) {
      // A label that begins with a band's name: the band's colour beside it.
      const Rgb c = band_colour(band);
      cairo_set_source_rgb(s.cr, c.r, c.g, c.b);
      cairo_rectangle(s.cr, x + 8, y + 2, 12, 12);
      cairo_fill(s.cr);
    }
    text(s.cr, x + 24, y + 13, label, 13);
    colour_bar(s.cr, x + panel * 0.12, y + panel + 4, panel * 0.6, 9, 0.0, vm, unit);
  }
  s.save();
}

Rgb viridis(double t) {
  static const Rgb a[] = {{0.267, 0.005, 0.329}, {0.283, 0.141, 0.458}, {0.254, 0.265, 0.530},
                          {0.207, 0.372, 0.553}, {0.164, 0.471, 0.558}, {0.128, 0.567, 0.551},
                          {0.135, 0.659, 0.518}, {0.267, 0.749, 0.441}, {0.478, 0.821, 0.318},
                          {0.741, 0.873, 0.150}, {0.993, 0.906, 0.144}};
  t = std::clamp(t, 0.0, 1.0) * 10.0;
  const int i = std::min(9, static_cast<int>(t));
  const double f = t - i;
  return {a[i].r + f * (a[i + 1].r - a[i].r), a[i].g + f * (a[i + 1].g - a[i].g),
          a[i].b + f * (a[i + 1].b - a[i].b)};
}

namespace {

// Smooth region outlines: the region of each pixel as the majority of a blurred neighbourhood (two box
// blurs of radius r, about a Gaussian of sigma 0.8 r), so that a boundary follows a smooth curve instead of
// the evaluation grid's cell edges. reg: ids per pixel (-2 outside the map), rewritten in place.
void smooth_regions(std::vector<int>& reg, int w, int h, int r) {
  std::vector<int> ids;
  for (int v : reg)
    if (v != -2 && std::find(ids.begin(), ids.end(), v) == ids.end()) ids.push_back(v);
  if (ids.size() < 2) return;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  std::vector<float> best(n, -1.0f), field(n), tmp(n);
  std::vector<int> out(reg);
  auto blur = [&](std::vector<float>& f) {
    for (int pass = 0; pass < 2; ++pass) {
      for (int y = 0; y < h; ++y) {  // rows, by a running sum
        float sum = 0.0f;
        const float* row = &f[static_cast<std::size_t>(y) * w];
        for (int x = -r; x < w + r; ++x) {
          if (x + r < w) sum += row[std::min(w - 1, std::max(0, x + r))];
          if (x - r - 1 >= 0) sum -= row[x - r - 1];
          if (x >= 0 && x < w) tmp[static_cast<std::size_t>(y) * w + x] = sum;
        }
      }
      for (int x = 0; x < w; ++x) {  // columns
        float sum = 0.0f;
        for (int y = -r; y < h + r; ++y) {
          if (y + r < h) sum += tmp[static_cast<std::size_t>(y + r) * w + x];
          if (y - r - 1 >= 0) sum -= tmp[static_cast<std::size_t>(y - r - 1) * w + x];
          if (y >= 0 && y < h) f[static_cast<std::size_t>(y) * w + x] = sum;
        }
      }
    }
  };
  for (int id : ids) {
    for (std::size_t i = 0; i < n; ++i) field[i] = reg[i] == id ? 1.0f : 0.0f;
    blur(field);
    for (std::size_t i = 0; i < n; ++i)
      if (reg[i] != -2 && field[i] > best[i]) {
        best[i] = field[i];
        out[i] = id;
      }
  }
  reg.swap(out);
}

// A map's pixel (x, y) of the raster in the colour of v on [vmin, vmax] (grey: no data).
void paint_value(unsigned char* data, int stride, int x, int y, double v, double vmin, double vmax,
                 Rgb (*colour)(double)) {
  const Rgb col = std::isfinite(v) ? colour((v - vmin) / (vmax - vmin)) : Rgb{0.85, 0.85, 0.85};
  unsigned char* px = data + y * stride + 4 * x;
  px[0] = static_cast<unsigned char>(255 * col.b);
  px[1] = static_cast<unsigned char>(255 * col.g);
  px[2] = static_cast<unsigned char>(255 * col.r);
}

// Region outlines on a map's raster, smoothed over about one evaluation cell: white where a pixel's right
// or lower neighbour is in another region (-2: off the map, never an outline). The map's pixel (x, y) is the
// raster's (left + x, top + y).
void outline_regions(std::vector<int>& reg, int map_w, int map_h, unsigned char* data, int stride, int top,
                     int left) {
  smooth_regions(reg, map_w, map_h, std::max(1, map_w / 300));
  for (int y = 0; y + 1 < map_h; ++y)
    for (int x = 0; x + 1 < map_w; ++x) {
      const int r0 = reg[static_cast<std::size_t>(y) * map_w + x];
      if (r0 == -2) continue;
      const int r1 = reg[static_cast<std::size_t>(y) * map_w + x + 1],
                r2 = reg[static_cast<std::size_t>(y + 1) * map_w + x];
      if ((r1 != -2 && r1 != r0) || (r2 != -2 && r2 != r0)) {
        unsigned char* px = data + (top + y) * stride + 4 * (left + x);
        px[0] = px[1] = px[2] = 255;
      }
    }
}

// A sky map's raster: each pixel of the map_w x map_h map at (left, top) on the canvas, inverse-projected by
// inverse(x, y, &lon, &lat) (false: off the map), in the colour of its value, with the region outlines.
void paint_sky(Surface& s, int width, int height, int left, int top, int map_w, int map_h,
               const std::function<bool(int, int, double*, double*)>& inverse,
               const std::function<double(double, double)>& value,
               const std::function<int(double, double)>& region, double vmin, double vmax,
               Rgb (*colour)(double)) {
  cairo_surface_t* raster = s.raster(width, height);
  cairo_surface_flush(raster);
  unsigned char* data = cairo_image_surface_get_data(raster);
  const int stride = cairo_image_surface_get_stride(raster);
  std::vector<int> reg(static_cast<std::size_t>(map_w) * map_h, -2);
  for (int y = 0; y < map_h; ++y)
    for (int x = 0; x < map_w; ++x) {
      double lon = 0.0, lat = 0.0;
      if (!inverse(x, y, &lon, &lat)) continue;
      reg[static_cast<std::size_t>(y) * map_w + x] = region(lon, lat);
      paint_value(data, stride, left + x, top + y, value(lon, lat), vmin, vmax, colour);
    }
  outline_regions(reg, map_w, map_h, data, stride, top, left);
  s.commit_raster();
}

}  // namespace

void mollweide_map(const std::string& path, const std::string& title, const std::string& unit,
                   const std::function<double(double, double)>& value,
                   const std::function<int(double, double)>& region, double vmin, double vmax, int width,
                   Rgb (*colour)(double)) {
  // A margin either side keeps the Dec labels at the limbs on the canvas; the RA labels go in a row under
  // the map, off the data.
  const int margin = width / 22, map_w = width - 2 * margin, map_h = map_w / 2, height = map_h + 130;
  Surface s(path, width, height);
  const double top = 30;
  paint_sky(
      s, width, height, margin, static_cast<int>(top), map_w, map_h,
      [&](int x, int y, double* lon, double* lat) {
        // Inverse Mollweide: x = 2 sqrt2 lon cos(t) / pi, y = sqrt2 sin(t), 2t + sin 2t = pi sin(lat).
        const double X = (x + 0.5 - map_w / 2.0) / (map_w / 2.0) * 2.0 * std::sqrt(2.0);
        const double Y = (map_h / 2.0 - y - 0.5) / (map_h / 2.0) * std::sqrt(2.0);
        if (X * X / 8.0 + Y * Y / 2.0 > 1.0) return false;
        const double t = std::asin(std::clamp(Y / std::sqrt(2.0), -1.0, 1.0));
        *lat = std::asin(std::clamp((2 * t + std::sin(2 * t)) / kPi, -1.0, 1.0));
        const double c = std::cos(t);
        if (std::fabs(c) < 1e-12) return false;
        // Astronomical convention: RA increases to the left, shown 0-360 right to left.
        *lon = std::fmod(-kPi * X / (2.0 * std::sqrt(2.0) * c) + 2 * kPi, 2 * kPi);
        return true;
      },
      value, region, vmin, vmax, colour);
  // Graticule every 30 deg in Dec and 60 deg in RA, labelled (RA under the map, Dec at the left limb).
  auto to_px = [&](double lon, double lat, double* px, double* py) {
    const MollweideXY p = mollweide_xy(lon, lat);
    *px = margin + (p.x / (2.0 * std::sqrt(2.0))) * (map_w / 2.0) + map_w / 2.0;
    *py = top + map_h / 2.0 - (p.y / std::sqrt(2.0)) * (map_h / 2.0);
  };
  cairo_set_source_rgba(s.cr, 1, 1, 1, 0.55);
  cairo_set_line_width(s.cr, 0.8);
  for (int dec = -60; dec <= 60; dec += 30) {
    for (int k = 0; k <= 360; ++k) {
      double px = 0, py = 0;
      // Just inside the limb at RA 180 so that the line does not wrap across the map.
      to_px(kPi + 1e-6 + (2 * kPi - 2e-6) * k / 360.0, dec * kPi / 180.0, &px, &py);
      k == 0 ? cairo_move_to(s.cr, px, py) : cairo_line_to(s.cr, px, py);
    }
    cairo_stroke(s.cr);
  }
  for (int ra = 0; ra < 360; ra += 60) {
    for (int k = 0; k <= 180; ++k) {
      double px = 0, py = 0;
      to_px(ra * kPi / 180.0, (-90.0 + k) * kPi / 180.0, &px, &py);
      k == 0 ? cairo_move_to(s.cr, px, py) : cairo_line_to(s.cr, px, py);
    }
    cairo_stroke(s.cr);
  }
  // RA labels in a row under the map, each under its meridian's crossing of the equator.
  const double ra_row = top + map_h + 14;
  for (int ra = 0; ra < 360; ra += 60) {
    double px = 0, py = 0;
    to_px(ra == 0 ? 0.0 : ra * kPi / 180.0, 0.0, &px, &py);
    text(s.cr, px, ra_row, fmt::format("{}\u00b0", ra), 10, 0.5);
  }
  text(s.cr, width - margin, ra_row, "RA", 10, 1.0);
  for (int dec = -60; dec <= 60; dec += 30) {
    double px = 0, py = 0;
    to_px(kPi - 1e-6, dec * kPi / 180.0, &px, &py);
    text(s.cr, px - 4, py + 4, fmt::format("{:+d}\u00b0", dec), 10, 1.0);
  }
  text(s.cr, margin, top + map_h - 4, "RA increases to the left; Dec at the limb", 9);
  text(s.cr, width / 2.0, 20, title, 14, 0.5);
  colour_bar(s.cr, width * 0.2, top + map_h + 30, width * 0.6, 14, vmin, vmax, unit, colour);
  s.save();
}

double graticule_step_deg(double span_deg) {
  // Round steps, the first that leaves at most six lines across the span.
  for (double step : {0.25, 0.5, 1.0, 2.0, 5.0, 10.0, 15.0, 30.0})
    if (span_deg / step <= 6.0) return step;
  return 60.0;
}

void zoom_map(const std::string& path, const std::string& title, const std::string& unit,
              const std::function<double(double, double)>& value,
              const std::function<int(double, double)>& region, double vmin, double vmax,
              const ZoomView& view, int width, Rgb (*colour)(double)) {
  if (!(view.half_width_deg > 0.0 && view.half_width_deg < 80.0))
    throw Error(fmt::format("zoom_map: half width {} deg out of (0, 80)", view.half_width_deg));
  const int margin_l = 64, margin_r = 24, map_w = width - margin_l - margin_r, map_h = map_w;
  const int height = map_h + 130;
  const double top = 30;
  const double a0 = view.ra0_rad, d0 = view.dec0_rad, sd0 = std::sin(d0), cd0 = std::cos(d0);
  // Plane coordinates at the edge: tan of the half width (gnomonic: straight great circles).
  const double edge = std::tan(view.half_width_deg * kPi / 180.0);
  Surface s(path, width, height);
  paint_sky(
      s, width, height, margin_l, static_cast<int>(top), map_w, map_h,
      [&](int x, int y, double* lon, double* lat) {
        // East (RA increasing) to the left, north up.
        const double xi = -((x + 0.5) / map_w * 2.0 - 1.0) * edge;
        const double eta = (1.0 - (y + 0.5) / map_h * 2.0) * edge;
        const double rho = std::hypot(xi, eta), c = std::atan(rho);
        const double sc = std::sin(c), cc = std::cos(c);
        *lat = rho == 0.0 ? d0 : std::asin(std::clamp(cc * sd0 + eta * sc * cd0 / rho, -1.0, 1.0));
        const double l = rho == 0.0 ? a0 : a0 + std::atan2(xi * sc, rho * cd0 * cc - eta * sd0 * sc);
        *lon = std::fmod(std::fmod(l, 2 * kPi) + 2 * kPi, 2 * kPi);
        return true;
      },
      value, region, vmin, vmax, colour);
  // The graticule: (ra, dec) to the canvas, false behind the tangent point's hemisphere.
  auto to_px = [&](double ra, double dec, double* px, double* py) {
    const double cosc = sd0 * std::sin(dec) + cd0 * std::cos(dec) * std::cos(ra - a0);
    if (cosc <= 1e-6) return false;
    const double xi = std::cos(dec) * std::sin(ra - a0) / cosc;
    const double eta = (cd0 * std::sin(dec) - sd0 * std::cos(dec) * std::cos(ra - a0)) / cosc;
    *px = margin_l + (1.0 - xi / edge) * 0.5 * map_w;
    *py = top + (1.0 - eta / edge) * 0.5 * map_h;
    return true;
  };
  const double step = view.step_deg, deg = kPi / 180.0;
  const double half = view.half_width_deg;
  // RA lines are spaced by step / cos(dec0) in RA, so that they stand about step apart on the sky.
  const double cosd = std::max(0.05, std::cos(d0));
  const double ra_step = graticule_step_deg(2.0 * half / cosd);
  const double dec_lo = std::max(-90.0, d0 / deg - 1.5 * half),
               dec_hi = std::min(90.0, d0 / deg + 1.5 * half);
  const bool pole = d0 / deg + 1.5 * half >= 90.0 || d0 / deg - 1.5 * half <= -90.0;
  const double ra_span = pole ? 360.0 : std::min(360.0, 3.0 * half / cosd);
  cairo_save(s.cr);
  cairo_rectangle(s.cr, margin_l, top, map_w, map_h);
  cairo_clip(s.cr);
  cairo_set_source_rgba(s.cr, 1, 1, 1, 0.55);
  cairo_set_line_width(s.cr, 0.8);
  struct Label {
    double x, y;
    std::string text;
  };
  std::vector<Label> dec_labels, ra_labels;
  for (double dec = std::ceil(dec_lo / step) * step; dec <= dec_hi + 1e-9; dec += step) {
    if (std::fabs(dec) >= 90.0 - 1e-9) continue;
    bool down = false;
    double best_x = INFINITY, best_y = 0;
    for (int k = 0; k <= 720; ++k) {
      double px = 0, py = 0;
      const double ra = a0 + (-0.5 + k / 720.0) * ra_span * deg;
      if (!to_px(ra, dec * deg, &px, &py)) {
        down = false;
        continue;
      }
      down ? cairo_line_to(s.cr, px, py) : cairo_move_to(s.cr, px, py);
      down = true;
      if (px >= margin_l && py >= top && py <= top + map_h && px < best_x) {
        best_x = px;
        best_y = py;
      }
    }
    cairo_stroke(s.cr);
    if (std::isfinite(best_x) && best_x < margin_l + 2.0)
      dec_labels.push_back({best_x, best_y, fmt::format("{:+g}\u00b0", dec)});
  }
  const double ra0_deg = a0 / deg;
  for (double ra = std::ceil((ra0_deg - ra_span / 2) / ra_step) * ra_step; ra <= ra0_deg + ra_span / 2 + 1e-9;
       ra += ra_step) {
    bool down = false;
    double best_y = -INFINITY, best_x = 0;
    for (int k = 0; k <= 360; ++k) {
      double px = 0, py = 0;
      const double dec = dec_lo + (dec_hi - dec_lo) * k / 360.0;
      if (!to_px(ra * deg, dec * deg, &px, &py)) {
        down = false;
        continue;
      }
      down ? cairo_line_to(s.cr, px, py) : cairo_move_to(s.cr, px, py);
      down = true;
      if (px >= margin_l && px <= margin_l + map_w && py <= top + map_h && py > best_y) {
        best_y = py;
        best_x = px;
      }
    }
    cairo_stroke(s.cr);
    if (std::isfinite(best_y) && best_y > top + map_h - 2.0)
      ra_labels.push_back(
          {best_x, best_y, fmt::format("{:g}\u00b0", std::fmod(std::fmod(ra, 360.0) + 360.0, 360.0))});
  }
  cairo_restore(s.cr);
  cairo_set_source_rgb(s.cr, 0.3, 0.3, 0.3);
  cairo_set_line_width(s.cr, 1);
  cairo_rectangle(s.cr, margin_l, top, map_w, map_h);
  cairo_stroke(s.cr);
  for (const Label& l : dec_labels) text(s.cr, margin_l - 4, l.y + 4, l.text, 10, 1.0);
  for (const Label& l : ra_labels) text(s.cr, l.x, top + map_h + 14, l.text, 10, 0.5);
  text(s.cr, width - margin_r, top + map_h + 28, "RA", 10, 1.0);
  text(s.cr, margin_l, top + map_h + 28,
       fmt::format("gnomonic, {:.1f}\u00b0 wide, centred on RA {:.2f}\u00b0 Dec {:+.2f}\u00b0; RA increases "
                   "to the left",
                   2.0 * half, ra0_deg, d0 / deg),
       9);
  text(s.cr, width / 2.0, 20, title, 14, 0.5);
  colour_bar(s.cr, width * 0.2, top + map_h + 40, width * 0.6, 14, vmin, vmax, unit, colour);
  s.save();
}

std::pair<double, double> data_range(const std::vector<Series>& series, double pad, double fallback_lo,
                                     double fallback_hi) {
  double lo = INFINITY, hi = -INFINITY;
  for (const Series& x : series)
    for (double v : x.values)
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
  if (!std::isfinite(lo)) return {fallback_lo, fallback_hi};
  if (!(hi > lo)) return {lo - 0.5, lo + 0.5};
  return {lo - pad * (hi - lo), hi + pad * (hi - lo)};
}

void histogram(const std::string& path, const std::string& title, const std::string& xlabel,
               const std::vector<Series>& series, double lo, double hi, int nbins, int width, int height,
               const std::string& ylabel, double weight) {
  Surface s(path, width, height);
  std::vector<std::vector<double>> h(series.size(), std::vector<double>(nbins, 0.0));
  double ymax = weight;
  bool below = false, above = false;
  for (std::size_t k = 0; k < series.size(); ++k) {
    for (double v : series[k].values) {
      if (!std::isfinite(v)) continue;
      below = below || v < lo;
      above = above || v > hi;
      // Nothing is dropped: the tails go into the end bins.
      h[k][std::clamp(static_cast<int>(std::floor((v - lo) / (hi - lo) * nbins)), 0, nbins - 1)] += weight;
    }
    for (double c : h[k]) ymax = std::max(ymax, c);
  }
  const Frame f = axes(s.cr, width, height, lo, hi, 0, ymax * 1.05, title, xlabel, ylabel);
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Rgb c = series_colour(k, series[k].label);
    cairo_set_source_rgb(s.cr, c.r, c.g, c.b);
    cairo_set_line_width(s.cr, 1.5);
    cairo_move_to(s.cr, f.px(lo), f.py(0));
    for (int i = 0; i < nbins; ++i) {
      const double x0 = lo + (hi - lo) * i / nbins, x1 = lo + (hi - lo) * (i + 1) / nbins;
      cairo_line_to(s.cr, f.px(x0), f.py(h[k][i]));
      cairo_line_to(s.cr, f.px(x1), f.py(h[k][i]));
    }
    cairo_line_to(s.cr, f.px(hi), f.py(0));
    cairo_stroke(s.cr);
    cairo_rectangle(s.cr, f.x0 + f.w - 90, f.y0 + 8 + 16 * k, 12, 10);
    cairo_fill(s.cr);
    text(s.cr, f.x0 + f.w - 72, f.y0 + 17 + 16 * k, series[k].label, 11);
  }
  if (below) text(s.cr, f.x0 + 4, f.y0 + f.h - 6, "\u2190 first bin holds the tail below", 9);
  if (above) text(s.cr, f.x0 + f.w - 4, f.y0 + f.h - 6, "last bin holds the tail above \u2192", 9, 1.0);
  s.save();
}

void xy_plot(const std::string& path, const std::string& title, const std::string& xlabel,
             const std::string& ylabel, const std::vector<double>& x, const std::vector<double>& y, int width,
             int height) {
  if (x.size() != y.size()) throw Error("xy_plot: x and y differ in length");
  Surface s(path, width, height);
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::isfinite(x[i]) && std::isfinite(y[i])) {
      xmin = std::min(xmin, x[i]);
      xmax = std::max(xmax, x[i]);
      ymin = std::min(ymin, y[i]);
      ymax = std::max(ymax, y[i]);
    }
  if (!(xmax > xmin)) {
    xmin = std::isfinite(xmin) ? xmin - 0.5 : 0.0;
    xmax = xmin + 1.0;
  }
  if (!(ymax > ymin)) {
    ymin = std::isfinite(ymin) ? ymin - 0.5 : 0.0;
    ymax = ymin + 1.0;
  }
  const double pad = 0.05 * (ymax - ymin);
  const Frame f = axes(s.cr, width, height, xmin, xmax, ymin - pad, ymax + pad, title, xlabel, ylabel);
  cairo_set_source_rgb(s.cr, 0.0, 0.45, 0.70);
  cairo_set_line_width(s.cr, 1.5);
  bool pen = false;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(std::isfinite(x[i]) && std::isfinite(y[i]))) {
      pen = false;
      continue;
    }
    if (pen)
      cairo_line_to(s.cr, f.px(x[i]), f.py(y[i]));
    else
      cairo_move_to(s.cr, f.px(x[i]), f.py(y[i]));
    pen = true;
  }
  cairo_stroke(s.cr);
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::isfinite(x[i]) && std::isfinite(y[i])) {
      cairo_arc(s.cr, f.px(x[i]), f.py(y[i]), 2.5, 0, 2 * 3.14159265358979);
      cairo_fill(s.cr);
    }
  s.save();
}

namespace {

// The range of the finite values of vs, padded by 8 percent (a unit range around a single value).
std::pair<double, double> padded_range(const std::vector<const std::vector<double>*>& vs) {
  double lo = INFINITY, hi = -INFINITY;
  for (const auto* v : vs)
    for (double x : *v)
      if (std::isfinite(x)) {
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
  if (!std::isfinite(lo)) return {0.0, 1.0};
  if (!(hi > lo))
    return {lo - 0.5 * std::max(1e-3, std::fabs(lo) * 1e-3), hi + 0.5 * std::max(1e-3, std::fabs(hi) * 1e-3)};
  const double pad = 0.08 * (hi - lo);
  return {lo - pad, hi + pad};
}

void legend_entry(cairo_t* cr, double x, double y, const Rgb& c, const std::string& label) {
  cairo_set_source_rgb(cr, c.r, c.g, c.b);
  cairo_rectangle(cr, x, y - 9, 12, 10);
  cairo_fill(cr);
  text(cr, x + 17, y, label, 11);
}

}  // namespace

void errorbar_plot(const std::string& path, const std::string& title, const std::string& ylabel,
                   const std::vector<std::string>& categories, const std::vector<ErrorSeries>& series,
                   const Series* reference, int width, int height) {
  Surface s(path, width, height);
  std::vector<const std::vector<double>*> all;
  for (const auto& e : series) {
    all.push_back(&e.lo);
    all.push_back(&e.hi);
    all.push_back(&e.mean);
  }
  if (reference) all.push_back(&reference->values);
  const auto [ymin, ymax] = padded_range(all);
  const double n = static_cast<double>(std::max<std::size_t>(1, categories.size()));
  const Frame f = axes(s.cr, width, height, 0.0, n, ymin, ymax, title, "", ylabel, false);
  for (std::size_t c = 0; c < categories.size(); ++c)
    text(s.cr, f.px(c + 0.5), f.y0 + f.h + 15, categories[c], 10, 0.5);
  const double slot =
      0.7 / static_cast<double>(std::max<std::size_t>(1, series.size() + (reference ? 1 : 0)));
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Rgb col = kSeriesColours[(k + 1) % 6];
    cairo_set_source_rgb(s.cr, col.r, col.g, col.b);
    cairo_set_line_width(s.cr, 1.5);
    const auto& e = series[k];
    for (std::size_t c = 0; c < categories.size() && c < e.mean.size(); ++c) {
      if (!std::isfinite(e.mean[c])) continue;
      const double x = f.px(c + 0.15 + slot * (k + 0.5));
      if (c < e.lo.size() && std::isfinite(e.lo[c]) && std::isfinite(e.hi[c])) {
        cairo_move_to(s.cr, x, f.py(e.lo[c]));
        cairo_line_to(s.cr, x, f.py(e.hi[c]));
        for (double yv : {e.lo[c], e.hi[c]}) {
          cairo_move_to(s.cr, x - 3, f.py(yv));
          cairo_line_to(s.cr, x + 3, f.py(yv));
        }
        cairo_stroke(s.cr);
      }
      cairo_arc(s.cr, x, f.py(e.mean[c]), 3.0, 0, 2 * kPi);
      cairo_fill(s.cr);
    }
    legend_entry(s.cr, f.x0 + 8 + 150.0 * k, f.y0 + 16, col, e.label);
  }
  if (reference) {
    cairo_set_source_rgb(s.cr, 0.1, 0.1, 0.1);
    cairo_set_line_width(s.cr, 1.2);
    const double k = static_cast<double>(series.size());
    for (std::size_t c = 0; c < categories.size() && c < reference->values.size(); ++c) {
      if (!std::isfinite(reference->values[c])) continue;
      const double x = f.px(c + 0.15 + slot * (k + 0.5)), y = f.py(reference->values[c]);
      cairo_move_to(s.cr, x, y - 4);
      cairo_line_to(s.cr, x + 4, y);
      cairo_line_to(s.cr, x, y + 4);
      cairo_line_to(s.cr, x - 4, y);
      cairo_close_path(s.cr);
      cairo_stroke(s.cr);
    }
    text(s.cr, f.x0 + 8 + 150.0 * k + 17, f.y0 + 16, reference->label + " (open diamonds)", 11);
  }
  s.save();
}

void strip_plot(const std::string& path, const std::string& title, const std::string& xlabel,
                const std::vector<Series>& series, double reference, const std::string& reference_label,
                int width) {
  const int height = 95 + 42 * static_cast<int>(std::max<std::size_t>(1, series.size()));
  Surface s(path, width, height);
  std::vector<const std::vector<double>*> all;
  for (const auto& e : series) all.push_back(&e.values);
  const std::vector<double> ref = {reference};
  all.push_back(&ref);
  const auto [xmin, xmax] = padded_range(all);
  const double rows = static_cast<double>(std::max<std::size_t>(1, series.size()));
  const Frame f = axes(s.cr, width, height, xmin, xmax, 0.0, rows, title, xlabel, "", true, false);
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Rgb col = kSeriesColours[(k + 1) % 6];
    const double yc = f.py(rows - k - 0.5);
    const auto& v = series[k].values;
    double sum = 0.0;
    int n = 0;
    cairo_set_source_rgba(s.cr, col.r, col.g, col.b, 0.75);
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!std::isfinite(v[i])) continue;
      // A fixed spread in y so that equal values stay visible (no random jitter: the figure is reproducible).
      const double dy = (static_cast<double>(i % 5) - 2.0) * 3.0;
      cairo_arc(s.cr, f.px(v[i]), yc + dy, 3.0, 0, 2 * kPi);
      cairo_fill(s.cr);
      sum += v[i];
      ++n;
    }
    if (n > 0) {
      cairo_set_source_rgb(s.cr, col.r, col.g, col.b);
      cairo_set_line_width(s.cr, 2.0);
      const double m = f.px(sum / n);
      cairo_move_to(s.cr, m, yc - 12);
      cairo_line_to(s.cr, m, yc + 12);
      cairo_stroke(s.cr);
    }
    text(s.cr, f.x0 + 6, yc - 12, series[k].label, 11);
  }
  if (std::isfinite(reference)) {
    const double dash[] = {4.0, 3.0};
    cairo_set_dash(s.cr, dash, 2, 0);
    cairo_set_source_rgb(s.cr, 0.1, 0.1, 0.1);
    cairo_set_line_width(s.cr, 1.0);
    cairo_move_to(s.cr, f.px(reference), f.y0);
    cairo_line_to(s.cr, f.px(reference), f.y0 + f.h);
    cairo_stroke(s.cr);
    cairo_set_dash(s.cr, nullptr, 0, 0);
    text(s.cr, f.px(reference) + 4, f.y0 + 12, reference_label, 10);
  }
  s.save();
}

Rgb diverging(double t) {
  // Blue - white - orange (the ends of Okabe-Ito's blue and vermillion): safe for colour-blind readers.
  t = std::clamp(t, 0.0, 1.0);
  const Rgb lo{0.00, 0.35, 0.65}, mid{0.97, 0.97, 0.97}, hi{0.80, 0.33, 0.00};
  const Rgb& a = t < 0.5 ? lo : mid;
  const Rgb& b = t < 0.5 ? mid : hi;
  const double f = t < 0.5 ? 2 * t : 2 * t - 1;
  return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)};
}

void night_plot(const std::string& path, const std::string& title, const std::vector<double>& visits,
                const std::vector<int>& status, int median_nights, int width, int height) {
  Surface s(path, width, height);
  double ymax = 1.0;
  for (double v : visits) ymax = std::max(ymax, v);
  const double n = static_cast<double>(std::max<std::size_t>(1, visits.size()));
  const Frame f = axes(s.cr, width, height, 0, n, 0, ymax * 1.1, title, "night", "visits");
  // Nights lost to weather (grey) and to downtime (scheduled light orange, unscheduled dark orange, of no
  // known kind in between) behind the bars.
  auto shade = [](int st) {
    return st == kNightWeather               ? Rgb{0.85, 0.85, 0.85}
           : st == kNightScheduledDowntime   ? Rgb{0.99, 0.85, 0.62}
           : st == kNightUnscheduledDowntime ? Rgb{0.93, 0.55, 0.25}
                                             : Rgb{0.97, 0.72, 0.45};
  };
  bool present[5] = {false, false, false, false, false};
  for (std::size_t i = 0; i < status.size() && i < visits.size(); ++i) {
    if (status[i] <= kNightObserved || status[i] > kNightUnscheduledDowntime) continue;
    present[status[i]] = true;
    const Rgb c = shade(status[i]);
    cairo_set_source_rgb(s.cr, c.r, c.g, c.b);
    cairo_rectangle(s.cr, f.px(static_cast<double>(i)), f.y0,
                    std::max(1.0, f.px(i + 1.0) - f.px(static_cast<double>(i))), f.h);
    cairo_fill(s.cr);
  }
  cairo_set_source_rgb(s.cr, 0.34, 0.71, 0.91);
  cairo_set_line_width(s.cr, 1);
  for (std::size_t i = 0; i < visits.size(); ++i) {
    cairo_move_to(s.cr, f.px(i + 0.5), f.py(0));
    cairo_line_to(s.cr, f.px(i + 0.5), f.py(visits[i]));
  }
  cairo_stroke(s.cr);
  // The running median over the observed nights of a centred window.
  const int half = std::max(1, median_nights / 2);
  cairo_set_source_rgb(s.cr, 0.0, 0.30, 0.55);
  cairo_set_line_width(s.cr, 2);
  bool pen = false;
  std::vector<double> w;
  for (std::size_t i = 0; i < visits.size(); ++i) {
    w.clear();
    for (long k = static_cast<long>(i) - half; k <= static_cast<long>(i) + half; ++k)
      if (k >= 0 && k < static_cast<long>(visits.size()) &&
          (k >= static_cast<long>(status.size()) || status[k] == 0))
        w.push_back(visits[k]);
    if (w.empty()) {
      pen = false;
      continue;
    }
    std::nth_element(w.begin(), w.begin() + w.size() / 2, w.end());
    const double y = f.py(w[w.size() / 2]);
    pen ? cairo_line_to(s.cr, f.px(i + 0.5), y) : cairo_move_to(s.cr, f.px(i + 0.5), y);
    pen = true;
  }
  cairo_stroke(s.cr);
  legend_entry(s.cr, f.x0 + 8, f.y0 + 16, {0.34, 0.71, 0.91}, "visits");
  legend_entry(s.cr, f.x0 + 78, f.y0 + 16, {0.0, 0.30, 0.55},
               fmt::format("running median ({} nights)", 2 * half + 1));
  double lx = f.x0 + 268;
  for (const auto& [st, label] :
       std::vector<std::pair<int, const char*>>{{kNightWeather, "weather"},
                                                {kNightScheduledDowntime, "scheduled downtime"},
                                                {kNightUnscheduledDowntime, "unscheduled downtime"},
                                                {kNightDowntime, "downtime"}}) {
    if (!present[st] && st != kNightWeather) continue;
    legend_entry(s.cr, lx, f.y0 + 16, shade(st), label);
    lx += st == kNightWeather ? 80 : 150;
  }
  s.save();
}

void gap_histogram(const std::string& path, const std::string& title, const std::vector<double>& edges_min,
                   const std::vector<long>& counts, double window_lo_min, double window_hi_min, int width,
                   int height) {
  Surface s(path, width, height);
  if (edges_min.size() < 2 || counts.size() + 1 < edges_min.size()) throw Error("gap_histogram: bad edges");
  const double x0 = std::log10(std::max(1e-3, edges_min.front())), x1 = std::log10(edges_min.back());
  long ymax = 1;
  for (long c : counts) ymax = std::max(ymax, c);
  const Frame f = axes(s.cr, width, height, x0, x1, 0, ymax * 1.1, title,
                       "gap between visits to a cell (minutes, log scale)", "pairs of visits", false);
  // The pair window behind the bars.
  cairo_set_source_rgba(s.cr, 0.0, 0.62, 0.45, 0.18);
  const double wa = f.px(std::clamp(std::log10(window_lo_min), x0, x1)),
               wb = f.px(std::clamp(std::log10(window_hi_min), x0, x1));
  cairo_rectangle(s.cr, wa, f.y0, wb - wa, f.h);
  cairo_fill(s.cr);
  text(s.cr, (wa + wb) / 2, f.y0 + 14, fmt::format("pair window {:g}-{:g} min", window_lo_min, window_hi_min),
       10, 0.5);
  cairo_set_source_rgb(s.cr, 0.0, 0.45, 0.70);
  for (std::size_t k = 0; k + 1 < edges_min.size() && k < counts.size(); ++k) {
    const double a = f.px(std::log10(std::max(1e-3, edges_min[k]))), b = f.px(std::log10(edges_min[k + 1]));
    cairo_rectangle(s.cr, a + 0.5, f.py(static_cast<double>(counts[k])), std::max(1.0, b - a - 1.0),
                    f.py(0) - f.py(static_cast<double>(counts[k])));
    cairo_fill(s.cr);
  }
  // Log-axis ticks at 1, 2, 5 x 10^k minutes.
  cairo_set_source_rgb(s.cr, 0.2, 0.2, 0.2);
  for (double dec = std::pow(10.0, std::floor(x0)); dec <= std::pow(10.0, x1) * 1.0001; dec *= 10.0)
    for (double m : {1.0, 2.0, 5.0}) {
      const double v = m * dec, lx = std::log10(v);
      if (lx < x0 - 1e-9 || lx > x1 + 1e-9) continue;
      cairo_move_to(s.cr, f.px(lx), f.y0 + f.h);
      cairo_line_to(s.cr, f.px(lx), f.y0 + f.h + 4);
      cairo_stroke(s.cr);
      text(s.cr, f.px(lx), f.y0 + f.h + 16, fmt::format("{:g}", v), 10, 0.5);
    }
  s.save();
}

}  // namespace fbsched::report
