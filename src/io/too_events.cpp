// Target-of-opportunity events from JSON (issue 26): every value checked and each problem named with the
// event's id, so that a bad event in a file of thousands is found from one line.
#include "fbsched/io/too_events.hpp"

#include <fmt/format.h>
#include <healpix_base.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>

#include "fbsched/astro/angles.hpp"
#include "fbsched/io/footprint_map.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::io {

namespace {

constexpr double kSkyDeg2 = 41252.96124941928;  // 4 pi sr in square degrees
constexpr double kMaxRadiusDeg = 30.0;          // the largest region a follow-up tiles (see below)

}  // namespace

CredibleRegion read_credible_region(const std::string& path, double credible) {
  const ProbabilityMap map = read_probability_map(path);
  const double total = std::accumulate(map.prob.begin(), map.prob.end(), 0.0);
  if (!(total > 0.0))
    throw Error(fmt::format("probability map {}: no pixel has a positive probability", path));
  std::vector<std::int64_t> order(map.prob.size());
  std::iota(order.begin(), order.end(), 0);
  // Highest probability first; ties by pixel index, so the region does not depend on the sort's algorithm.
  std::stable_sort(order.begin(), order.end(),
                   [&](std::int64_t a, std::int64_t b) { return map.prob[a] > map.prob[b]; });
  CredibleRegion r;
  r.nside = map.nside;
  double sum = 0.0;
  for (std::int64_t p : order) {
    if (sum >= credible * total || !(map.prob[p] > 0.0)) break;
    r.pixels.push_back(p);
    sum += map.prob[p];
  }
  r.area_deg2 = static_cast<double>(r.pixels.size()) * kSkyDeg2 / static_cast<double>(map.prob.size());
  const T_Healpix_Base<std::int64_t> base(map.nside, RING, SET_NSIDE);
  const pointing peak = base.pix2ang(r.pixels.front());
  r.peak_ra_deg = astro::rad2deg(peak.phi);
  r.peak_dec_deg = 90.0 - astro::rad2deg(peak.theta);
  return r;
}

