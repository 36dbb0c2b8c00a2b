// The simulator's side of the operations service (issue 15): decisions at a moment and a telescope state
// the caller gives, and the visits the telescope reports. The snapshot times, the closed-dome rule and the
// wait after "no visit" are the night loop's (simulator.cpp), so a client that plays the telescope with the
// same models and asks at the moments the loop would decide gets the simulated survey visit for visit.
#include <fmt/format.h>

#include <cmath>

#include "fbsched/astro/angles.hpp"
#include "fbsched/astro/frame.hpp"
#include "fbsched/sim/simulator.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::sim {

Simulator::Moment Simulator::moment(double mjd, const Measured& measured) {
  Moment m;
  if (!std::isfinite(mjd)) throw Error("the time is not finite");
  m.night = night_of(mjd);
  // The next night with an astronomical night, for "ask again" (a polar summer can have none for weeks).
  auto next_start = [&](int from) -> double {
    for (int k = from; k < from + 400; ++k) {
      const astro::NightTimes nt = night_times(k);
      if (std::isfinite(nt.evening_night_mjd) && std::isfinite(nt.morning_night_mjd) &&
          nt.morning_night_mjd > nt.evening_night_mjd && nt.morning_night_mjd > mjd)
        return std::max(nt.evening_night_mjd, mjd);
    }
    return NAN;
  };
  if (m.night < 0) {
    m.why = fmt::format("before the survey's first night (night 0 starts at MJD {:.6f})", next_start(0));
    m.retry_mjd = next_start(0);
    return m;
  }
  const astro::NightTimes nt = night_times(m.night);
  m.night_start_mjd = nt.evening_night_mjd;
  m.night_end_mjd = nt.morning_night_mjd;
  if (!(std::isfinite(nt.evening_night_mjd) && std::isfinite(nt.morning_night_mjd))) {
    m.why = "no astronomical night tonight";
    m.retry_mjd = next_start(m.night + 1);
    return m;
  }
  if (mjd < nt.evening_night_mjd) {
    m.why = fmt::format("before tonight's -12 deg evening twilight (MJD {:.6f})", nt.evening_night_mjd);
    m.retry_mjd = nt.evening_night_mjd;
    return m;
  }
  if (mjd >= nt.morning_night_mjd) {
    m.why = "after tonight's -12 deg morning twilight";
    m.retry_mjd = next_start(m.night + 1);
    return m;
  }
  if (weather_.downtime(m.night) != weather::DowntimeReason::kNone) {
    m.why = "downtime tonight";
    m.downtime = true;
    m.retry_mjd = next_start(m.night + 1);
    return m;
  }
  const double idle = params_.idle_step_min / 1440.0;
  const double cloud = std::isfinite(measured.cloud) ? measured.cloud : weather_.cloud_fraction(mjd);
  if (measured.dome_open == 0 || (measured.dome_open < 0 && cloud >= m_.weather.clouds.close_fraction)) {
    m.why = measured.dome_open == 0
                ? std::string("the dome is closed (reported)")
                : fmt::format("the dome is closed: cloud fraction {:.2f} (closes at {:.2f})", cloud,
                              m_.weather.clouds.close_fraction);
    m.retry_mjd = std::min(mjd + idle, nt.morning_night_mjd);
    return m;
  }
  m.observable = true;
  return m;
}

void Simulator::ensure_state_night(int night) {
  if (state_.night_index() > night)
    throw Error(fmt::format("night {} is before night {}, the survey's latest: time runs one way", night,
                            state_.night_index()));
  if (state_.night_index() < night) state_.start_night(night, night_times(night).evening_night_mjd);
}

