#include "fbsched/io/footprint_map.hpp"

#include <fitshandle.h>
#include <fmt/format.h>
#include <healpix_map.h>
#include <healpix_map_fitsio.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fbsched/util/csv.hpp"
#include "fbsched/util/error.hpp"
#include "fbsched/util/files.hpp"
#include "fbsched/util/limits.hpp"

namespace fbsched::io {
namespace {

bool is_fits(const std::string& path) {
  for (const char* ext : {".fits", ".fit", ".fits.gz", ".FITS", ".fts"})
    if (path.size() >= std::char_traits<char>::length(ext) &&
        path.compare(path.size() - std::char_traits<char>::length(ext), std::string::npos, ext) == 0)
      return true;
  return false;
}

// nside from a pixel count (12 nside^2, nside a power of two up to 8192), or 0.
int nside_of(std::size_t npix) {
  for (int nside = 1; nside <= 8192; nside *= 2)
    if (12ull * static_cast<std::size_t>(nside) * static_cast<std::size_t>(nside) == npix) return nside;
  return 0;
}

// HEALPix C++ and cfitsio write their diagnostics to stderr before they throw; while they run, stderr goes to
// a scratch file, so that a failure is one line (with cfitsio's reason in it) and a success prints nothing.
class CapturedStderr {
 public:
  CapturedStderr() {
    std::fflush(stderr);
    file_ = std::tmpfile();
    saved_ = dup(2);
    if (file_ != nullptr && saved_ >= 0) dup2(fileno(file_), 2);
  }
  ~CapturedStderr() {
    restore();
    if (file_ != nullptr) std::fclose(file_);
  }
  CapturedStderr(const CapturedStderr&) = delete;
  CapturedStderr& operator=(const CapturedStderr&) = delete;
  // What was written, as one line (the lines that say why, joined).
  std::string reason() {
    restore();
    if (file_ == nullptr) return "";
    std::rewind(file_);
    std::string text, line;
    char buf[512];
    while (std::fgets(buf, sizeof buf, file_) != nullptr) {
      line = buf;
      while (!line.empty() && (line.back() == '\n' || line.back() == ' ')) line.pop_back();
      if (line.empty() || line.rfind("Error encountered at", 0) == 0 || line.rfind("(function", 0) == 0 ||
          line.find('/') != std::string::npos)
        continue;
      if (!text.empty()) text += "; ";
      text += line;
      if (text.size() > 200) break;
    }
    return text;
  }

