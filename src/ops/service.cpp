#include "fbsched/ops/service.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "fbsched/astro/angles.hpp"
#include "fbsched/astro/frame.hpp"
#include "fbsched/astro/time.hpp"
#include "fbsched/io/explain.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/io/run_info.hpp"
#include "fbsched/io/survey_so_far.hpp"
#include "fbsched/io/too_events.hpp"
#include "fbsched/ops/request.hpp"
#include "fbsched/sim/prenight.hpp"
#include "fbsched/sim/record_rules.hpp"
#include "fbsched/sky/depth.hpp"
#include "fbsched/util/files.hpp"
#include "fbsched/util/limits.hpp"

namespace fbsched::ops {
namespace {

using nlohmann::json;

json finite_or_null(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

json array_of(const std::vector<float>& v) {
  json a = json::array();
  for (float x : v) a.push_back(finite_or_null(x));
  return a;
}

// The same fields as `fbsched explain --json`, for a decision just made (visit: null, not yet observed).
json decision_explanation(const scheduler::Decision& d, const std::vector<float>& theta,
                          const scheduler::Scheduler& s, const sky::BandNames& names) {
  const scheduler::Explanation& x = d.explanation;
  json j;
  j["visit"] = nullptr;
  j["kind"] = scheduler::kind_name(d.kind);
  j["theta"] = array_of(theta);
  j["basis_functions"] = s.basis_function_names();
  json features = json::array();
  if (d.kind != scheduler::DecisionKind::deep_drilling)
    for (float f : x.chosen.features) features.push_back(finite_or_null(f));
  j["chosen"] = {{"cell", d.cell},
                 {"band", names.str(d.band)},
                 {"phi", array_of(x.chosen.phi)},
                 {"cost", x.chosen.cost},
                 {"features", features}};
  json cands = json::array();
  for (const scheduler::Candidate& c : x.candidates)
    cands.push_back(
        {{"cell", c.cell}, {"band", names.str(c.band)}, {"phi", array_of(c.phi)}, {"cost", c.cost}});
  j["candidates"] = cands;
  j["excluded"] = json::object();
  for (std::size_t k = 0; k < x.excluded.size() && k < s.constraint_names().size(); ++k)
    j["excluded"][s.constraint_names()[k]] = x.excluded[k];
  return j;
}

// Two reports' contents (canonical JSON objects): "" when equal, else the first field that differs.
std::string first_difference(const json& a, const json& b, const std::string& path = "") {
  if (a.is_object() && b.is_object()) {
    std::vector<std::string> keys;
    for (auto it = a.begin(); it != a.end(); ++it) keys.push_back(it.key());
    for (auto it = b.begin(); it != b.end(); ++it)
      if (!a.contains(it.key())) keys.push_back(it.key());
    std::sort(keys.begin(), keys.end());
    for (const std::string& k : keys) {
      const std::string p = path.empty() ? k : path + "." + k;
      if (!a.contains(k) || !b.contains(k)) return p;
      if (std::string d = first_difference(a[k], b[k], p); !d.empty()) return d;
    }
    return "";
  }
  if (a.is_number() && b.is_number()) return a.get<double>() == b.get<double>() ? "" : path;
  return a == b ? "" : path;
}

// A report under an id stored before: the same content is a retry ({"stored": false}); other content is a
// 409 naming the first field that differs (issue 23: the new content was dropped in silence). None: a new id.
std::optional<json> retry_answer(const io::OpsimDb& db, const std::string& client_id,
                                 const std::string& content) {
  const auto known = db.reported_visit(client_id);
  if (!known) return std::nullopt;
  {
    if (!known->content.empty()) {
      json old;
      try {
        old = json::parse(known->content);
      } catch (const json::exception&) {
        old = json();
      }
      if (const std::string d = first_difference(old, json::parse(content)); !d.empty())
        throw RequestError(409, fmt::format("field 'id': '{:.40}' was stored as visit {} with another "
                                            "content (field '{}' differs); a report's id names one visit",
                                            client_id, known->visit, d));
    }
    return json{{"observationId", known->visit}, {"stored", false}};
  }
}

// The pointing against the mount's limits at the visit's time (issue 23: a pointing below the horizon was
// stored with airmass inf, and the database then refused by every reader).
void check_pointing(const sim::VisitRow& row, const ReportedVisit& rv,
                    const observatory::ObservatoryParams& op) {
  if (!(row.alt_deg >= op.altitude_min_deg && row.alt_deg <= 90.0))
    throw RequestError(422,
                       fmt::format("field 'visit.fieldDec': (RA {:.4f}, Dec {:.4f}) is at altitude {:.2f} "
                                   "deg at MJD {:.6f}, below the mount's limit of {:g} deg",
                                   rv.ra_deg, rv.dec_deg, row.alt_deg, rv.mjd, op.altitude_min_deg));
}

// The row as every reader will read it: anything they would refuse is refused here, naming the field.
void check_readable(const sim::VisitRow& row) {
  try {
    sim::check_visit_row(row);
  } catch (const Error& e) {
    std::string what = e.what();
    const auto colon = what.find(':');
    if (what.rfind("column ", 0) == 0 && colon != std::string::npos)
      what = fmt::format("field 'visit.{}'{}", what.substr(7, colon - 7), what.substr(colon));
    throw RequestError(422, fmt::format("{} (the stored visit would not be readable)", what));
  }
}

}  // namespace

// A decision the service made but no longer remembers (it restarted): its id still gives the kind, cell and
// field (the explanation's values are not kept).
scheduler::Decision Service::decision_from_id(const ParsedDecisionId& id) const {
  scheduler::Decision d;
  d.cell = id.cell;
  d.band = id.band;
  d.dd_field = id.dd_field;
  d.kind = id.kind == "pair"                ? scheduler::DecisionKind::pair
           : id.kind == "deep_drilling"     ? scheduler::DecisionKind::deep_drilling
           : id.kind == "twilight_near_sun" ? scheduler::DecisionKind::twilight_near_sun
           : id.kind == "too"               ? scheduler::DecisionKind::too
                                            : scheduler::DecisionKind::survey;
  if (d.kind == scheduler::DecisionKind::too) {
    // A follow-up's id holds its event's index where a deep drilling one holds the field.
    d.too_event = id.dd_field;
    d.dd_field = -1;
    if (d.too_event < 0 || d.too_event >= static_cast<int>(sim_->scheduler().params().too.events.size()))
      throw RequestError(422, "field 'decision_id': names a target of opportunity this survey does not have");
  }
  if (d.cell < 0 || d.cell >= model_->grid.size() || d.dd_field < -1 ||
      d.dd_field >= model_->footprint.num_dd_fields())
    throw RequestError(422, "field 'decision_id': names a cell or field outside this survey");
  return d;
}

// "night:mjd:cell:band:kind:dd:check": everything the stored visit's explanation needs, and a check over it
// keyed by this survey's configuration and seed, so that an id this service did not make is refused, and one
// it made is recognised after a restart (when the decision itself is no longer remembered).
std::string Service::decision_id(int night, double mjd, const scheduler::Decision& d) const {
  const std::string body = fmt::format(
      "{}:{:.9f}:{}:{}:{}:{}", night, mjd, d.cell, model_->observatory.params().band_names[d.band],
      scheduler::kind_name(d.kind), d.kind == scheduler::DecisionKind::too ? d.too_event : d.dd_field);
  return body + ":" + util::fnv1a_hex(config_hash_ + std::to_string(seed_) + body).substr(0, 8);
}

std::optional<Service::ParsedDecisionId> Service::parse_decision_id(const std::string& id) const {
  std::vector<std::string> parts;
  for (std::size_t b = 0;;) {
    const std::size_t e = id.find(':', b);
    parts.push_back(id.substr(b, e == std::string::npos ? std::string::npos : e - b));
    if (e == std::string::npos) break;
    b = e + 1;
  }
  if (parts.size() != 7) return std::nullopt;
  const std::string body = id.substr(0, id.rfind(':'));
  if (util::fnv1a_hex(config_hash_ + std::to_string(seed_) + body).substr(0, 8) != parts[6])
    return std::nullopt;
  try {
    ParsedDecisionId p;
    p.night = std::stoi(parts[0]);
    p.mjd = std::stod(parts[1]);
    p.cell = std::stoi(parts[2]);
    if (parts[3].size() != 1 || model_->observatory.params().band_names.find(parts[3][0]) < 0)
      return std::nullopt;
    p.band = model_->observatory.params().band_names.index(parts[3][0]);
    p.kind = parts[4];
    p.dd_field = std::stoi(parts[5]);
    return p;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

Service::Service(const io::Config& config, std::uint64_t seed, const std::string& db_path, double start_mjd)
    : config_(config), seed_(seed), model_(io::SurveyModel::build(config)) {
  sim::SimParams sp = io::sim_params_from(config_);
  sp.prefetch = false;
  sim::RunOptions ro;
  ro.nights = limits::kMaxNights;
  ro.open_ended = true;
  ro.seed = seed;
  if (std::isfinite(start_mjd)) ro.start_mjd = start_mjd;
  start_mjd_ = std::isfinite(start_mjd) ? start_mjd : model_->start_mjd;
  io::SurveyOutputOptions o;
  o.nights = limits::kMaxNights;
  o.resume = true;  // an existing database is continued (refused if made with another configuration)
  o.keep_partial_night = true;
  o.place_now = true;
  const sim::SurveyRun::StoreFactory store = io::database_store(db_path, config_, *model_, seed, o);
  run_ = std::make_unique<sim::SurveyRun>(*model_, sp, ro, [&](sim::Simulator& s) {
    auto made = store(s);
    out_ = static_cast<io::SurveyOutput*>(made.get());  // database_store makes a SurveyOutput
    return made;
  });
  sim_ = &run_->simulator();
  ops_ = std::make_unique<sim::Operations>(*sim_);
  io::OpsimDb& db = out_->db();
  db.ensure_reports_table();
  next_night_row_ = db.last_night() + 1;
  const std::vector<sim::VisitRow> visits = db.visits();
  visits_ = static_cast<std::int64_t>(visits.size());
  if (!visits.empty()) last_visit_mjd_ = visits.back().mjd;
  config_hash_ = util::fnv1a_hex(config_.dump());
  // The configuration's targets of opportunity, with their outlooks, as a simulation stores them (the
  // service writes its nights itself, so its database gets them here, once).
  {
    const scheduler::TooParams& too = sim_->scheduler().params().too;
    std::set<std::string> stored;
    for (const sim::TooEventRow& r : db.too_events()) stored.insert(r.id);
    std::vector<sim::TooEventRow> rows;
    for (std::size_t k = 0; k < too.events.size(); ++k)
      if (too.events[k].source == "file" && !stored.count(too.events[k].id))
        rows.push_back(sim_->too_event_row(static_cast<int>(k), ""));
    if (!rows.empty()) db.write_too_events(rows);
  }
  started_ = std::chrono::steady_clock::now();
}

json Service::too(const json& request) {
  // A map file on the service's machine is not read on a client's word: a map comes as its credible
  // region's pixels (map_nside, map_pixels), or the region as a disc.
  if (request.is_object() && request.contains("map"))
    throw RequestError(
        422,
        "field 'map': the service takes a disc (ra_deg, dec_deg, radius_deg) or a map's credible "
        "region as map_nside and map_pixels, not a file name");
  std::lock_guard db_lock(db_mutex_);  // events are added under both locks (db, then state)
  const scheduler::TooParams& too = sim_->scheduler().params().too;
  scheduler::TooEvent ev;
  std::string definition;
  const int existing = request.is_object() && request.contains("id") && request["id"].is_string()
                           ? too.event_of(request["id"].get<std::string>())
                           : -1;
  try {
    scheduler::TooParams others = too;  // the id checked against the others only: a retry is told apart below
    if (existing >= 0) others.events.erase(others.events.begin() + existing);
    ev = io::parse_too_event(request, others, model_->start_mjd, "#0");
    ev.source = "service";
    definition = io::too_event_json(ev, too).dump();
  } catch (const Error& e) {
    throw RequestError(422, e.what());
  }
  if (existing >= 0) {
    // The same event again (a retry after a timeout) is stored once; another event under its id is refused.
    for (const sim::TooEventRow& r : out_->db().too_events())
      if (r.id == ev.id && r.definition == definition)
        return {{"id", ev.id},          {"stored", false},
                {"tiles", r.tiles},     {"visits_planned", r.visits_planned},
                {"outlook", r.outlook}, {"first_observable_mjd", finite_or_null(r.first_observable_mjd)}};
    throw RequestError(
        409, fmt::format("field 'id': event {:.40} is already known with another definition", ev.id));
  }
  sim::TooEventRow row;
  {
    std::lock_guard lock(state_mutex_);
    row = run_->add_too_event(std::move(ev), definition);  // into the scheduler and the database
  }
  return {{"id", row.id},
          {"stored", true},
          {"tiles", row.tiles},
          {"visits_planned", row.visits_planned},
          {"area_deg2", row.area_deg2},
          {"outlook", row.outlook},
          {"first_observable_mjd", finite_or_null(row.first_observable_mjd)}};
}

json Service::next(const json& request) {
  const Object req(request, "", model_->observatory.params().band_names);
  req.only({"mjd", "time", "telescope", "conditions"});
  const double mjd = req.time();
  const observatory::TelescopeState tel =
      req.object("telescope", true).telescope(sim_->loaded_for(sim_->night_of(mjd)));
  const sim::Measured measured = req.measured();
  json out;
  out["mjd"] = mjd;
  scheduler::Decision d;
  std::vector<float> theta;
  double fw = NAN, cl = NAN, t_start = NAN, valid_until = NAN;
  astro::AltAz target{};
  observatory::Slew s;
  bool answered = false;  // no visit: out holds the answer
  std::string too_id;     // a follow-up's event
  // The decision on the decision thread (see decision_thread.hpp), under the state lock with what reads the
  // feature state or the weather; the rest after.
  decisions_.run([&] {
    std::lock_guard lock(state_mutex_);
    if (mjd < last_visit_mjd_)
      throw RequestError(409, fmt::format("field 'mjd': MJD {:.6f} is before the latest reported visit (MJD "
                                          "{:.6f}): time runs one way",
                                          mjd, last_visit_mjd_));
    const sim::Moment mo = ops_->moment(mjd, measured);
    out["night"] = mo.night;
    if (!mo.observable) {
      out["visit"] = nullptr;
      out["reason"] = mo.why;
      out["retry_mjd"] = finite_or_null(mo.retry_mjd);
      answered = true;
      return;
    }
    double retry = NAN;
    try {
      d = ops_->decide_at(mjd, tel, measured, &retry, &valid_until);
    } catch (const RequestError&) {
      throw;
    } catch (const Error& e) {
      throw RequestError(409, e.what());
    }
    if (!d.ok()) {
      out["visit"] = nullptr;
      out["reason"] = d.why_none.empty() ? std::string("no feasible pair") : d.why_none;
      out["retry_mjd"] = finite_or_null(retry);
      answered = true;
      return;
    }
    const astro::Frame f = astro::make_frame(model_->site, mjd, model_->almanac.dut1_s);
    const astro::AltAz aa = astro::altaz_from_icrs(f, d.ra_rad, d.dec_rad);
    target = aa;
    s = model_->observatory.slew(tel, aa.alt_rad, aa.az_rad, d.band);
    t_start = mjd + (s.reachable() ? s.slew_s : 0.0) / 86400.0;
    const sim::VisitRow w = ops_->model_visit_weather(t_start, measured);
    fw = w.fwhm500;
    cl = w.cloud;
    theta = sim_->scheduler().theta();
    if (d.kind == scheduler::DecisionKind::too)
      too_id = sim_->scheduler().params().too.events[d.too_event].id;
  });
  if (answered) return out;
  const observatory::Observatory& obs = model_->observatory;
  // The expected visit: the models' conditions where and when the exposure would start.
  const sky::PointConditions pc = model_->conditions.at(t_start, d.ra_rad, d.dec_rad, fw, cl);
  const std::string id = decision_id(out["night"].get<int>(), mjd, d);
  json v;
  v["decision_id"] = id;
  v["kind"] = scheduler::kind_name(d.kind);
  v["cell"] = d.cell;
  v["band"] = model_->observatory.params().band_names.str(d.band);
  v["fieldRA"] = astro::rad2deg(d.ra_rad);
  v["fieldDec"] = astro::rad2deg(d.dec_rad);
  v["ra_rad"] = d.ra_rad;  // exact, for a client that computes with them
  v["dec_rad"] = d.dec_rad;
  // A visit with an exposure of its own (the twilight near-Sun survey's) says so.
  v["visitExposureTime"] = std::isnan(d.exposure_s) ? obs.exposure_time_s(d.band) : d.exposure_s;
  v["numExposures"] = std::isnan(d.exposure_s) ? obs.params().nexp[d.band] : 1;
  v["rotSkyPos"] =
      astro::rad2deg(observatory::Observatory::rot_sky_for_tel(tel.rot_tel_rad, pc.parallactic_rad));
  // For the operator (issue 28): where the telescope goes (at the decision's time, which the slew is computed
  // to), the rotator angle, and until when the answer holds (the next conditions snapshot).
  v["rotTelPos"] = astro::rad2deg(tel.rot_tel_rad);
  v["target_alt_deg"] = astro::rad2deg(target.alt_rad);
  v["target_az_deg"] = astro::rad2deg(target.az_rad);
  out["valid_until_mjd"] = finite_or_null(valid_until);
  out["valid_until"] = std::isfinite(valid_until) ? json(astro::format_iso(valid_until)) : json(nullptr);
  v["scheduler_note"] = d.kind == scheduler::DecisionKind::pair ? std::string("pair") : d.note;
  v["target_name"] = d.kind == scheduler::DecisionKind::deep_drilling
                         ? model_->footprint.dd_field(d.dd_field).name
                     : d.kind == scheduler::DecisionKind::too ? too_id
                                                              : "";
  v["dd_field"] = d.dd_field;
  v["expected_slew_s"] = s.reachable() ? json(s.slew_s) : json(nullptr);
  v["unreachable"] = s.reachable() ? json(nullptr) : json(observatory::reason_name(s.reason));
  double m5 = pc.m5[d.band];
  if (!std::isnan(d.exposure_s) && std::isfinite(m5)) {
    const sky::ConditionsParams& cp = model_->conditions.params();
    m5 = sky::m5_flat_sed(cp.bands[d.band], pc.sky_mag[d.band], pc.fwhm_eff_arcsec[d.band], pc.airmass,
                          d.exposure_s, 1, cp.cloud_extinction_mag_per_unit * pc.cloud);
  }
  v["expected_m5"] = finite_or_null(m5);
  v["expected_airmass"] = finite_or_null(pc.airmass);
  out["visit"] = v;
  out["explanation"] =
      decision_explanation(d, theta, sim_->scheduler(), model_->observatory.params().band_names);
  {
    std::lock_guard lock(recent_mutex_);
    recent_.push_back({id, d});
    if (recent_.size() > 256) recent_.pop_front();
  }
  return out;
}

json Service::observed(const json& request) {
  const Object req(request, "", model_->observatory.params().band_names);
  req.only({"id", "visit", "decision_id"});
  const std::string client_id = req.client_id();
  const Object vj = req.object("visit", true);
  const std::optional<std::string> decision_id = req.optional_text("decision_id", 200);
  const sim::Measured measured{};
  const ReportedVisit rv = vj.reported_visit();
  const int band = model_->observatory.params().band_names.index(rv.band);
  // A decision id must be one this service made (issue 23: "garbage" was accepted).
  std::optional<ParsedDecisionId> decided_id;
  if (decision_id) {
    decided_id = parse_decision_id(*decision_id);
    if (!decided_id)
      throw RequestError(422, fmt::format("field 'decision_id': '{:.40}' is not a decision id this service "
                                          "made (leave it out for a visit the scheduler did not choose)",
                                          *decision_id));
  }
  // The report's content, canonical (sorted keys), for telling a retry from another visit under the same id.
  const std::string content =
      json{{"visit", request.at("visit")}, {"decision_id", decision_id ? json(*decision_id) : json(nullptr)}}
          .dump(-1, ' ', false, json::error_handler_t::replace);

  std::lock_guard db_lock(db_mutex_);
  io::OpsimDb& db = out_->db();
  if (const auto answer = retry_answer(db, client_id, content)) return *answer;
  sim::VisitRow row;
  scheduler::Decision decided;
  bool have_decision = false;
  {
    std::lock_guard lock(state_mutex_);
    if (rv.mjd < last_visit_mjd_)
      throw RequestError(409,
                         fmt::format("field 'visit.observationStartMJD': MJD {:.6f} is before the latest "
                                     "reported visit (MJD {:.6f}): time runs one way",
                                     rv.mjd, last_visit_mjd_));
    const sim::Moment mo = ops_->moment(rv.mjd, sim::Measured{NAN, NAN, 1});
    if (const int latest = sim_->feature_state().night_index(); mo.night >= 0 && mo.night < latest)
      throw RequestError(409, fmt::format("field 'visit.observationStartMJD': MJD {:.6f} is in night {}, "
                                          "before night {}, the survey's latest: time runs one way",
                                          rv.mjd, mo.night, latest));
    if (mo.night < 0 || !std::isfinite(mo.night_start_mjd) || rv.mjd < mo.night_start_mjd - 1.0 / 24.0 ||
        rv.mjd > mo.night_end_mjd + 1.0 / 24.0)
      throw RequestError(422,
                         fmt::format("field 'visit.observationStartMJD': MJD {:.6f} is not within a night "
                                     "of the survey",
                                     rv.mjd));
    const observatory::BandMask loaded = sim_->loaded_for(mo.night);
    if (!observatory::has_band(loaded, band))
      throw RequestError(422, fmt::format("field 'visit.band': filter {} is not in the camera on night {}",
                                          rv.band, mo.night));
    row = ops_->model_visit(rv.mjd, rv.ra_deg, rv.dec_deg, band, measured);
    std::lock_guard recent_lock(recent_mutex_);
    if (decision_id)
      for (auto it = recent_.rbegin(); it != recent_.rend(); ++it)
        if (it->id == *decision_id && it->d.band == band) {
          decided = it->d;
          have_decision = true;
          break;
        }
  }
  check_pointing(row, rv, model_->observatory.params());
  // A remembered decision gives the explanation; a decision the service made but no longer remembers (it
  // restarted) still gives the kind, cell and field.
  if (!have_decision && decided_id && decided_id->band == band) {
    decided = decision_from_id(*decided_id);
    have_decision = true;
  }
  // What the scheduler chose, unless the telescope says otherwise.
  row.reason = have_decision ? scheduler::kind_name(decided.kind) : "observed";
  if (have_decision && decided.kind == scheduler::DecisionKind::deep_drilling && decided.dd_field >= 0) {
    row.program = "DD";
    row.note = decided.note;
    row.target_name = model_->footprint.dd_field(decided.dd_field).name;
  } else if (have_decision && decided.kind == scheduler::DecisionKind::pair) {
    row.note = "pair";
  } else if (have_decision && decided.kind == scheduler::DecisionKind::too) {
    // A follow-up of a target of opportunity names its event, as the simulator records it.
    const scheduler::TooParams& too = sim_->scheduler().params().too;  // added to under db_mutex_ only
    row.program = "ToO";
    row.note = decided.note;
    row.target_name = too.events[decided.too_event].id;
    row.reason = "too_" + too.sequences[too.events[decided.too_event].sequence].name;
  }
  rv.apply(row);
  row.id = db.next_visit_id();
  row.night = sim_->night_of(row.mjd);
  check_readable(row);
  sim::ExplanationRow e;
  e.id = row.id;
  if (have_decision) {
    e = sim::explanation_row(decided, row.id, model_->observatory.params().band_names);
  } else {
    e.kind = "observed";
    e.cell = model_->grid.cell_at(astro::deg2rad(row.ra_deg), astro::deg2rad(row.dec_deg));
    for (int k = 0; k < model_->footprint.num_dd_fields(); ++k)
      if (!row.target_name.empty() && model_->footprint.dd_field(k).name == row.target_name) e.dd_field = k;
    e.phi = e.features = e.excluded = "[]";
  }
  close_nights_before(row.night);
  db.write_reported(row, e, client_id, content);
  {
    std::lock_guard lock(state_mutex_);
    ops_->record_reported(row, e.cell, e.dd_field);
    last_visit_mjd_ = row.mjd;
    ++visits_;
  }
  return {{"observationId", row.id}, {"stored", true}, {"night", row.night}};
}

void Service::close_nights_before(int night) {
  io::OpsimDb& db = out_->db();
  for (; next_night_row_ < night; ++next_night_row_) {
    const int n = next_night_row_;
    const astro::NightTimes nt = sim_->night_times(n);
    sim::NightRow r;
    r.night = n;
    r.start_mjd = nt.evening_night_mjd;
    r.end_mjd = nt.morning_night_mjd;
    const auto [count, busy_s] = db.night_activity(n);
    r.visits = count;
    // The service knows when the telescope was busy, not when the dome was open: the visits' slew and
    // exposure time stand for the open time (a lower bound).
    r.open_s = busy_s;
    bool downtime = false;
    if (std::isfinite(r.start_mjd) && std::isfinite(r.end_mjd)) {
      // The simulator's weather is shared with the decisions: read under their lock (db, then state: the
      // order observed() takes them in).
      std::lock_guard lock(state_mutex_);
      downtime = ops_->moment(0.5 * (r.start_mjd + r.end_mjd), {}).downtime;
    }
    r.status = !(std::isfinite(r.start_mjd) && std::isfinite(r.end_mjd)) ? "no_night"
               : count > 0                                               ? "observed"
               : downtime                                                ? "downtime"
                                                                         : "cloudy";
    if (r.status == "no_night") r.start_mjd = r.end_mjd = NAN;
    db.begin();
    try {
      db.add_night(r);
      db.commit();
    } catch (...) {
      db.rollback();
      throw;
    }
  }
}

json Service::prenight(const std::string& night, int realisations) {
  if (realisations < 1 || realisations > 32)
    throw RequestError(422, fmt::format("field 'realisations': {} is not in [1, 32]", realisations));
  int index = 0;
  std::vector<sim::VisitRow> visits;
  std::vector<sim::ExplanationRow> explanations;
  std::vector<scheduler::TooEvent> received;
  {
    // The survey so far, as the database holds it (a forecast reads; it changes nothing).
    std::lock_guard db_lock(db_mutex_);
    try {
      index = sim::prenight_night(*sim_, model_->site, night);
    } catch (const Error& e) {
      throw RequestError(422, fmt::format("field 'night': {}", e.what()));
    }
    if (index < 0) throw RequestError(422, "field 'night': before the survey's first night");
    visits = out_->db().visits();
    explanations = out_->db().explanations();
    received = io::received_too_events(out_->db(), model_->scheduler.too);
  }
  sim::SimParams sp = io::sim_params_from(config_);
  sp.start_mjd = start_mjd_;
  sim::PrenightOptions o;
  o.night = index;
  for (int k = 1; k <= realisations; ++k) o.seeds.push_back(static_cast<std::uint64_t>(k));
  o.threads = 2;
  return sim::prenight_json(sim::prenight(*model_, sp, visits, explanations, received, o));
}

json Service::status() {
  json j;
  std::lock_guard lock(state_mutex_);
  j["night"] = sim_->feature_state().night_index();
  j["visits"] = visits_;
  j["theta"] = array_of(sim_->scheduler().theta());
  j["basis_functions"] = sim_->scheduler().basis_function_names();
  j["config_hash"] = config_hash_;
  j["seed"] = seed_;
  j["database"] = out_->path();
  j["survey_start_mjd"] = model_->start_mjd;
  j["last_visit_mjd"] = visits_ > 0 ? json(last_visit_mjd_) : json(nullptr);
  j["uptime_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  j["fbsched_version"] = FBSCHED_VERSION;
  // Tonight as an operator sees it (issue 28): the night of the latest report (or the first night), its
  // twilights, the filters loaded, each deep-drilling field's last night per band, the follow-ups.
  const int night = std::max(0, sim_->feature_state().night_index());
  const astro::NightTimes nt = sim_->night_times(night);
  auto iso = [](double mjd) { return std::isfinite(mjd) ? json(astro::format_iso(mjd)) : json(nullptr); };
  j["tonight"] = {{"night", night},
                  {"sunset", iso(nt.sunset_mjd)},
                  {"evening_twilight_12", iso(nt.evening_night_mjd)},
                  {"evening_twilight_18", iso(nt.evening_twilight18_mjd)},
                  {"morning_twilight_18", iso(nt.morning_twilight18_mjd)},
                  {"morning_twilight_12", iso(nt.morning_night_mjd)},
                  {"sunrise", iso(nt.sunrise_mjd)}};
  json loaded = json::array();
  const observatory::BandMask mask = sim_->loaded_for(night);
  for (int b = 0; b < sky::kNumBands; ++b)
    if (observatory::has_band(mask, b)) loaded.push_back(model_->observatory.params().band_names.str(b));
  j["tonight"]["filters_loaded"] = loaded;
  json dd = json::object();
  for (int k = 0; k < model_->footprint.num_dd_fields(); ++k) {
    json last = json::object();
    for (int b = 0; b < sky::kNumBands; ++b) {
      const int n = sim_->feature_state().dd_last_night(k, b);
      last[model_->observatory.params().band_names.str(b)] = n >= 0 ? json(n) : json(nullptr);
    }
    dd[model_->footprint.dd_field(k).name] = {{"last_night_by_band", last}};
  }
  j["deep_drilling"] = dd;
  const scheduler::TooParams& too = sim_->scheduler().params().too;
  json begun = json::array();
  for (std::size_t k = 0; k < too.events.size(); ++k)
    if (sim_->feature_state().too_begun(static_cast<int>(k))) begun.push_back(too.events[k].id);
  j["too_events"] = too.events.size();
  j["too_begun"] = begun;
  return j;
}

json Service::explain(std::int64_t visit) {
  std::lock_guard lock(db_mutex_);
  try {
    return io::explain_visit(out_->db(), visit);
  } catch (const Error& e) {
    throw RequestError(404, e.what());
  }
}

}  // namespace fbsched::ops
