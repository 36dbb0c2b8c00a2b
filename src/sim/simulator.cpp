#include "fbsched/sim/simulator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <future>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>

#include "fbsched/astro/angles.hpp"
#include "fbsched/astro/ephemeris.hpp"
#include "fbsched/astro/frame.hpp"
#include "fbsched/sim/record_rules.hpp"
#include "fbsched/sky/depth.hpp"
#include "fbsched/util/error.hpp"
#include "fbsched/util/idle_priority.hpp"
#include "fbsched/util/random.hpp"

namespace fbsched::sim {
namespace {

double deg(double rad) {
  return astro::rad2deg(rad);
}

}  // namespace

namespace {

// A JSON array of the floats exactly as nlohmann::json's dump() writes one (each number widened to double
// and written by its to_chars, shortest round-trip digits by Grisu2; null where not finite), without
// building the json value first: an explanation row holds two or three such arrays per visit, and building
// them cost a few percent of a decision's time (test Explanations.ArraysAreWrittenAsTheJsonLibraryWrites).
std::string json_array(const float* v, std::size_t n) {
  std::string out = "[";
  char buf[64];
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) out += ',';
    if (!std::isfinite(v[i])) {
      out += "null";
      continue;
    }
    const char* end = nlohmann::detail::to_chars(buf, buf + sizeof buf, static_cast<double>(v[i]));
    out.append(buf, static_cast<std::size_t>(end - buf));
  }
  out += ']';
  return out;
}

std::string json_array(const std::vector<int>& v) {
  std::string out = "[";
  char buf[16];
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i > 0) out += ',';
    const auto r = std::to_chars(buf, buf + sizeof buf, v[i]);
    out.append(buf, static_cast<std::size_t>(r.ptr - buf));
  }
  out += ']';
  return out;
}

nlohmann::json candidate_json(const scheduler::Candidate& c, const sky::BandNames& names) {
  nlohmann::json phi = nlohmann::json::array();
  for (float x : c.phi) phi.push_back(std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr));
  return {{"cell", c.cell}, {"band", names.str(c.band)}, {"phi", std::move(phi)}, {"cost", c.cost}};
}

}  // namespace

ExplanationRow explanation_row(const scheduler::Decision& d, std::int64_t visit_id,
                               const sky::BandNames& names, bool details) {
  ExplanationRow e;
  e.id = visit_id;
  e.kind = scheduler::kind_name(d.kind);
  e.cell = d.cell;
  e.dd_field = d.dd_field;
  e.cost = d.explanation.chosen.cost;
  if (details) {
    e.phi = json_array(d.explanation.chosen.phi.data(), d.explanation.chosen.phi.size());
    e.features = json_array(d.explanation.chosen.features.data(), d.explanation.chosen.features.size());
    e.excluded = json_array(d.explanation.excluded);
    if (!d.explanation.candidates.empty()) {
      nlohmann::json c = nlohmann::json::array();
      for (const scheduler::Candidate& x : d.explanation.candidates) c.push_back(candidate_json(x, names));
      e.candidates = c.dump();
    }
  }
  return e;
}

Simulator::Simulator(const sim::SurveyModel& model, std::uint64_t seed, SimParams params)
    : Simulator(model, seed, params, model.scheduler) {}