scheduler::TooEvent parse_too_event(const nlohmann::json& e, const scheduler::TooParams& too,
                                    double start_mjd, const std::string& fallback_name) {
  const std::string who =
      e.is_object() && e.contains("id") && e["id"].is_string() ? e["id"].get<std::string>() : fallback_name;
  auto bad = [&](const std::string& why) { throw Error(fmt::format("event {:.40}: {}", who, why)); };
  if (!e.is_object()) bad("not an object");
  static const char* const kKeys[] = {"id",        "mjd",       "ra_deg",      "dec_deg",  "radius_deg",
                                      "map",       "credible",  "expiry_days", "sequence", "kind",
                                      "area_deg2", "map_nside", "map_pixels"};
  for (auto it = e.begin(); it != e.end(); ++it) {
    const std::string& key = it.key();  // (clang 14 cannot capture a structured binding)
    if (std::find_if(std::begin(kKeys), std::end(kKeys), [&](const char* k) { return key == k; }) ==
        std::end(kKeys))
      bad(fmt::format("unknown key '{:.40}'", key));
  }
  auto number = [&](const char* key, double lo, double hi, bool required, double fallback) {
    if (!e.contains(key)) {
      if (required) bad(fmt::format("no '{}'", key));
      return fallback;
    }
    if (!e[key].is_number()) bad(fmt::format("'{}' is not a number", key));
    const double v = e[key].get<double>();
    if (!(v >= lo && v <= hi)) bad(fmt::format("'{}' {} is not in [{}, {}]", key, v, lo, hi));
    return v;
  };
  scheduler::TooEvent ev;
  if (!e.contains("id") || !e["id"].is_string() || e["id"].get<std::string>().empty()) bad("no 'id'");
  ev.id = e["id"].get<std::string>();
  if (ev.id.size() > 64 || ev.id.find_first_of(" \t\n|\"\\") != std::string::npos ||
      std::any_of(ev.id.begin(), ev.id.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; }))
    bad("an id is at most 64 characters without spaces, quotes or control characters");
  if (too.event_of(ev.id) >= 0) bad("the id is given twice");
  ev.mjd = number("mjd", 0.0, 100000.0, true, 0.0);
  if (ev.mjd < start_mjd)
    bad(fmt::format("its alert, MJD {}, is before the survey's start, MJD {}", ev.mjd, start_mjd));
  ev.expiry_days = number("expiry_days", 1e-3, 365.0, false, 3.0);
  if (e.contains("map") || e.contains("map_pixels")) {
    if (e.contains("map") && (!e["map"].is_string() || e["map"].get<std::string>().empty()))
      bad("'map' is not a file name");
    if (e.contains("ra_deg") || e.contains("dec_deg") || e.contains("radius_deg"))
      bad("give either a map or a disc (ra_deg, dec_deg, radius_deg), not both");
    if (e.contains("map")) ev.map_path = e["map"].get<std::string>();
    ev.credible = number("credible", 0.01, 1.0, false, 0.9);
    CredibleRegion r;
    if (e.contains("map_pixels")) {
      // The region as a survey database keeps it (too_event_json), so that it outlives the map's file.
      r.nside = static_cast<int>(number("map_nside", 1, 8192, true, 0));
      if ((r.nside & (r.nside - 1)) != 0) bad("'map_nside' is not a power of two");
      const double npix = 12.0 * r.nside * r.nside;
      if (!e["map_pixels"].is_array() || e["map_pixels"].empty()) bad("'map_pixels' is not a list of pixels");
      for (const auto& p : e["map_pixels"]) {
        if (!p.is_number_integer() || p.get<double>() < 0.0 || p.get<double>() >= npix)
          bad(fmt::format("'map_pixels' holds {:.20}, not a pixel of an nside {} map", p.dump(), r.nside));
        r.pixels.push_back(p.get<std::int64_t>());
      }
      const T_Healpix_Base<std::int64_t> base(r.nside, RING, SET_NSIDE);
      const pointing peak = base.pix2ang(r.pixels.front());
      r.peak_ra_deg = astro::rad2deg(peak.phi);
      r.peak_dec_deg = 90.0 - astro::rad2deg(peak.theta);
      r.area_deg2 = static_cast<double>(r.pixels.size()) * kSkyDeg2 / npix;
    } else {
      if (e.contains("map_nside")) bad("'map_nside' goes with 'map_pixels'");
      try {
        r = read_credible_region(ev.map_path, ev.credible);
      } catch (const Error& x) {
        bad(x.what());
      }
    }
    ev.map_nside = r.nside;
    ev.map_pixels = std::move(r.pixels);
    ev.ra_deg = r.peak_ra_deg;
    ev.dec_deg = r.peak_dec_deg;
    ev.radius_deg = astro::rad2deg(std::acos(1.0 - r.area_deg2 / kSkyDeg2 * 2.0));  // a cap of that area
    const double cap_deg2 = kSkyDeg2 / 2.0 * (1.0 - std::cos(astro::deg2rad(kMaxRadiusDeg)));
    if (r.area_deg2 > cap_deg2)
      bad(
          fmt::format("its {:.0f} percent credible region is {:.0f} deg2, more than the {:.0f} deg2 of a "
                      "{} deg disc, the most a follow-up tiles",
                      100.0 * ev.credible, r.area_deg2, cap_deg2, kMaxRadiusDeg));
  } else {
    if (e.contains("credible")) bad("'credible' is for a map");
    ev.ra_deg = number("ra_deg", 0.0, 360.0, true, 0.0);
    if (ev.ra_deg >= 360.0) ev.ra_deg -= 360.0;
    ev.dec_deg = number("dec_deg", -90.0, 90.0, true, 0.0);
    // Up to 30 deg (2,800 deg2, over five times GW case E's 500 deg2): the greedy cover's cost grows with
    // the square of the disc's cells. 0: a point (rubin's neutrino alerts), one pointing.
    ev.radius_deg = number("radius_deg", 0.0, kMaxRadiusDeg, true, 0.0);
  }
  if (!e.contains("sequence") || !e["sequence"].is_string()) bad("no 'sequence'");
  const std::string seq = e["sequence"].get<std::string>();
  ev.sequence = -1;
  for (std::size_t q = 0; q < too.sequences.size(); ++q)
    if (too.sequences[q].name == seq) ev.sequence = static_cast<int>(q);
  if (ev.sequence < 0) bad(fmt::format("unknown sequence '{:.40}' (not in too.sequences)", seq));
  if (e.contains("kind")) {
    if (!e["kind"].is_string() || e["kind"].get<std::string>().size() > 64) bad("'kind' is not a short text");
    ev.kind = e["kind"].get<std::string>();
  }
  return ev;
}

std::vector<scheduler::TooEvent> parse_too_events(const std::string& path, const scheduler::TooParams& too,
                                                  double start_mjd) {
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("cannot read {}", path));
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{} is not JSON ({})", path, e.what()));
  }
  if (!j.is_array()) throw Error(fmt::format("{} must hold a list of events", path));
  if (j.size() > 100000) throw Error(fmt::format("{} holds {} events, more than 100000", path, j.size()));
  scheduler::TooParams seen = too;
  seen.events.clear();
  for (std::size_t k = 0; k < j.size(); ++k) {
    try {
      seen.events.push_back(parse_too_event(j[k], seen, start_mjd, fmt::format("#{}", k)));
    } catch (const Error& e) {
      throw Error(fmt::format("{}: {}", path, e.what()));
    }
  }
  return std::move(seen.events);
}

nlohmann::json too_event_json(const scheduler::TooEvent& e, const scheduler::TooParams& too) {
  nlohmann::json j = {{"id", e.id}, {"mjd", e.mjd}, {"expiry_days", e.expiry_days}};
  if (e.map_nside > 0) {
    if (!e.map_path.empty()) j["map"] = e.map_path;
    j["credible"] = e.credible;
    j["map_nside"] = e.map_nside;
    j["map_pixels"] = e.map_pixels;
  } else {
    j["ra_deg"] = e.ra_deg;
    j["dec_deg"] = e.dec_deg;
    j["radius_deg"] = e.radius_deg;
  }
  j["sequence"] = too.sequences.at(e.sequence).name;
  if (!e.kind.empty()) j["kind"] = e.kind;
  return j;
}

}  // namespace fbsched::io