 private:
  void restore() {
    if (saved_ >= 0) {
      std::fflush(stderr);
      dup2(saved_, 2);
      close(saved_);
      saved_ = -1;
    }
  }
  std::FILE* file_ = nullptr;
  int saved_ = -1;
};

sky::WeightMap read_fits(const std::string& path, const sky::BandNames& names) {
  sky::WeightMap m;
  m.band_names = names;
  m.source = path;
  CapturedStderr quiet;
  try {
    fitshandle in;
    in.open(path);
    in.goto_hdu(2);
    if (in.ncols() < sky::kNumBands)
      throw Error(
          fmt::format("footprint map {}: {} columns, expected one per band slot ({}, then any absent slots)",
                      path, in.ncols(), names.list(" ")));
    for (int b = 0; b < sky::kNumBands; ++b) {
      Healpix_Map<double> map;
      read_Healpix_map_from_fits(in, map, b + 1);
      if (map.Scheme() == NEST) map.swap_scheme();
      if (b == 0) m.nside = map.Nside();
      if (map.Nside() != m.nside)
        throw Error(fmt::format("footprint map {}: columns of different nside", path));
      const arr<double>& v = map.Map();
      m.weights[b].assign(&v[0], &v[0] + v.size());
    }
  } catch (const PlanckError& e) {
    std::string why = quiet.reason();
    if (why.empty()) why = e.what();
    for (char& c : why)
      if (c == '\n') c = ' ';
    throw Error(fmt::format("footprint map {}: not a readable HEALPix FITS table ({})", path, why));
  }
  // HEALPix's "unseen" (-1.6375e30) marks a pixel outside the map: outside the footprint.
  for (auto& band : m.weights)
    for (double& w : band)
      if (w <= -1e30) w = 0.0;
  return m;
}

sky::WeightMap read_csv_map(const std::string& path, const sky::BandNames& names) {
  const util::CsvTable t = util::read_csv(path);
  const int hpid = t.column("hpid");
  int col[sky::kNumBands];
  // A column per band of the telescope, by its name; an absent slot weighs nothing.
  for (int b = 0; b < sky::kNumBands; ++b) col[b] = names.present(b) ? t.column(names.str(b)) : -1;
  const int nside = nside_of(t.rows.size());
  if (nside == 0)
    throw Error(
        fmt::format("footprint map {}: {} rows is not a whole HEALPix map (12 nside^2 rows, one per "
                    "pixel, nside a power of two)",
                    path, t.rows.size()));
  sky::WeightMap m;
  m.source = path;
  m.nside = nside;
  m.band_names = names;
  for (auto& band : m.weights) band.assign(t.rows.size(), NAN);
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const double id = t.number(r, hpid);
    if (!(id >= 0.0 && id < static_cast<double>(t.rows.size()) && id == std::floor(id)))
      t.fail_row(r, fmt::format("hpid {} is not a pixel of an nside {} map", id, nside));
    const auto p = static_cast<std::size_t>(id);
    if (!std::isnan(m.weights[0][p])) t.fail_row(r, fmt::format("pixel {} given twice", p));
    for (int b = 0; b < sky::kNumBands; ++b) {
      const double w = col[b] < 0 ? 0.0 : t.number(r, col[b]);
      if (!(w >= 0.0 && std::isfinite(w)))
        t.fail_row(r, fmt::format("band {} weight {} is not a finite non-negative number", names.str(b), w));
      m.weights[b][p] = w;
    }
  }
  return m;
}

ProbabilityMap read_fits_probability(const std::string& path) {
  ProbabilityMap m;
  CapturedStderr quiet;
  try {
    fitshandle in;
    in.open(path);
    in.goto_hdu(2);
    Healpix_Map<double> map;
    read_Healpix_map_from_fits(in, map, 1);
    if (map.Scheme() == NEST) map.swap_scheme();
    m.nside = map.Nside();
    const arr<double>& v = map.Map();
    m.prob.assign(&v[0], &v[0] + v.size());
  } catch (const PlanckError& e) {
    std::string why = quiet.reason();
    if (why.empty()) why = e.what();
    for (char& c : why)
      if (c == '\n') c = ' ';
    throw Error(fmt::format("probability map {}: not a readable HEALPix FITS table ({})", path, why));
  }
  for (std::size_t p = 0; p < m.prob.size(); ++p) {
    double& w = m.prob[p];
    if (w <= -1e30) w = 0.0;  // HEALPix's "unseen"
    if (!(w >= 0.0 && std::isfinite(w)))
      throw Error(fmt::format("probability map {}: pixel {} has probability {}", path, p, w));
  }
  return m;
}

ProbabilityMap read_csv_probability(const std::string& path) {
  const util::CsvTable t = util::read_csv(path);
  const int hpid = t.column("hpid"), prob = t.column("prob");
  const int nside = nside_of(t.rows.size());
  if (nside == 0)
    throw Error(
        fmt::format("probability map {}: {} rows is not a whole HEALPix map (12 nside^2 rows, one per "
                    "pixel, nside a power of two)",
                    path, t.rows.size()));
  ProbabilityMap m;
  m.nside = nside;
  m.prob.assign(t.rows.size(), NAN);
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const double id = t.number(r, hpid);
    if (!(id >= 0.0 && id < static_cast<double>(t.rows.size()) && id == std::floor(id)))
      t.fail_row(r, fmt::format("hpid {} is not a pixel of an nside {} map", id, nside));
    const auto p = static_cast<std::size_t>(id);
    if (!std::isnan(m.prob[p])) t.fail_row(r, fmt::format("pixel {} given twice", p));
    const double w = t.number(r, prob);
    if (!(w >= 0.0 && std::isfinite(w)))
      t.fail_row(r, fmt::format("probability {} is not a finite non-negative number", w));
    m.prob[p] = w;
  }
  return m;
}

}  // namespace