Simulator::Simulator(const sim::SurveyModel& model, std::uint64_t seed, SimParams params,
                     const scheduler::SchedulerParams& policy)
    : m_(model),
      seed_(seed),
      params_(params),
      almanac_(model.site, model.almanac),
      clock_(almanac_, std::isnan(params.start_mjd) ? model.start_mjd : params.start_mjd),
      weather_(model.weather, seed, model.site.local_noon_day_fraction()),
      scheduler_(
          model.grid, model.footprint, model.observatory,
          [&] {
            scheduler::SchedulerParams p = policy;
            p.explain_top_k = params.explain_top_k;
            if (p.rolling.enabled) {
              // Rolling seasons count from the survey's start and the Sun's RA then (rubin's sun_ra_start).
              p.rolling.mjd_start = std::isnan(params.start_mjd) ? model.start_mjd : params.start_mjd;
              p.rolling.sun_ra_start_rad =
                  astro::sun_position(
                      astro::make_frame(model.site, p.rolling.mjd_start, model.almanac.dut1_s))
                      .geo_ra_rad;
            }
            return p;
          }(),
          model.site.latitude_deg, model.m5_ref, seed),
      state_(model.grid.size(), model.m5_ref, model.footprint.num_dd_fields()) {
  // The footprint deficit's depth normalisation counts the footprint's survey pairs only.
  const scheduler::SchedulerModel& sm = scheduler_.model();
  std::vector<std::uint8_t> survey(static_cast<std::size_t>(model.grid.size()) * sky::kNumBands, 0);
  for (int b = 0; b < sky::kNumBands; ++b)
    for (int c = 0; c < model.grid.size(); ++c)
      survey[state_.pair(c, b)] = sm.weight[b][c] > 0.0f &&
                                  model.footprint.region_of(c) != sky::Footprint::kNone &&
                                  model.footprint.dd_of(c) == sky::Footprint::kNone;
  state_.set_survey_pairs(std::move(survey));
}

astro::NightTimes Simulator::night_times(int night) const {
  // An almanac night scans a day of ephemerides (milliseconds): each is computed once, by whichever asks
  // first (the service asks for the same few nights at every request; an ensemble's realisations share it).
  return *nights_->get(static_cast<double>(night), [&](astro::NightTimes& t) {
    t = almanac_.night_containing(clock_.window_start(night) + 0.01);
  });
}

void Simulator::replay(const std::vector<sim::VisitRow>& visits, const std::vector<sim::ExplanationRow>& ex) {
  if (visits.size() != ex.size()) throw Error("database: visits and explanations do not match");
  const sky::FieldOfView& fov = m_.observatory.params().fov;
  int night = -1;
  for (std::size_t i = 0; i < visits.size(); ++i) {
    const sim::VisitRow& v = visits[i];
    if (ex[i].id != v.id) throw Error("database: visits and explanations do not match");
    if (v.night != night) {
      night = v.night;
      state_.start_night(night, night_times(night).evening_night_mjd);
    }
    fov_.clear();
    fov.cells(m_.grid, astro::deg2rad(v.ra_deg), astro::deg2rad(v.dec_deg), astro::deg2rad(v.rot_sky_deg),
              fov_);
    state_.add_visit(v.mjd, m_.observatory.params().band_names.index(v.band), v.m5, fov_, ex[i].cell,
                     ex[i].dd_field,
                     ex[i].kind == scheduler::kind_name(scheduler::DecisionKind::twilight_near_sun));
    if (ex[i].kind == scheduler::kind_name(scheduler::DecisionKind::too)) {
      const int k = scheduler_.params().too.event_of(v.target_name);
      if (k < 0)
        throw Error(
            fmt::format("cannot resume: visit {} follows up event '{:.40}', which neither too.events nor the "
                        "survey's received events have",
                        v.id, v.target_name));
      state_.add_too_visit(k, ex[i].cell, m_.observatory.params().band_names.index(v.band), v.mjd);
    }
    next_id_ = v.id + 1;
  }
}

void fill_conditions(sim::VisitRow& v, const sky::PointConditions& pc, const astro::Frame& frame,
                     double ra_rad, double dec_rad, int band) {
  v.airmass = pc.airmass;
  v.fwhm500 = pc.fwhm500_arcsec;
  v.fwhm_eff = pc.fwhm_eff_arcsec[band];
  v.fwhm_geom = pc.fwhm_geom_arcsec[band];
  v.sky_mag = pc.sky_mag[band];
  v.m5 = pc.m5[band];
  v.alt_deg = deg(pc.alt_rad);
  v.az_deg = deg(pc.az_rad);
  v.pa_deg = deg(pc.parallactic_rad);
  v.cloud = pc.cloud;
  const astro::SunMoon& sm = pc.sun_moon;
  v.moon_alt = deg(sm.moon.alt_rad), v.sun_alt = deg(sm.sun.alt_rad);
  v.moon_az = deg(sm.moon.az_rad), v.sun_az = deg(sm.sun.az_rad);
  v.moon_ra = deg(sm.moon.ra_rad), v.moon_dec = deg(sm.moon.dec_rad);
  v.sun_ra = deg(sm.sun.ra_rad), v.sun_dec = deg(sm.sun.dec_rad);
  v.moon_distance = deg(pc.moon_sep_rad);
  v.solar_elong = deg(astro::separation(astro::unit_vector(ra_rad, dec_rad), sm.sun.icrs_unit));
  v.moon_phase = 100.0 * sm.illumination;
  v.lst_deg = deg(frame.last_rad);
}