scheduler::Decision Simulator::decide_at(double mjd, const observatory::TelescopeState& telescope,
                                         const Measured& measured, double* retry_mjd) {
  const Moment mo = moment(mjd, measured);
  if (!mo.observable) throw Error(fmt::format("nothing can be observed at MJD {:.6f}: {}", mjd, mo.why));
  if (state_.night_index() > mo.night)
    throw Error(fmt::format("night {} is before night {}, the survey's latest: time runs one way", mo.night,
                            state_.night_index()));
  // A later night than the state's: decided on a copy that has begun it, so that asking never moves the
  // state on (only a reported visit does). The copy is what the state becomes when that night's first visit
  // is reported, so the answer is the same as it will be then.
  const scheduler::FeatureState* state = &state_;
  if (state_.night_index() < mo.night) {
    if (!(lookahead_ && lookahead_night_ == mo.night && lookahead_version_ == state_.version())) {
      if (lookahead_)
        *lookahead_ = state_;  // the same object: the basis functions' caches follow its versions
      else
        lookahead_.emplace(state_);
      lookahead_->start_night(mo.night, night_times(mo.night).evening_night_mjd);
      lookahead_night_ = mo.night;
      lookahead_version_ = state_.version();
    }
    state = &*lookahead_;
  }
  // The night loop's snapshot for this moment: start + k step, with the weather at that time.
  const double step = params_.conditions_step_min / 1440.0;
  const long long k = static_cast<long long>(std::floor((mjd - mo.night_start_mjd) / step));
  const double tk = mo.night_start_mjd + static_cast<double>(k) * step;
  const double fw =
      std::isfinite(measured.fwhm500_arcsec) ? measured.fwhm500_arcsec : weather_.fwhm500_arcsec(tk);
  const double cl = std::isfinite(measured.cloud) ? measured.cloud : weather_.cloud_fraction(tk);
  if (!(ops_key_[0] == tk && ops_key_[1] == fw && ops_key_[2] == cl)) {
    m_.conditions.compute(tk, fw, cl, ops_cond_, static_cast<float>(m_.scheduler.airmass_max));
    ops_key_[0] = tk;
    ops_key_[1] = fw;
    ops_key_[2] = cl;
    ++snapshot_id_;
  }
  const scheduler::DecisionInput in{&ops_cond_, state, telescope, mjd, mo.night_end_mjd, true, snapshot_id_};
  scheduler::Decision d = scheduler_.decide(in);
  if (retry_mjd) {
    const double next_refresh = mo.night_start_mjd + static_cast<double>(k + 1) * step;
    const double idle = params_.idle_step_min / 1440.0;
    *retry_mjd =
        d.ok() ? NAN
               : std::min(mjd + std::min(idle, std::max(next_refresh - mjd, 1.0 / 1440.0)), mo.night_end_mjd);
  }
  return d;
}

void Simulator::record_reported(const sim::VisitRow& v, int cell, int dd_field) {
  ensure_state_night(v.night);
  fov_.clear();
  m_.grid.query_disc(astro::deg2rad(v.ra_deg), astro::deg2rad(v.dec_deg),
                     astro::deg2rad(m_.observatory.params().fov_radius_deg), fov_);
  state_.add_visit(v.mjd, sky::band_index(sky::band_from_name(std::string(1, v.band))), v.m5, fov_, cell,
                   dd_field);
  next_id_ = std::max(next_id_, v.id + 1);
}

sim::VisitRow Simulator::model_visit_weather(double mjd, const Measured& measured) {
  sim::VisitRow v;
  v.fwhm500 = std::isfinite(measured.fwhm500_arcsec) ? measured.fwhm500_arcsec : weather_.fwhm500_arcsec(mjd);
  v.cloud = std::isfinite(measured.cloud) ? measured.cloud : weather_.cloud_fraction(mjd);
  return v;
}

sim::VisitRow Simulator::model_visit(double mjd, double ra_deg, double dec_deg, int band,
                                     const Measured& measured) {
  const observatory::Observatory& obs = m_.observatory;
  const double ra = astro::deg2rad(ra_deg), dec = astro::deg2rad(dec_deg);
  const double fw =
      std::isfinite(measured.fwhm500_arcsec) ? measured.fwhm500_arcsec : weather_.fwhm500_arcsec(mjd);
  const double cl = std::isfinite(measured.cloud) ? measured.cloud : weather_.cloud_fraction(mjd);
  const sky::PointConditions pc = m_.conditions.at(mjd, ra, dec, fw, cl);
  sim::VisitRow v;
  v.ra_deg = ra_deg;
  v.dec_deg = dec_deg;
  v.mjd = mjd;
  v.band = sky::kBandNames[band];
  v.exposure_s = obs.exposure_time_s(band);
  v.nexp = obs.params().nexp[band];
  v.visit_s = obs.visit_time_s(band);
  v.night = night_of(mjd);
  fill_conditions(v, pc, astro::make_frame(m_.site, mjd, m_.almanac.dut1_s), ra, dec, band);
  v.rot_sky_deg = 0.0;
  v.slew_s = v.slew_distance_deg = v.cum_tel_az_deg = v.rot_tel_deg = 0.0;
  v.reason = "observed";
  v.program = "FBS";
  return v;
}

}  // namespace fbsched::sim