ProbabilityMap read_probability_map(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw Error(fmt::format("probability map {}: no such file", path));
  ProbabilityMap m = is_fits(path) ? read_fits_probability(path) : read_csv_probability(path);
  if (m.prob.size() > limits::kMaxGridCells * 64)
    throw Error(fmt::format("probability map {}: nside {} is larger than this tool reads", path, m.nside));
  return m;
}

sky::WeightMap read_footprint_map(const std::string& path, const sky::BandNames& names) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw Error(fmt::format("footprint map {}: no such file", path));
  sky::WeightMap m = is_fits(path) ? read_fits(path, names) : read_csv_map(path, names);
  if (static_cast<std::size_t>(m.weights[0].size()) > limits::kMaxGridCells * 64)
    throw Error(fmt::format("footprint map {}: nside {} is larger than this tool reads", path, m.nside));
  return m;
}

void write_footprint_map(const std::string& path, const sky::Footprint& footprint, const sky::SkyGrid& grid,
                         const sky::BandNames& names) {
  if (!grid.is_healpix()) throw Error("a footprint map is written on a HEALPix grid (grid.type healpix)");
  {
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    std::error_code ec;
    if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
      throw Error(fmt::format("cannot write {}: no such directory {}", path, parent.string()));
  }
  const int n = grid.size();
  if (!is_fits(path)) {
    std::string text = "# fbsched footprint map: target weight per band, HEALPix RING order\nhpid";
    for (int b = 0; b < sky::kNumBands; ++b)
      if (names.present(b)) text += fmt::format(",{}", names[b]);
    text += "\n";
    for (int c = 0; c < n; ++c) {
      text += std::to_string(c);
      for (int b = 0; b < sky::kNumBands; ++b)
        if (names.present(b)) text += fmt::format(",{}", footprint.weight(c, static_cast<sky::Band>(b)));
      text += "\n";
    }
    util::write_file_atomically(path, text);
    return;
  }
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::string hidden = ".";  // built in steps: GCC 12 warns (-Wrestrict, falsely) on the one-line sum
  hidden += target.filename().string();
  hidden += ".tmp";
  const fs::path tmp = target.parent_path() / hidden;
  std::error_code ec;
  fs::remove(tmp, ec);
  CapturedStderr quiet;
  try {
    fitshandle out;
    out.create(tmp.string());
    const Healpix_Base base(grid.nside(), RING, SET_NSIDE);
    arr<std::string> columns(sky::kNumBands);
    for (int b = 0; b < sky::kNumBands; ++b)
      columns[b] = names.present(b) ? names.str(b) : std::string(1, sky::kBandNames[b]);
    prepare_Healpix_fitsmap(out, base, PLANCK_FLOAT64, columns);
    for (int b = 0; b < sky::kNumBands; ++b) {
      std::vector<double> v(n);
      for (int c = 0; c < n; ++c) v[c] = footprint.weight(c, static_cast<sky::Band>(b));
      out.write_column(b + 1, v);
    }
    out.close();
  } catch (const PlanckError& e) {
    fs::remove(tmp, ec);
    std::string why = quiet.reason();
    throw Error(fmt::format("cannot write {}: {}", path, why.empty() ? std::string(e.what()) : why));
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error(fmt::format("cannot write {}: {}", path, ec.message()));
  }
}

}  // namespace fbsched::io