NightResult Simulator::run_night(int night, double stop_mjd) {
  if (begin_night(night, stop_mjd)) {
    scheduler::Decision d;
    while (next_decision(d)) execute(d);
  }
  return end_night();
}

double Simulator::draw_rotator_rad(int night, int k) const {
  const double u = util::key_uniform(
      util::stream_key(seed_, util::Stream::kRotator, static_cast<std::int64_t>(night) * 4096 + k));
  return astro::deg2rad(params_.rotator_dither_min_deg +
                        u * (params_.rotator_dither_max_deg - params_.rotator_dither_min_deg));
}

bool Simulator::begin_night(int night, double stop_mjd) {
  if (night_.active) throw Error(fmt::format("night {} has not been ended", night_.r.row.night));
  if (night_.pending.valid()) night_.pending.get();
  night_ = Night{};
  night_.active = true;
  NightResult& r = night_.r;
  if (night_ahead_.valid()) night_ahead_.get();
  const astro::NightTimes nt = night_times(night);
  if (prefetching()) {
    // Tomorrow's almanac (a day of ephemerides, 2.7 ms) in the time a core would idle, on a thread of its
    // own. A failure is kept by the cache and reported when that night is asked for, as it would be
    // without this.
    night_ahead_ = std::async(std::launch::async, [this, night] {
      util::run_at_idle_priority();
      try {
        (void)night_times(night + 1);
      } catch (...) {
      }
    });
  }
  const double start = nt.evening_night_mjd, end = std::min(nt.morning_night_mjd, stop_mjd);
  r.row.night = night;
  r.row.start_mjd = start;
  r.row.end_mjd = end;
  r.row.status = "observed";
  outlook_too_events(night, r.too_events);
  night_.start = night_.t = night_.next_refresh = start;
  night_.end = end;
  night_.over = true;
  if (!(std::isfinite(start) && std::isfinite(end) && end > start)) {
    r.row.status = "no_night";
    return false;
  }
  state_.start_night(night, start);
  if (params_.rotator_dither != SimParams::RotatorDither::kNone)
    night_.rot_target_rad = draw_rotator_rad(night, night_.rot_draws++);
  if (const weather::DowntimeReason why = weather_.downtime(night); why != weather::DowntimeReason::kNone) {
    r.row.status = "downtime";
    r.row.downtime = weather::to_string(why);
    return false;
  }
  const observatory::Observatory& obs = m_.observatory;
  const observatory::BandMask loaded = loaded_for(night);
  // The night's first filter: the policy's choice unless configured (and loaded).
  const int band =
      observatory::has_band(loaded, params_.first_band) ? params_.first_band : observatory::kNoBand;
  night_.tel = obs.park(loaded, band);
  night_.over = false;
  return true;
}

observatory::BandMask Simulator::loaded_for(int night) const {
  // Filters are swapped in daytime, by the Moon's illumination at sunset.
  const astro::NightTimes nt = night_times(night);
  const double sunset = std::isfinite(nt.sunset_mjd) ? nt.sunset_mjd : nt.evening_night_mjd;
  if (!std::isfinite(sunset)) return m_.observatory.filters_for_illumination(0.0);
  const astro::SunMoon at_sunset = astro::sun_moon(astro::make_frame(m_.site, sunset, m_.almanac.dut1_s));
  return m_.observatory.filters_for_illumination(at_sunset.illumination);
}

