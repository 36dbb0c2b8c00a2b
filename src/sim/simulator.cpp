#include "fbsched/sim/simulator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <map>
#include <nlohmann/json.hpp>

#include "fbsched/astro/angles.hpp"
#include "fbsched/astro/ephemeris.hpp"
#include "fbsched/astro/frame.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::sim {
namespace {

double deg(double rad) {
  return astro::rad2deg(rad);
}

std::string json_array(const float* v, std::size_t n) {
  nlohmann::json j = nlohmann::json::array();
  for (std::size_t i = 0; i < n; ++i)
    j.push_back(std::isfinite(v[i]) ? nlohmann::json(v[i]) : nlohmann::json(nullptr));
  return j.dump();
}

nlohmann::json candidate_json(const scheduler::Candidate& c) {
  return {{"cell", c.cell},
          {"band", std::string(1, sky::kBandNames[c.band])},
          {"phi", nlohmann::json::parse(json_array(c.phi.data(), c.phi.size()))},
          {"cost", c.cost}};
}

}  // namespace

SimParams sim_params_from(const io::Config& c) {
  const io::ConfigView s = c["sim"];
  SimParams p;
  p.conditions_step_min = s.number("conditions_step_min", 0.1, 60.0);
  p.idle_step_min = s.number("idle_step_min", 0.1, 60.0);
  const std::string first = s.text("first_band");
  try {
    p.first_band = first.empty() ? observatory::kNoBand : sky::band_index(sky::band_from_name(first));
  } catch (const Error& e) {
    s.fail("first_band", e.what());
  }
  return p;
}

Simulator::Simulator(const io::SurveyModel& model, std::uint64_t seed, SimParams params)
    : Simulator(model, seed, params, model.scheduler) {}

Simulator::Simulator(const io::SurveyModel& model, std::uint64_t seed, SimParams params,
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
            return p;
          }(),
          model.site.latitude_deg, model.m5_ref, seed),
      state_(model.grid.size(), model.m5_ref, model.footprint.num_dd_fields()) {}

astro::NightTimes Simulator::night_times(int night) const {
  return almanac_.night_containing(clock_.window_start(night) + 0.01);
}

void Simulator::replay(const std::vector<io::VisitRow>& visits, const std::vector<io::ExplanationRow>& ex) {
  if (visits.size() != ex.size()) throw Error("database: visits and explanations do not match");
  const double fov = astro::deg2rad(m_.observatory.params().fov_radius_deg);
  int night = -1;
  for (std::size_t i = 0; i < visits.size(); ++i) {
    const io::VisitRow& v = visits[i];
    if (ex[i].id != v.id) throw Error("database: visits and explanations do not match");
    if (v.night != night) {
      night = v.night;
      state_.start_night(night, night_times(night).evening_night_mjd);
    }
    fov_.clear();
    m_.grid.query_disc(astro::deg2rad(v.ra_deg), astro::deg2rad(v.dec_deg), fov, fov_);
    state_.add_visit(v.mjd, sky::band_index(sky::band_from_name({v.band})), v.m5, fov_, ex[i].cell,
                     ex[i].dd_field);
    next_id_ = v.id + 1;
  }
}

