#pragma once
// The OpSim observations columns of a visit (REFERENCE.md section 11), in the schema's order, each with a
// getter: one list for every place that turns visits into named columns (the Python module's arrays, the
// service's JSON), so the names cannot drift apart.
#include <cstdint>
#include <string>

#include "fbsched/sim/records.hpp"

namespace fbsched::sim {

// Every OpSim column (REFERENCE.md section 11) of a visit: f(name, getter) in the schema's order, the
// getter returning the column's C++ value (a number of the column's numpy type, or a string).
template <typename F>
void for_each_column(F&& f) {
  using R = sim::VisitRow;
  f("observationId", [](const R& r) { return static_cast<std::int64_t>(r.id); });
  f("fieldRA", [](const R& r) { return static_cast<double>(r.ra_deg); });
  f("fieldDec", [](const R& r) { return static_cast<double>(r.dec_deg); });
  f("observationStartMJD", [](const R& r) { return static_cast<double>(r.mjd); });
  f("visitExposureTime", [](const R& r) { return static_cast<double>(r.exposure_s); });
  f("band", [](const R& r) { return std::string(1, r.band); });
  f("filter", [](const R& r) { return std::string(1, r.band); });
  f("rotSkyPos", [](const R& r) { return static_cast<double>(r.rot_sky_deg); });
  f("numExposures", [](const R& r) { return static_cast<std::int32_t>(r.nexp); });
  f("airmass", [](const R& r) { return static_cast<double>(r.airmass); });
  f("seeingFwhm500", [](const R& r) { return static_cast<double>(r.fwhm500); });
  f("seeingFwhmEff", [](const R& r) { return static_cast<double>(r.fwhm_eff); });
  f("seeingFwhmGeom", [](const R& r) { return static_cast<double>(r.fwhm_geom); });
  f("skyBrightness", [](const R& r) { return static_cast<double>(r.sky_mag); });
  f("night", [](const R& r) { return static_cast<std::int32_t>(r.night); });
  f("slewTime", [](const R& r) { return static_cast<double>(r.slew_s); });
  f("visitTime", [](const R& r) { return static_cast<double>(r.visit_s); });
  f("slewDistance", [](const R& r) { return static_cast<double>(r.slew_distance_deg); });
  f("fiveSigmaDepth", [](const R& r) { return static_cast<double>(r.m5); });
  f("altitude", [](const R& r) { return static_cast<double>(r.alt_deg); });
  f("azimuth", [](const R& r) { return static_cast<double>(r.az_deg); });
  f("paraAngle", [](const R& r) { return static_cast<double>(r.pa_deg); });
  f("cloud", [](const R& r) { return static_cast<double>(r.cloud); });
  f("moonAlt", [](const R& r) { return static_cast<double>(r.moon_alt); });
  f("sunAlt", [](const R& r) { return static_cast<double>(r.sun_alt); });
  f("moonAz", [](const R& r) { return static_cast<double>(r.moon_az); });
  f("sunAz", [](const R& r) { return static_cast<double>(r.sun_az); });
  f("moonRA", [](const R& r) { return static_cast<double>(r.moon_ra); });
  f("moonDec", [](const R& r) { return static_cast<double>(r.moon_dec); });
  f("sunRA", [](const R& r) { return static_cast<double>(r.sun_ra); });
  f("sunDec", [](const R& r) { return static_cast<double>(r.sun_dec); });
  f("moonDistance", [](const R& r) { return static_cast<double>(r.moon_distance); });
  f("solarElong", [](const R& r) { return static_cast<double>(r.solar_elong); });
  f("moonPhase", [](const R& r) { return static_cast<double>(r.moon_phase); });
  f("observationStartLST", [](const R& r) { return static_cast<double>(r.lst_deg); });
  f("cummTelAz", [](const R& r) { return static_cast<double>(r.cum_tel_az_deg); });
  f("rotTelPos", [](const R& r) { return static_cast<double>(r.rot_tel_deg); });
  f("scheduler_note", [](const R& r) { return r.note; });
  f("target_name", [](const R& r) { return r.target_name; });
  f("observation_reason", [](const R& r) { return r.reason; });
  f("science_program", [](const R& r) { return r.program; });
}

}  // namespace fbsched::sim