void Simulator::refresh_conditions() {
  Night& n = night_;
  const double step = params_.conditions_step_min / 1440.0;
  const float airmass_limit = static_cast<float>(m_.scheduler.airmass_max);
  // Conditions on a fixed grid of times from the night's start, so the next snapshot can be computed on the
  // second core while this one is used (the results do not depend on the timing: weather is a function of
  // (seed, t) and compute() is const). Snapshot times by index, start + k step, so the prefetched one is
  // recognised exactly.
  const long long k = static_cast<long long>(std::floor((n.t - n.start) / step));
  const double tk = n.start + static_cast<double>(k) * step;
  if (n.have_cond && cur_->mjd == tk) return;
  if (cache_) {
    // Shared with the other simulations of these nights: computed once, by whichever asks first.
    const double fw = weather_.fwhm500_arcsec(tk), cl = weather_.cloud_fraction(tk);
    std::uint64_t id = 0;
    cached_ = cache_->get(
        tk,
        [&](sky::Conditions& c) {
          m_.conditions.compute(tk, fw, cl, c, airmass_limit);
          // The per-cell sky brightness is for display; the scheduler reads m5. A third less memory for a
          // training population's snapshots.
          for (auto& v : c.sky_mag) std::vector<float>().swap(v);
        },
        &id);
    cur_ = cached_.get();
    snapshot_id_ = id;
  } else if (sky_cache_) {
    const auto sky =
        sky_cache_->get(tk, [&](sky::SkySnapshot& c) { m_.conditions.compute_sky(tk, c, airmass_limit); });
    m_.conditions.apply_weather(*sky, weather_.fwhm500_arcsec(tk), weather_.cloud_fraction(tk), cond_);
    cur_ = &cond_;
    ++snapshot_id_;
  } else {
    if (n.pending.valid() && n.pending_t == tk) {
      // Waiting for it: the scheduler's part, if not begun, is left to the first decision here.
      waiting_for_next_.store(true, std::memory_order_relaxed);
      n.pending.get();
      std::swap(cond_, next_cond_);
      scheduler_.adopt_snapshot(next_snapshot_);
    } else {
      if (n.pending.valid()) n.pending.get();
      m_.conditions.compute(tk, weather_.fwhm500_arcsec(tk), weather_.cloud_fraction(tk), cond_,
                            airmass_limit);
    }
    cur_ = &cond_;
    ++snapshot_id_;
  }
  n.have_cond = true;
  n.next_refresh = n.start + static_cast<double>(k + 1) * step;
  if (prefetching() && n.next_refresh < n.end) {
    n.pending_t = n.next_refresh;
    const double fw = weather_.fwhm500_arcsec(n.pending_t), cl = weather_.cloud_fraction(n.pending_t);
    // The scheduler's work on that snapshot alone goes with it, for the telescope as it is now (were the
    // filters to change before then, the first decision of the snapshot would redo it).
    const scheduler::DecisionInput next{&next_cond_, &state_, n.tel,           n.pending_t,
                                        n.end,       true,    snapshot_id_ + 1};
    // When this core is already waiting for the conditions, the scheduler's part is left to it (the first
    // decision of the snapshot computes the same): this core is the busier one.
    waiting_for_next_.store(false, std::memory_order_relaxed);
    if (!snapshot_worker_) snapshot_worker_ = std::make_unique<util::TaskThread>();
    n.pending = snapshot_worker_->post([this, fw, cl, next, airmass_limit] {
      // Its conditions were computed ahead by the task before (in order on this thread) unless the night's
      // times jumped (the dome closed, another programme's block) or it is the night's first.
      if (ahead_t_ == next.mjd) {
        std::swap(next_cond_, ahead_cond_);
      } else {
        m_.conditions.compute(next.mjd, fw, cl, next_cond_, airmass_limit);
      }
      ahead_t_ = NAN;
      if (waiting_for_next_.load(std::memory_order_relaxed))
        next_snapshot_.id = 0;
      else
        scheduler_.prepare_snapshot(next, next_snapshot_);
    });
    // And the conditions of the snapshot after it, so that a snapshot of few decisions (a deep drilling
    // sequence's, a short one at the night's end) leaves this core waiting less for the next (issue 29: the
    // default's 90 nights in 0.98 of the time with one snapshot ahead).
    const double t2 = n.start + static_cast<double>(k + 2) * step;  // as next_refresh will be then
    if (t2 < n.end) {
      const double fw2 = weather_.fwhm500_arcsec(t2), cl2 = weather_.cloud_fraction(t2);
      (void)snapshot_worker_->post([this, t2, fw2, cl2, airmass_limit] {
        // None until computed: a failure leaves none (the next task computes its own and reports it).
        ahead_t_ = NAN;
        m_.conditions.compute(t2, fw2, cl2, ahead_cond_, airmass_limit);
        ahead_t_ = t2;
      });
    }
  }
}

