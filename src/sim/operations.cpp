// The operations side of a survey (operations.hpp): decisions at a moment and a telescope state the caller
// gives, and the visits the telescope reports. The snapshot times, the closed-dome rule and the wait after
// "no visit" are the night loop's (simulator.cpp), so a client that plays the telescope with the same models
// and asks at the moments the loop would decide gets the simulated survey visit for visit.
#include "fbsched/sim/operations.hpp"

#include <fmt/format.h>

#include <cmath>

#include "fbsched/astro/angles.hpp"
#include "fbsched/astro/frame.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::sim {

double Operations::fwhm500_at(double mjd, const Measured& m) const {
  return std::isfinite(m.fwhm500_arcsec) ? m.fwhm500_arcsec : sim_.weather_.fwhm500_arcsec(mjd);
}

double Operations::cloud_at(double mjd, const Measured& m) const {
  return std::isfinite(m.cloud) ? m.cloud : sim_.weather_.cloud_fraction(mjd);
}

Moment Operations::moment(double mjd, const Measured& measured) const {
  Moment m;
  if (!std::isfinite(mjd)) throw Error("the time is not finite");
  m.night = sim_.night_of(mjd);
  // The next night with an astronomical night, for "ask again" (a polar summer can have none for weeks).
  auto next_start = [&](int from) -> double {
    for (int k = from; k < from + 400; ++k) {
      const astro::NightTimes nt = sim_.night_times(k);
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
  const astro::NightTimes nt = sim_.night_times(m.night);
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
  if (sim_.weather_.downtime(m.night) != weather::DowntimeReason::kNone) {
    m.why = "downtime tonight";
    m.downtime = true;
    m.retry_mjd = next_start(m.night + 1);
    return m;
  }
  const double idle = sim_.params_.idle_step_min / 1440.0;
  const double cloud = cloud_at(mjd, measured);
  if (measured.dome_open == 0 || (measured.dome_open < 0 && cloud >= sim_.m_.weather.clouds.close_fraction)) {
    m.why = measured.dome_open == 0
                ? std::string("the dome is closed (reported)")
                : fmt::format("the dome is closed: cloud fraction {:.2f} (closes at {:.2f})", cloud,
                              sim_.m_.weather.clouds.close_fraction);
    m.retry_mjd = std::min(mjd + idle, nt.morning_night_mjd);
    return m;
  }
  m.observable = true;
  return m;
}

void Operations::ensure_state_night(int night) {
  scheduler::FeatureState& state = sim_.state_;
  if (state.night_index() > night)
    throw Error(fmt::format("night {} is before night {}, the survey's latest: time runs one way", night,
                            state.night_index()));
  if (state.night_index() < night) state.start_night(night, sim_.night_times(night).evening_night_mjd);
}

scheduler::Decision Operations::decide_at(double mjd, const observatory::TelescopeState& telescope,
                                          const Measured& measured, double* retry_mjd,
                                          double* valid_until_mjd) {
  const scheduler::FeatureState& live = sim_.state_;  // what the reports have made it
  const Moment mo = moment(mjd, measured);
  if (!mo.observable) throw Error(fmt::format("nothing can be observed at MJD {:.6f}: {}", mjd, mo.why));
  if (live.night_index() > mo.night)
    throw Error(fmt::format("night {} is before night {}, the survey's latest: time runs one way", mo.night,
                            live.night_index()));
  // A later night than the state's: decided on a copy that has begun it, so that asking never moves the
  // state on (only a reported visit does). The copy is what the state becomes when that night's first visit
  // is reported, so the answer is the same as it will be then.
  const scheduler::FeatureState* state = &live;
  if (live.night_index() < mo.night) {
    if (!(lookahead_ && lookahead_night_ == mo.night && lookahead_version_ == live.version())) {
      if (lookahead_)
        *lookahead_ = live;  // the same object: the basis functions' caches follow its versions
      else
        lookahead_.emplace(live);
      lookahead_->start_night(mo.night, sim_.night_times(mo.night).evening_night_mjd);
      lookahead_night_ = mo.night;
      lookahead_version_ = live.version();
    }
    state = &*lookahead_;
  }
  // The night loop's snapshot for this moment: start + k step, with the weather at that time.
  const double step = sim_.params_.conditions_step_min / 1440.0;
  const long long k = static_cast<long long>(std::floor((mjd - mo.night_start_mjd) / step));
  const double tk = mo.night_start_mjd + static_cast<double>(k) * step;
  const double fw = fwhm500_at(tk, measured);
  const double cl = cloud_at(tk, measured);
  if (!(key_[0] == tk && key_[1] == fw && key_[2] == cl)) {
    sim_.m_.conditions.compute(tk, fw, cl, cond_, static_cast<float>(sim_.m_.scheduler.airmass_max));
    key_[0] = tk;
    key_[1] = fw;
    key_[2] = cl;
    ++sim_.snapshot_id_;  // the simulator's counter: the scheduler's per-snapshot work is keyed by it
  }
  const scheduler::DecisionInput in{&cond_, state, telescope, mjd, mo.night_end_mjd, true, sim_.snapshot_id_};
  scheduler::Decision d = sim_.scheduler_.decide(in);
  const double next_refresh = mo.night_start_mjd + static_cast<double>(k + 1) * step;
  if (valid_until_mjd) *valid_until_mjd = std::min(next_refresh, mo.night_end_mjd);
  if (retry_mjd) {
    const double idle = sim_.params_.idle_step_min / 1440.0;
    *retry_mjd =
        d.ok() ? NAN
               : std::min(mjd + std::min(idle, std::max(next_refresh - mjd, 1.0 / 1440.0)), mo.night_end_mjd);
  }
  return d;
}

void Operations::record_reported(const VisitRow& v, int cell, int dd_field) {
  ensure_state_night(v.night);
  const SurveyModel& m = sim_.m_;
  fov_.clear();
  m.observatory.params().fov.cells(m.grid, astro::deg2rad(v.ra_deg), astro::deg2rad(v.dec_deg),
                                   astro::deg2rad(v.rot_sky_deg), fov_);
  sim_.state_.add_visit(v.mjd, m.observatory.params().band_names.index(v.band), v.m5, fov_, cell, dd_field,
                        v.reason == scheduler::kind_name(scheduler::DecisionKind::twilight_near_sun));
  if (v.reason.rfind("too", 0) == 0) {
    const int k = sim_.scheduler_.params().too.event_of(v.target_name);
    if (k >= 0) sim_.state_.add_too_visit(k, cell, m.observatory.params().band_names.index(v.band), v.mjd);
  }
  sim_.next_id_ = std::max(sim_.next_id_, v.id + 1);
}

VisitRow Operations::model_visit_weather(double mjd, const Measured& measured) const {
  VisitRow v;
  v.fwhm500 = fwhm500_at(mjd, measured);
  v.cloud = cloud_at(mjd, measured);
  return v;
}

VisitRow Operations::model_visit(double mjd, double ra_deg, double dec_deg, int band,
                                 const Measured& measured) const {
  const SurveyModel& model = sim_.m_;
  const observatory::Observatory& obs = model.observatory;
  const double ra = astro::deg2rad(ra_deg), dec = astro::deg2rad(dec_deg);
  const double fw = fwhm500_at(mjd, measured);
  const double cl = cloud_at(mjd, measured);
  const sky::PointConditions pc = model.conditions.at(mjd, ra, dec, fw, cl);
  VisitRow v;
  v.ra_deg = ra_deg;
  v.dec_deg = dec_deg;
  v.mjd = mjd;
  v.band = obs.params().band_names[band];
  v.exposure_s = obs.exposure_time_s(band);
  v.nexp = obs.params().nexp[band];
  v.visit_s = obs.visit_time_s(band);
  v.night = sim_.night_of(mjd);
  fill_conditions(v, pc, astro::make_frame(model.site, mjd, model.almanac.dut1_s), ra, dec, band);
  v.rot_sky_deg = 0.0;
  v.slew_s = v.slew_distance_deg = v.cum_tel_az_deg = v.rot_tel_deg = 0.0;
  v.reason = "observed";
  v.program = "FBS";
  return v;
}

}  // namespace fbsched::sim
