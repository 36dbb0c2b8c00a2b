#include "fbsched/ops/request.hpp"

#include <fmt/format.h>

#include <cmath>

#include "fbsched/astro/angles.hpp"
#include "fbsched/astro/time.hpp"
#include "fbsched/ops/service.hpp"
#include "fbsched/sky/bands.hpp"

namespace fbsched::ops {

nlohmann::json parse_body(const std::string& text) {
  try {
    nlohmann::json j = nlohmann::json::parse(text);
    // The parser passes strings through unchecked; dumping checks their UTF-8 (text that is not would be
    // echoed in errors and stored in the database).
    (void)j.dump();
    return j;
  } catch (const nlohmann::json::exception& e) {
    // nlohmann's message starts with its own tag ("[json.exception.parse_error.101] parse error at ...").
    std::string what = e.what();
    if (const auto p = what.find("] "); p != std::string::npos) what = what.substr(p + 2);
    throw RequestError(400, fmt::format("malformed JSON: {}", what));
  }
}
namespace {

using nlohmann::json;

[[noreturn]] void bad(const std::string& field, const std::string& what) {
  throw RequestError(400, fmt::format("field '{}': {}", field, what));
}

const json& empty_object() {
  static const json e = json::object();
  return e;
}

std::string kind_of(const json& v) {
  switch (v.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::boolean:
      return "a boolean";
    case json::value_t::string:
      return "text";
    case json::value_t::array:
      return "a list";
    case json::value_t::object:
      return "an object";
    default:
      return "a number";
  }
}

int band_of(const std::string& field, const json& v, const sky::BandNames& names) {
  if (!v.is_string()) bad(field, fmt::format("expected a band ({}), got {}", names.list(), kind_of(v)));
  const std::string s = v.get<std::string>();
  if (s.size() != 1 || names.find(s[0]) < 0)
    bad(field, fmt::format("unknown band '{}' ({})", s.substr(0, 20), names.list()));
  return names.index(s[0]);
}

struct Column {
  const char* name;
  double sim::VisitRow::*member;
  double lo, hi;
  bool lo_open = false;  // the range excludes lo
};

// The OpSim columns a report may give (REFERENCE.md section 11), with their ranges.
const std::vector<Column>& columns() {
  using R = sim::VisitRow;
  static const std::vector<Column> c = {
      {"visitExposureTime", &R::exposure_s, 0.0, 3600.0, true},  // an exposure takes time
      {"visitTime", &R::visit_s, 0.0, 7200.0, true},
      {"fiveSigmaDepth", &R::m5, 0.0, 40.0},
      {"seeingFwhm500", &R::fwhm500, 0.0, 20.0},
      {"seeingFwhmEff", &R::fwhm_eff, 0.0, 20.0},
      {"seeingFwhmGeom", &R::fwhm_geom, 0.0, 20.0},
      {"skyBrightness", &R::sky_mag, 0.0, 40.0},
      {"airmass", &R::airmass, 1.0, 100.0},
      {"cloud", &R::cloud, 0.0, 1.0},
      {"rotSkyPos", &R::rot_sky_deg, -360.0, 360.0},
      {"rotTelPos", &R::rot_tel_deg, -360.0, 360.0},
      {"cummTelAz", &R::cum_tel_az_deg, -1080.0, 1080.0},
      {"altitude", &R::alt_deg, -90.0, 90.0},
      {"azimuth", &R::az_deg, 0.0, 360.0},
      {"paraAngle", &R::pa_deg, -360.0, 360.0},
      {"slewTime", &R::slew_s, 0.0, 86400.0},
      {"slewDistance", &R::slew_distance_deg, 0.0, 180.0},
      {"moonAlt", &R::moon_alt, -90.0, 90.0},
      {"sunAlt", &R::sun_alt, -90.0, 90.0},
      {"moonAz", &R::moon_az, 0.0, 360.0},
      {"sunAz", &R::sun_az, 0.0, 360.0},
      {"moonRA", &R::moon_ra, 0.0, 360.0},
      {"moonDec", &R::moon_dec, -90.0, 90.0},
      {"sunRA", &R::sun_ra, 0.0, 360.0},
      {"sunDec", &R::sun_dec, -90.0, 90.0},
      {"moonDistance", &R::moon_distance, 0.0, 180.0},
      {"solarElong", &R::solar_elong, 0.0, 180.0},
      {"moonPhase", &R::moon_phase, 0.0, 100.0},
      {"observationStartLST", &R::lst_deg, 0.0, 360.0},
  };
  return c;
}

const std::vector<std::pair<const char*, std::string sim::VisitRow::*>>& text_columns() {
  using R = sim::VisitRow;
  static const std::vector<std::pair<const char*, std::string R::*>> c = {{"scheduler_note", &R::note},
                                                                          {"target_name", &R::target_name},
                                                                          {"observation_reason", &R::reason},
                                                                          {"science_program", &R::program}};
  return c;
}

}  // namespace

void ReportedVisit::apply(sim::VisitRow& row) const {
  row.mjd = mjd;
  row.ra_deg = ra_deg;
  row.dec_deg = dec_deg;
  row.band = band;
  for (const auto& [m, v] : numbers) row.*m = v;
  if (nexp) row.nexp = *nexp;
  for (const auto& [m, v] : texts) row.*m = v;
}

Object::Object(const json& j, std::string path, sky::BandNames names)
    : j_(j), path_(std::move(path)), names_(names) {
  if (!j_.is_object())
    throw RequestError(400, path_.empty()
                                ? fmt::format("the body must be a JSON object, got {}", kind_of(j_))
                                : fmt::format("field '{}': expected an object, got {}", path_, kind_of(j_)));
}

std::string Object::field(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void Object::only(const std::vector<std::string>& allowed) const {
  for (auto it = j_.begin(); it != j_.end(); ++it)
    if (std::find(allowed.begin(), allowed.end(), it.key()) == allowed.end())
      bad(field(it.key()), "unknown field");
}

Object Object::object(const std::string& key, bool required) const {
  auto it = j_.find(key);
  if (it == j_.end() || it->is_null()) {
    if (required) bad(field(key), "required");
    return Object(empty_object(), field(key), names_);
  }
  return Object(*it, field(key), names_);
}

std::optional<double> Object::number(const std::string& key, double lo, double hi, bool lo_open,
                                     bool hi_open) const {
  auto it = j_.find(key);
  if (it == j_.end() || it->is_null()) return std::nullopt;
  if (!it->is_number()) bad(field(key), fmt::format("expected a number, got {}", kind_of(*it)));
  const double v = it->get<double>();
  const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  if (!ok)
    bad(field(key), fmt::format("{} is out of range {}{:g}, {:g}{}", v, lo_open ? "(" : "[", lo, hi,
                                hi_open ? ")" : "]"));
  return v;
}

double Object::time() const {
  const bool has_mjd = j_.contains("mjd") && !j_["mjd"].is_null();
  const bool has_time = j_.contains("time") && !j_["time"].is_null();
  if (has_mjd && has_time) bad(field("mjd"), "give mjd or time, not both");
  if (has_mjd) return *number("mjd", 0.0, 100000.0);
  if (!has_time) bad(field("mjd"), "required (or 'time', an ISO date)");
  const json& t = j_["time"];
  if (!t.is_string()) bad(field("time"), fmt::format("expected an ISO date, got {}", kind_of(t)));
  try {
    return astro::parse_time_mjd(t.get<std::string>());
  } catch (const Error& e) {
    bad(field("time"), e.what());
  }
}

observatory::TelescopeState Object::telescope(observatory::BandMask default_loaded) const {
  only({"alt_deg", "az_deg", "cum_az_deg", "rot_tel_deg", "alt_rad", "az_rad", "cum_az_rad", "rot_tel_rad",
        "band", "loaded"});
  observatory::TelescopeState t;
  // Degrees, or radians exactly (a client computing in radians keeps its values bit for bit).
  auto angle = [&](const char* deg, const char* rad, double lo, double hi, bool hi_open,
                   std::optional<double> fallback) {
    const auto r = number(rad, astro::deg2rad(lo), astro::deg2rad(hi), false, hi_open);
    const auto d = number(deg, lo, hi, false, hi_open);
    if (r && d) bad(field(deg), fmt::format("give {} or {}, not both", deg, rad));
    if (r) return *r;
    if (d) return astro::deg2rad(*d);
    if (fallback) return *fallback;
    bad(field(deg), "required");
  };
  t.alt_rad = angle("alt_deg", "alt_rad", -90.0, 90.0, false, std::nullopt);
  t.az_rad = angle("az_deg", "az_rad", 0.0, 360.0, true, std::nullopt);
  t.cumaz_rad = angle("cum_az_deg", "cum_az_rad", -1080.0, 1080.0, false, t.az_rad);
  t.rot_tel_rad = angle("rot_tel_deg", "rot_tel_rad", -360.0, 360.0, false, 0.0);
  t.band = observatory::kNoBand;
  if (j_.contains("band") && !j_["band"].is_null() && !(j_["band"].is_string() && j_["band"] == ""))
    t.band = band_of(field("band"), j_["band"], names_);
  t.loaded = default_loaded;
  if (j_.contains("loaded") && !j_["loaded"].is_null()) {
    const json& l = j_["loaded"];
    if (!l.is_string())
      bad(field("loaded"), fmt::format("expected bands such as \"{}\", got {}", names_.list(""), kind_of(l)));
    observatory::BandMask m = 0;
    for (char c : l.get<std::string>()) {
      const int b = band_of(field("loaded"), json(std::string(1, c)), names_);
      if (m & (1u << b)) bad(field("loaded"), fmt::format("band {} given twice", c));
      m = static_cast<observatory::BandMask>(m | (1u << b));
    }
    if (m == 0) bad(field("loaded"), "no filter loaded");
    t.loaded = m;
  }
  if (t.band != observatory::kNoBand && !(t.loaded & (1u << t.band)))
    bad(field("band"),
        fmt::format("band {} is in the beam but not among the loaded filters", names_[t.band]));
  return t;
}

sim::Measured Object::measured() const {
  sim::Measured m;
  const Object c = object("conditions", false);
  c.only({"fwhm500", "cloud", "dome_open"});
  if (auto v = c.number("fwhm500", 0.1, 10.0)) m.fwhm500_arcsec = *v;
  if (auto v = c.number("cloud", 0.0, 1.0)) m.cloud = *v;
  if (c.j_.contains("dome_open") && !c.j_["dome_open"].is_null()) {
    if (!c.j_["dome_open"].is_boolean())
      bad(c.field("dome_open"), fmt::format("expected true or false, got {}", kind_of(c.j_["dome_open"])));
    m.dome_open = c.j_["dome_open"].get<bool>() ? 1 : 0;
  }
  return m;
}

std::string Object::client_id() const {
  auto it = j_.find("id");
  if (it == j_.end() || it->is_null()) bad(field("id"), "required (the client's id of this report)");
  if (it->is_number_integer()) return std::to_string(it->get<long long>());
  if (!it->is_string()) bad(field("id"), fmt::format("expected text or an integer, got {}", kind_of(*it)));
  const std::string s = it->get<std::string>();
  if (s.empty() || s.size() > 200) bad(field("id"), "must be 1 to 200 characters");
  return s;
}

std::optional<std::string> Object::optional_text(const std::string& key, std::size_t max_length) const {
  auto it = j_.find(key);
  if (it == j_.end() || it->is_null()) return std::nullopt;
  if (!it->is_string()) bad(field(key), fmt::format("expected text, got {}", kind_of(*it)));
  const std::string s = it->get<std::string>();
  if (s.size() > max_length) bad(field(key), fmt::format("longer than {} characters", max_length));
  return s;
}

ReportedVisit Object::reported_visit() const {
  // observationId and night are the service's to assign (the database's next id, the survey's night of the
  // time): given, they would be ignored, so they are refused.
  for (const char* k : {"observationId", "night"})
    if (j_.contains(k)) bad(field(k), "assigned by the service; leave it out");
  std::vector<std::string> allowed = {
      "observationStartMJD", "mjd", "time", "fieldRA", "fieldDec", "band", "filter", "numExposures"};
  for (const Column& c : columns()) allowed.emplace_back(c.name);
  for (const auto& [n, m] : text_columns()) allowed.emplace_back(n);
  only(allowed);
  ReportedVisit v;
  const int given = (j_.contains("observationStartMJD") ? 1 : 0) + (j_.contains("mjd") ? 1 : 0) +
                    (j_.contains("time") ? 1 : 0);
  if (given > 1) bad(field("observationStartMJD"), "give one of observationStartMJD, mjd or time");
  if (j_.contains("observationStartMJD")) {
    v.mjd = *number("observationStartMJD", 0.0, 100000.0);
  } else {
    v.mjd = time();
  }
  const auto ra = number("fieldRA", 0.0, 360.0, false, true);
  if (!ra) bad(field("fieldRA"), "required");
  const auto dec = number("fieldDec", -90.0, 90.0);
  if (!dec) bad(field("fieldDec"), "required");
  v.ra_deg = *ra;
  v.dec_deg = *dec;
  const char* band_key = j_.contains("band") ? "band" : "filter";
  if (!j_.contains(band_key)) bad(field("band"), "required");
  v.band = names_[band_of(field(band_key), j_[band_key], names_)];
  if (j_.contains("band") && j_.contains("filter") &&
      band_of(field("filter"), j_["filter"], names_) != names_.index(v.band))
    bad(field("filter"), "differs from band");
  for (const Column& c : columns())
    if (auto x = number(c.name, c.lo, c.hi, c.lo_open)) v.numbers.emplace_back(c.member, *x);
  if (auto n = number("numExposures", 1.0, 1000.0)) {
    if (*n != std::floor(*n)) bad(field("numExposures"), "expected an integer");
    v.nexp = static_cast<int>(*n);
  }
  for (const auto& [n, m] : text_columns())
    if (auto t = optional_text(n, 200)) v.texts.emplace_back(m, *t);
  return v;
}

}  // namespace fbsched::ops