bool Simulator::advance() {
  Night& n = night_;
  if (!n.active) throw Error("no night has been begun");
  const double idle = params_.idle_step_min / 1440.0;
  while (!n.over && n.t < n.end) {
    // Another programme's block (survey.time_blocks): this survey waits for its next one, the time not its
    // own (neither observed nor counted as open).
    const scheduler::TimeBlocks& blocks = scheduler_.params().time_blocks;
    if (!blocks.is_own(n.t)) {
      n.t = std::min(blocks.next_own(n.t), n.end);
      continue;
    }
    const double cloud = weather_.cloud_fraction(n.t);
    if (cloud >= m_.weather.clouds.close_fraction || weather_.too_windy(n.t)) {
      n.t = std::min(n.t + idle, n.end);
      continue;
    }
    n.any_open = true;
    refresh_conditions();
    return true;
  }
  n.over = true;
  return false;
}

bool Simulator::next_decision(scheduler::Decision& d) {
  if (!advance()) return false;
  Night& n = night_;
  const auto t0 = std::chrono::steady_clock::now();
  const scheduler::DecisionInput in{cur_, &state_, n.tel, n.t, n.end, true, snapshot_id_};
  d = scheduler_.decide(in);
  const double dt_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  n.r.decide_s += dt_s;
  n.r.decision_ms.push_back(static_cast<float>(1e3 * dt_s));
  ++n.r.decisions;
  return true;
}

void Simulator::wait_for_next() {
  Night& n = night_;
  const double idle = params_.idle_step_min / 1440.0;
  const double dt = std::min(idle, std::max(n.next_refresh - n.t, 1.0 / 1440.0));
  n.r.row.open_s += std::min(dt, n.end - n.t) * 86400.0;
  n.t += dt;
}

bool Simulator::execute(scheduler::Decision& d) {
  Night& n = night_;
  if (!n.active || n.over) throw Error("no decision is due: the night is over or was not begun");
  if (!d.ok()) {
    wait_for_next();
    return false;
  }
  const observatory::Observatory& obs = m_.observatory;
  // Frames from the snapshot's, advanced in sidereal time (no ephemeris per visit).
  const astro::Frame f = astro::advance_frame(cur_->frame, n.t);
  astro::AltAz aa = astro::altaz_from_icrs(f, d.ra_rad, d.dec_rad);
  // Rotator dithers: the night's angle, or a new one with each filter change (rubin's CameraRotDetailer).
  std::optional<double> rot;
  if (params_.rotator_dither != SimParams::RotatorDither::kNone) {
    if (params_.rotator_dither == SimParams::RotatorDither::kPerFilterChange && n.tel.band != d.band &&
        n.tel.band != observatory::kNoBand)
      n.rot_target_rad = draw_rotator_rad(n.r.row.night, n.rot_draws++);
    rot = n.rot_target_rad;
  }
  observatory::Slew s = obs.slew(n.tel, aa.alt_rad, aa.az_rad, d.band, rot);
  if (!s.reachable()) {  // a dithered pointing over a limit: take the cell centre
    d.ra_rad = m_.grid.ra_rad(d.cell);
    d.dec_rad = m_.grid.dec_rad(d.cell);
    aa = astro::altaz_from_icrs(f, d.ra_rad, d.dec_rad);
    s = obs.slew(n.tel, aa.alt_rad, aa.az_rad, d.band, rot);
    if (!s.reachable()) {
      wait_for_next();
      return false;
    }
  }
  const double visit_s =
      std::isnan(d.exposure_s) ? obs.visit_time_s(d.band) : obs.visit_time_s(d.exposure_s, 1);
  const double t_start = n.t + s.slew_s / 86400.0, t_end = t_start + visit_s / 86400.0;
  if (t_end > n.end) {
    n.r.row.open_s += (n.end - n.t) * 86400.0;
    n.over = true;
    return false;
  }
  // Physical limits hold whatever the policy (issue 13: with no constraints a field slewed to just under
  // the zenith limit drifted above it by the shutter's opening): the mount tracks the field from the
  // slew's end to the exposure's end, so its altitude stays in the mount's range at both ends and in
  // the middle (a transit in between is the only maximum).
  const double lo = astro::deg2rad(obs.params().altitude_min_deg);
  const double hi = astro::deg2rad(obs.params().altitude_max_deg);
  for (const double tk : {t_start, 0.5 * (t_start + t_end), t_end}) {
    const double alt =
        astro::altaz_from_icrs(astro::advance_frame(cur_->frame, tk), d.ra_rad, d.dec_rad).alt_rad;
    if (!(alt >= lo && alt <= hi)) {
      wait_for_next();
      return false;
    }
  }
  record(d, visit_row(d, s, t_start, visit_s), aa.alt_rad, aa.az_rad, s, t_end);
  return true;
}