NightResult Simulator::run_night(int night, double stop_mjd) {
  NightResult r;
  const astro::NightTimes nt = night_times(night);
  const double start = nt.evening_night_mjd, end = std::min(nt.morning_night_mjd, stop_mjd);
  r.row.night = night;
  r.row.start_mjd = start;
  r.row.end_mjd = end;
  r.row.status = "observed";
  if (!(std::isfinite(start) && std::isfinite(end) && end > start)) {
    r.row.status = "no_night";
    return r;
  }
  state_.start_night(night, start);
  if (weather_.downtime(night) != weather::DowntimeReason::kNone) {
    r.row.status = "downtime";
    return r;
  }
  const observatory::Observatory& obs = m_.observatory;
  // Filters are swapped in daytime, by the Moon's illumination at sunset.
  const double sunset = std::isfinite(nt.sunset_mjd) ? nt.sunset_mjd : start;
  const astro::SunMoon at_sunset = astro::sun_moon(astro::make_frame(m_.site, sunset, m_.almanac.dut1_s));
  const observatory::BandMask loaded = obs.filters_for_illumination(at_sunset.illumination);
  // The night's first filter: the policy's choice unless configured (and loaded).
  const int band =
      observatory::has_band(loaded, params_.first_band) ? params_.first_band : observatory::kNoBand;
  observatory::TelescopeState tel = obs.park(loaded, band);
  const double step = params_.conditions_step_min / 1440.0, idle = params_.idle_step_min / 1440.0;
  const double fov = astro::deg2rad(obs.params().fov_radius_deg);
  double t = start, next_refresh = start;
  bool have_cond = false;
  std::future<void> pending;
  double pending_t = NAN;
  const float airmass_limit = static_cast<float>(m_.scheduler.airmass_max);
  double prev_ra = NAN, prev_dec = NAN;
  bool any_open = false;
  while (t < end) {
    const double cloud = weather_.cloud_fraction(t);
    const bool open = cloud < m_.weather.clouds.close_fraction;
    if (!open) {
      t = std::min(t + idle, end);
      continue;
    }
    any_open = true;
    // Conditions on a fixed grid of times from the night's start, so the next snapshot can be computed on the
    // second core while this one is used (the results do not depend on the timing: weather is a function of
    // (seed, t) and compute() is const).
    // Snapshot times by index, start + k step, so the prefetched one is recognised exactly.
    const long long k = static_cast<long long>(std::floor((t - start) / step));
    const double tk = start + static_cast<double>(k) * step;
    if (!have_cond || cur_->mjd != tk) {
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
      } else {
        if (pending.valid() && pending_t == tk) {
          pending.get();
          std::swap(cond_, next_cond_);
        } else {
          if (pending.valid()) pending.get();
          m_.conditions.compute(tk, weather_.fwhm500_arcsec(tk), weather_.cloud_fraction(tk), cond_,
                                airmass_limit);
        }
        cur_ = &cond_;
        ++snapshot_id_;
      }
      have_cond = true;
      next_refresh = start + static_cast<double>(k + 1) * step;
      if (!cache_ && params_.prefetch && next_refresh < end) {
        pending_t = next_refresh;
        const double fw = weather_.fwhm500_arcsec(pending_t), cl = weather_.cloud_fraction(pending_t);
        pending = std::async(std::launch::async, [this, fw, cl, t_next = pending_t, airmass_limit] {
          m_.conditions.compute(t_next, fw, cl, next_cond_, airmass_limit);
        });
      }
    }
    const auto t0 = std::chrono::steady_clock::now();
    const scheduler::DecisionInput in{cur_, &state_, tel, t, end, true, snapshot_id_};
    scheduler::Decision d = scheduler_.decide(in);
    const double dt_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.decide_s += dt_s;
    r.decision_ms.push_back(static_cast<float>(1e3 * dt_s));
    ++r.decisions;
    auto wait = [&] {
      const double dt = std::min(idle, std::max(next_refresh - t, 1.0 / 1440.0));
      r.row.open_s += std::min(dt, end - t) * 86400.0;
      t += dt;
    };
    if (!d.ok()) {
      wait();
      continue;
    }
    // Frames from the snapshot's, advanced in sidereal time (no ephemeris per visit).
    const astro::Frame f = astro::advance_frame(cur_->frame, t);
    astro::AltAz aa = astro::altaz_from_icrs(f, d.ra_rad, d.dec_rad);
    observatory::Slew s = obs.slew(tel, aa.alt_rad, aa.az_rad, d.band);
    if (!s.reachable()) {  // a dithered pointing over a limit: take the cell centre
      d.ra_rad = m_.grid.ra_rad(d.cell);
      d.dec_rad = m_.grid.dec_rad(d.cell);
      aa = astro::altaz_from_icrs(f, d.ra_rad, d.dec_rad);
      s = obs.slew(tel, aa.alt_rad, aa.az_rad, d.band);
      if (!s.reachable()) {
        wait();
        continue;
      }
    }
    const double visit_s = obs.visit_time_s(d.band);
    const double t_start = t + s.slew_s / 86400.0, t_end = t_start + visit_s / 86400.0;
    if (t_end > end) {
      r.row.open_s += (end - t) * 86400.0;
      break;
    }
    // Physical limits hold whatever the policy (issue 13: with no constraints a field slewed to just under
    // the zenith limit drifted above it by the shutter's opening): the mount tracks the field from the
    // slew's end to the exposure's end, so its altitude stays in the mount's range at both ends and in
    // the middle (a transit in between is the only maximum).
    {
      const double lo = astro::deg2rad(obs.params().altitude_min_deg);
      const double hi = astro::deg2rad(obs.params().altitude_max_deg);
      bool inside = true;
      for (const double tk : {t_start, 0.5 * (t_start + t_end), t_end}) {
        const double alt =
            astro::altaz_from_icrs(astro::advance_frame(cur_->frame, tk), d.ra_rad, d.dec_rad).alt_rad;
        inside = inside && alt >= lo && alt <= hi;
      }
      if (!inside) {
        wait();
        continue;
      }
    }
    const astro::Frame f_start = astro::advance_frame(cur_->frame, t_start);
    const sky::PointConditions pc =
        m_.conditions.at(f_start, d.ra_rad, d.dec_rad, weather_.fwhm500_arcsec(t_start),
                         weather_.cloud_fraction(t_start), cur_->sun_moon);
    io::VisitRow v;
    v.id = next_id_++;
    v.ra_deg = deg(d.ra_rad);
    v.dec_deg = deg(d.dec_rad);
    v.mjd = t_start;
    v.exposure_s = obs.exposure_time_s(d.band);
    v.band = sky::kBandNames[d.band];
    v.rot_sky_deg = deg(observatory::Observatory::rot_sky_for_tel(tel.rot_tel_rad, pc.parallactic_rad));
    v.nexp = obs.params().nexp[d.band];
    v.airmass = pc.airmass;
    v.fwhm500 = pc.fwhm500_arcsec;
    v.fwhm_eff = pc.fwhm_eff_arcsec[d.band];
    v.fwhm_geom = pc.fwhm_geom_arcsec[d.band];
    v.sky_mag = pc.sky_mag[d.band];
    v.night = night;
    v.slew_s = s.slew_s;
    v.visit_s = visit_s;
    v.slew_distance_deg =
        std::isnan(prev_ra) ? 0.0 : deg(astro::separation(prev_ra, prev_dec, d.ra_rad, d.dec_rad));
    v.m5 = pc.m5[d.band];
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
    v.solar_elong = deg(astro::separation(astro::unit_vector(d.ra_rad, d.dec_rad), sm.sun.icrs_unit));
    v.moon_phase = 100.0 * sm.illumination;
    v.lst_deg = deg(f_start.last_rad);
    v.cum_tel_az_deg = deg(s.cumaz_rad);
    v.rot_tel_deg = deg(tel.rot_tel_rad);
    v.note = d.kind == scheduler::DecisionKind::deep_drilling ? d.note
             : d.kind == scheduler::DecisionKind::pair        ? "pair"
                                                              : "";
    v.target_name =
        d.kind == scheduler::DecisionKind::deep_drilling ? m_.footprint.dd_field(d.dd_field).name : "";
    v.reason = scheduler::kind_name(d.kind);
    v.program = d.kind == scheduler::DecisionKind::deep_drilling ? "DD" : "FBS";

    io::ExplanationRow e;
    e.id = v.id;
    e.kind = scheduler::kind_name(d.kind);
    e.cell = d.cell;
    e.dd_field = d.dd_field;
    e.cost = d.explanation.chosen.cost;
    if (params_.explanations) {
      e.phi = json_array(d.explanation.chosen.phi.data(), d.explanation.chosen.phi.size());
      e.features = json_array(d.explanation.chosen.features.data(), d.explanation.chosen.features.size());
      e.excluded = nlohmann::json(d.explanation.excluded).dump();
      if (!d.explanation.candidates.empty()) {
        nlohmann::json c = nlohmann::json::array();
        for (const scheduler::Candidate& x : d.explanation.candidates) c.push_back(candidate_json(x));
        e.candidates = c.dump();
      }
    }

    fov_.clear();
    m_.grid.query_disc(d.ra_rad, d.dec_rad, fov, fov_);
    state_.add_visit(t_start, d.band, v.m5, fov_, d.cell, d.dd_field);
    // The telescope tracks during the exposure: it ends where the target is at t_end.
    const astro::AltAz end_aa =
        astro::altaz_from_icrs(astro::advance_frame(cur_->frame, t_end), d.ra_rad, d.dec_rad);
    tel = obs.arrive(tel, s, aa.alt_rad, aa.az_rad, d.band);
    tel.cumaz_rad += astro::wrap_pi(end_aa.az_rad - aa.az_rad);
    tel.alt_rad = end_aa.alt_rad;
    tel.az_rad = end_aa.az_rad;
    prev_ra = d.ra_rad;
    prev_dec = d.dec_rad;
    r.row.open_s += (t_end - t) * 86400.0;
    if (hook_) hook_(d, v);
    r.visits.push_back(std::move(v));
    r.explanations.push_back(std::move(e));
    t = t_end;
  }
  r.row.visits = static_cast<int>(r.visits.size());
  if (!any_open) r.row.status = "cloudy";
  return r;
}

}  // namespace fbsched::sim