sim::VisitRow Simulator::visit_row(const scheduler::Decision& d, const observatory::Slew& s, double t_start,
                                   double visit_s) {
  const observatory::Observatory& obs = m_.observatory;
  const Night& n = night_;
  const astro::Frame f_start = astro::advance_frame(cur_->frame, t_start);
  // The visit's own band only: the record keeps no other band's sky or depth.
  const sky::PointConditions pc =
      m_.conditions.at_band(f_start, d.ra_rad, d.dec_rad, weather_.fwhm500_arcsec(t_start),
                            weather_.cloud_fraction(t_start), cur_->sun_moon, static_cast<sky::Band>(d.band));
  sim::VisitRow v;
  v.ra_deg = deg(d.ra_rad);
  v.dec_deg = deg(d.dec_rad);
  v.mjd = t_start;
  v.exposure_s = std::isnan(d.exposure_s) ? obs.exposure_time_s(d.band) : d.exposure_s;
  v.band = obs.params().band_names[d.band];
  // The rotator where the slew leaves it (the same as before it without rotator dithers).
  // An equatorial mount's camera keeps its orientation on the sky.
  v.rot_sky_deg = obs.params().equatorial_mount
                      ? 0.0
                      : deg(observatory::Observatory::rot_sky_for_tel(s.rot_tel_rad, pc.parallactic_rad));
  v.nexp = std::isnan(d.exposure_s) ? obs.params().nexp[d.band] : 1;
  fill_conditions(v, pc, f_start, d.ra_rad, d.dec_rad, d.band);
  if (!std::isnan(d.exposure_s)) {
    // A visit with an exposure of its own: its depth from the same sky, seeing and airmass (REFERENCE.md
    // section 4's flat-SED m5 for one exposure of that length).
    const sky::BandParams& bp = m_.conditions.params().bands[d.band];
    v.m5 = sky::m5_flat_sed(bp, pc.sky_mag[d.band], pc.fwhm_eff_arcsec[d.band], pc.airmass, d.exposure_s, 1,
                            m_.conditions.params().cloud_extinction_mag_per_unit * pc.cloud);
  }
  v.night = n.r.row.night;
  v.slew_s = s.slew_s;
  v.visit_s = visit_s;
  v.slew_distance_deg =
      std::isnan(n.prev_ra) ? 0.0 : deg(astro::separation(n.prev_ra, n.prev_dec, d.ra_rad, d.dec_rad));
  v.cum_tel_az_deg = deg(s.cumaz_rad);
  v.rot_tel_deg = deg(s.rot_tel_rad);
  v.note =
      d.kind == scheduler::DecisionKind::deep_drilling || d.kind == scheduler::DecisionKind::twilight_near_sun
          ? d.note
      : d.kind == scheduler::DecisionKind::pair ? "pair"
                                                : "";
  v.target_name =
      d.kind == scheduler::DecisionKind::deep_drilling ? m_.footprint.dd_field(d.dd_field).name : "";
  v.reason = scheduler::kind_name(d.kind);
  v.program = d.kind == scheduler::DecisionKind::deep_drilling ? "DD" : "FBS";
  if (d.kind == scheduler::DecisionKind::too) {
    // A follow-up names its event (issue 26: observation_reason contains "too", target_name the event id).
    const scheduler::TooParams& too = scheduler_.params().too;
    v.target_name = too.events[d.too_event].id;
    v.reason = "too_" + too.sequences[too.events[d.too_event].sequence].name;
    v.note = d.note;
    v.program = "ToO";
  }
  return v;
}

// The visit into the night's rows and the feature state; the telescope ends where it tracked the target to.
void Simulator::record(const scheduler::Decision& d, sim::VisitRow v, double alt_rad, double az_rad,
                       const observatory::Slew& s, double t_end) {
  Night& n = night_;
  const observatory::Observatory& obs = m_.observatory;
  v.id = next_id_++;
  const sim::ExplanationRow e =
      explanation_row(d, v.id, m_.observatory.params().band_names, params_.explanations);
  fov_.clear();
  obs.params().fov.cells(m_.grid, d.ra_rad, d.dec_rad, astro::deg2rad(v.rot_sky_deg), fov_);
  state_.add_visit(v.mjd, d.band, v.m5, fov_, d.cell, d.dd_field,
                   d.kind == scheduler::DecisionKind::twilight_near_sun);
  if (d.kind == scheduler::DecisionKind::too) state_.add_too_visit(d.too_event, d.cell, d.band, v.mjd);
  // The telescope tracks during the exposure: it ends where the target is at t_end.
  const astro::AltAz end_aa =
      astro::altaz_from_icrs(astro::advance_frame(cur_->frame, t_end), d.ra_rad, d.dec_rad);
  n.tel = obs.arrive(n.tel, s, alt_rad, az_rad, d.band);
  n.tel.cumaz_rad += astro::wrap_pi(end_aa.az_rad - az_rad);
  n.tel.alt_rad = end_aa.alt_rad;
  n.tel.az_rad = end_aa.az_rad;
  n.prev_ra = d.ra_rad;
  n.prev_dec = d.dec_rad;
  n.r.row.open_s += (t_end - n.t) * 86400.0;
  if (hook_) hook_(d, v);
  n.r.visits.push_back(std::move(v));
  n.r.explanations.push_back(std::move(e));
  n.t = t_end;
}

const sim::VisitRow& Simulator::observe(sim::VisitRow v) {
  Night& n = night_;
  if (!n.active || n.over) throw Error("no visit can be recorded: the night is over or was not begun");
  const observatory::Observatory& obs = m_.observatory;
  if (!(std::isfinite(v.ra_deg) && v.ra_deg >= 0.0 && v.ra_deg < 360.0))
    throw Error(fmt::format("observed visit: fieldRA {} is not in [0, 360) deg", v.ra_deg));
  if (!(std::isfinite(v.dec_deg) && v.dec_deg >= -90.0 && v.dec_deg <= 90.0))
    throw Error(fmt::format("observed visit: fieldDec {} is not in [-90, 90] deg", v.dec_deg));
  scheduler::Decision d;
  d.band = obs.params().band_names.index(v.band);
  // The visit may start later than now (the telescope idled) but not before: time runs one way.
  const double t_start = std::isnan(v.mjd) ? n.t : v.mjd;
  if (!(t_start >= n.t - 1e-9 && t_start < n.end))
    throw Error(fmt::format("observed visit: mjd {:.6f} is not in [{:.6f}, {:.6f}), the rest of the night",
                            t_start, n.t, n.end));
  const double visit_s = std::isnan(v.visit_s) ? obs.visit_time_s(d.band) : v.visit_s;
  if (!(visit_s > 0.0 && visit_s < 86400.0))
    throw Error(fmt::format("observed visit: visitTime {} s is not in (0, 86400)", visit_s));
  d.kind = scheduler::DecisionKind::survey;
  d.ra_rad = astro::deg2rad(v.ra_deg);
  d.dec_rad = astro::deg2rad(v.dec_deg);
  d.cell = m_.grid.cell_at(d.ra_rad, d.dec_rad);
  for (int k = 0; k < m_.footprint.num_dd_fields(); ++k)
    if (!v.target_name.empty() && m_.footprint.dd_field(k).name == v.target_name) {
      d.dd_field = k;
      d.kind = scheduler::DecisionKind::deep_drilling;
    }
  // The slew from where the telescope is now, to where the target is when the slew is over: the model's,
  // or the time the telescope took when the target is out of the model's reach.
  const astro::AltAz aa =
      astro::altaz_from_icrs(astro::advance_frame(cur_->frame, t_start), d.ra_rad, d.dec_rad);
  observatory::Slew s = obs.slew(n.tel, aa.alt_rad, aa.az_rad, d.band);
  // A visit the model says cannot be made (below the mount's limits, past the cable wrap, a filter not
  // loaded tonight) is a bad report, not one to record.
  if (!s.reachable())
    throw Error(
        fmt::format("observed visit: RA {:.4f} Dec {:.4f} in band {} cannot be observed from the "
                    "telescope's state at MJD {:.6f} ({})",
                    v.ra_deg, v.dec_deg, v.band, t_start, observatory::reason_name(s.reason)));
  sim::VisitRow row = visit_row(d, s, t_start, visit_s);
  // A start time the telescope gives bounds the slew: it cannot have taken longer than the time since the
  // last visit ended (issue 28: a visit 33.7 s after one in another band was recorded with the model's 122 s
  // filter change). A longer gap is the model's slew and idle time.
  if (!std::isnan(v.mjd) && !n.r.visits.empty()) {
    const sim::VisitRow& prev = n.r.visits.back();
    const double since_s = (t_start - prev.mjd) * 86400.0 - prev.visit_s;
    if (since_s >= 0.0 && since_s < row.slew_s) row.slew_s = since_s;
  }
  // What the telescope measured replaces the models'.
  auto keep = [](double given, double& model) {
    if (!std::isnan(given)) model = given;
  };
  keep(v.exposure_s, row.exposure_s);
  keep(v.m5, row.m5);
  keep(v.fwhm500, row.fwhm500);
  keep(v.fwhm_eff, row.fwhm_eff);
  keep(v.fwhm_geom, row.fwhm_geom);
  keep(v.sky_mag, row.sky_mag);
  keep(v.rot_sky_deg, row.rot_sky_deg);
  keep(v.cloud, row.cloud);
  if (v.nexp > 0) row.nexp = v.nexp;
  row.note = v.note;
  row.target_name = v.target_name;
  row.reason = "observed";
  row.program = v.program.empty() ? "FBS" : v.program;
  d.note = v.note;
  // What is recorded must be what every reader accepts (issue 23: m5=inf or exposure_s=-30 were recorded,
  // and the database then refused by metrics, explain and resume).
  if (!(row.exposure_s > 0.0 && row.exposure_s <= 3600.0))
    throw Error(fmt::format("observed visit: exposure_s {} is not in (0, 3600] s", row.exposure_s));
  try {
    sim::check_visit_row(row);
  } catch (const Error& e) {
    throw Error(fmt::format("observed visit: {}", e.what()));
  }
  record(d, std::move(row), aa.alt_rad, aa.az_rad, s, t_start + visit_s / 86400.0);
  n.r.explanations.back().kind = "observed";
  return n.r.visits.back();
}

NightResult Simulator::end_night() {
  if (!night_.active) throw Error("no night has been begun");
  if (night_.pending.valid()) night_.pending.get();
  NightResult r = std::move(night_.r);
  r.row.visits = static_cast<int>(r.visits.size());
  if (r.row.status == "observed" && !night_.any_open) r.row.status = "cloudy";
  night_ = Night{};
  return r;
}

}  // namespace fbsched::sim
