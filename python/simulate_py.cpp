// fbsched.simulate: a whole survey from Python, the GIL released while it runs, Ctrl-C honoured between
// nights; the visits come back as numpy arrays keyed by the OpSim column names.
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <filesystem>
#include <optional>

#include "bindings.hpp"
#include "fbsched/astro/time.hpp"
#include "fbsched/io/opsim_db.hpp"
#include "fbsched/io/survey_model.hpp"
#include "fbsched/sim/run_info.hpp"
#include "fbsched/sim/simulator.hpp"
#include "fbsched/sim/summary.hpp"
#include "fbsched/util/error.hpp"
#include "fbsched/util/file_lock.hpp"
#include "fbsched/util/limits.hpp"

namespace fbsched::python {
namespace {

// The result of fbsched.simulate.
struct Run {
  py::dict visits;
  py::dict summary;
  int nights = 0;
  std::string out;
};

template <typename T, typename F>
py::array_t<T> column(const std::vector<io::VisitRow>& v, F get) {
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  auto w = a.template mutable_unchecked<1>();
  for (std::size_t i = 0; i < v.size(); ++i) w(static_cast<py::ssize_t>(i)) = get(v[i]);
  return a;
}

py::array strings(const std::vector<io::VisitRow>& v, std::string (*get)(const io::VisitRow&)) {
  py::list l;
  for (const auto& x : v) l.append(get(x));
  return py::module_::import("numpy").attr("array")(l, py::arg("dtype") = "U");
}

// OpSim columns (REFERENCE.md section 11) as numpy arrays: copies, owned by Python.
py::dict visit_arrays(const std::vector<io::VisitRow>& v) {
  using R = io::VisitRow;
  py::dict d;
  d["observationId"] = column<std::int64_t>(v, [](const R& r) { return r.id; });
  d["fieldRA"] = column<double>(v, [](const R& r) { return r.ra_deg; });
  d["fieldDec"] = column<double>(v, [](const R& r) { return r.dec_deg; });
  d["observationStartMJD"] = column<double>(v, [](const R& r) { return r.mjd; });
  d["visitExposureTime"] = column<double>(v, [](const R& r) { return r.exposure_s; });
  d["band"] = strings(v, [](const R& r) { return std::string(1, r.band); });
  d["filter"] = strings(v, [](const R& r) { return std::string(1, r.band); });
  d["rotSkyPos"] = column<double>(v, [](const R& r) { return r.rot_sky_deg; });
  d["numExposures"] = column<std::int32_t>(v, [](const R& r) { return r.nexp; });
  d["airmass"] = column<double>(v, [](const R& r) { return r.airmass; });
  d["seeingFwhm500"] = column<double>(v, [](const R& r) { return r.fwhm500; });
  d["seeingFwhmEff"] = column<double>(v, [](const R& r) { return r.fwhm_eff; });
  d["seeingFwhmGeom"] = column<double>(v, [](const R& r) { return r.fwhm_geom; });
  d["skyBrightness"] = column<double>(v, [](const R& r) { return r.sky_mag; });
  d["night"] = column<std::int32_t>(v, [](const R& r) { return r.night; });
  d["slewTime"] = column<double>(v, [](const R& r) { return r.slew_s; });
  d["visitTime"] = column<double>(v, [](const R& r) { return r.visit_s; });
  d["slewDistance"] = column<double>(v, [](const R& r) { return r.slew_distance_deg; });
  d["fiveSigmaDepth"] = column<double>(v, [](const R& r) { return r.m5; });
  d["altitude"] = column<double>(v, [](const R& r) { return r.alt_deg; });
  d["azimuth"] = column<double>(v, [](const R& r) { return r.az_deg; });
  d["paraAngle"] = column<double>(v, [](const R& r) { return r.pa_deg; });
  d["cloud"] = column<double>(v, [](const R& r) { return r.cloud; });
  d["moonAlt"] = column<double>(v, [](const R& r) { return r.moon_alt; });
  d["sunAlt"] = column<double>(v, [](const R& r) { return r.sun_alt; });
  d["moonAz"] = column<double>(v, [](const R& r) { return r.moon_az; });
  d["sunAz"] = column<double>(v, [](const R& r) { return r.sun_az; });
  d["moonRA"] = column<double>(v, [](const R& r) { return r.moon_ra; });
  d["moonDec"] = column<double>(v, [](const R& r) { return r.moon_dec; });
  d["sunRA"] = column<double>(v, [](const R& r) { return r.sun_ra; });
  d["sunDec"] = column<double>(v, [](const R& r) { return r.sun_dec; });
  d["moonDistance"] = column<double>(v, [](const R& r) { return r.moon_distance; });
  d["solarElong"] = column<double>(v, [](const R& r) { return r.solar_elong; });
  d["moonPhase"] = column<double>(v, [](const R& r) { return r.moon_phase; });
  d["observationStartLST"] = column<double>(v, [](const R& r) { return r.lst_deg; });
  d["cummTelAz"] = column<double>(v, [](const R& r) { return r.cum_tel_az_deg; });
  d["rotTelPos"] = column<double>(v, [](const R& r) { return r.rot_tel_deg; });
  d["scheduler_note"] = strings(v, [](const R& r) { return r.note; });
  d["target_name"] = strings(v, [](const R& r) { return r.target_name; });
  d["observation_reason"] = strings(v, [](const R& r) { return r.reason; });
  d["science_program"] = strings(v, [](const R& r) { return r.program; });
  return d;
}

py::dict summary_dict(const sim::Summary& s) {
  py::dict d;
  d["visits"] = s.visits;
  py::dict bands;
  for (int b = 0; b < sky::kNumBands; ++b)
    bands[py::str(std::string(1, sky::kBandNames[b]))] = s.band_visits[b];
  d["visits_per_band"] = bands;
  d["nights"] = s.nights;
  d["nights_observed"] = s.nights_observed;
  d["nights_cloudy"] = s.nights_cloudy;
  d["nights_down"] = s.nights_down;
  d["open_shutter_fraction"] = s.open_shutter_fraction;
  d["median_airmass"] = s.median_airmass;
  d["visits_per_observed_night"] = s.visits_per_observed_night;
  d["wfd_pair_success"] = s.wfd_pair_success();
  d["deep_drilling_fraction"] = s.deep_drilling_fraction;
  d["footprint_balance"] = s.footprint_balance();
  py::dict regions;
  for (std::size_t r = 0; r < s.region_names.size(); ++r) {
    py::dict reg, share, target;
    for (int b = 0; b < sky::kNumBands; ++b) {
      const std::string band(1, sky::kBandNames[b]);
      share[py::str(band)] = s.band_share(static_cast<int>(r), b);
      target[py::str(band)] = s.band_share_target(static_cast<int>(r), b);
    }
    reg["band_shares"] = share;
    reg["band_share_targets"] = target;
    reg["r_density_vs_wfd"] = s.density_ratio(static_cast<int>(r), 2);
    reg["r_density_vs_wfd_target"] = s.density_ratio_target(static_cast<int>(r), 2);
    regions[py::str(s.region_names[r])] = reg;
  }
  d["regions"] = regions;
  return d;
}

Run simulate(const py::object& config, const py::object& start, const py::object& nights,
             const py::object& years, std::uint64_t seed, const py::object& out) {
  const io::Config c = config_from(config);
  auto model = io::SurveyModel::build(c);
  if (!start.is_none()) model->start_mjd = astro::parse_time_mjd(py::str(start).cast<std::string>());
  if (!nights.is_none() && !years.is_none()) throw Error("give nights or years, not both");
  int n = 365;
  if (!nights.is_none()) {
    n = nights.cast<int>();
    if (n < 1 || n > limits::kMaxNights)
      throw Error(fmt::format("nights {} is out of range [1, {}]", n, limits::kMaxNights));
  } else if (!years.is_none()) {
    const double y = years.cast<double>();
    if (!(y > 0.0 && y <= limits::kMaxNights / 365.25))
      throw Error(fmt::format("years {} is out of range (0, {:g}]", y, limits::kMaxNights / 365.25));
    n = std::max(1, static_cast<int>(std::lround(y * 365.25)));
  }
  limits::check_memory(limits::simulation_bytes(model->grid.size(), n, 0), "the simulation");
  const std::string out_path = out.is_none() ? std::string() : py::str(out).cast<std::string>();
  std::optional<util::FileLock> lock;
  std::optional<io::OpsimDb> db;
  std::string partial;
  if (!out_path.empty()) {
    if (std::filesystem::exists(out_path)) throw Error(fmt::format("{} exists", out_path));
    lock.emplace(out_path);
    const std::filesystem::path p(out_path);
    partial = (p.parent_path() / ("." + p.filename().string() + ".partial")).string();
    std::filesystem::remove(partial);
  }
  sim::Simulator s(*model, seed, sim::sim_params_from(c));
  if (!out_path.empty()) {
    db.emplace(io::OpsimDb::create(partial, false));
    auto rows = sim::run_info(c, seed, model->start_mjd, s.scheduler());
    for (const auto& kv : sim::policy_info(0, s.scheduler())) rows.push_back(kv);
    rows.emplace_back("survey_nights", std::to_string(n));
    db->write_info(rows);
  }
  std::vector<io::VisitRow> visits;
  std::vector<io::NightRow> night_rows;
  try {
    for (int k = 0; k < n; ++k) {
      sim::NightResult r;
      {
        py::gil_scoped_release release;
        r = s.run_night(k);
        if (db) db->write_night(r.visits, r.explanations, r.row);
      }
      visits.insert(visits.end(), r.visits.begin(), r.visits.end());
      night_rows.push_back(r.row);
      // Ctrl-C: KeyboardInterrupt within a night's simulation (well under a second).
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    }
    if (db) {
      db->finish();
      db->close();
      db.reset();
      std::filesystem::rename(partial, out_path);
    }
  } catch (...) {
    db.reset();
    if (!partial.empty()) std::filesystem::remove(partial);
    throw;
  }
  Run run;
  run.visits = visit_arrays(visits);
  run.summary = summary_dict(sim::summarize(visits, night_rows, *model));
  run.nights = n;
  run.out = out_path;
  return run;
}

}  // namespace

void add_simulate(py::module_& m) {
  py::class_<Run>(m, "Run", "A simulated survey: .visits, .summary, .nights, .out.")
      .def_readonly("visits", &Run::visits,
                    "dict of numpy arrays (copies owned by Python) keyed by the OpSim column names; "
                    "pandas.DataFrame(run.visits) gives the observations table")
      .def_readonly("summary", &Run::summary,
                    "dict: visits, visits_per_band, open_shutter_fraction, median_airmass, wfd_pair_success, "
                    "footprint_balance, regions (band shares and densities against their targets), ...")
      .def_readonly("nights", &Run::nights, "survey length in nights")
      .def_readonly("out", &Run::out, "the database written, or '' when none was asked for")
      .def("__len__", [](const Run& r) { return py::len(r.visits["observationId"]); })
      .def("__repr__", [](const Run& r) -> std::string {
        return fmt::format("<fbsched.Run: {} nights, {} visits>", r.nights,
                           py::len(r.visits["observationId"]));
      });
  m.def("simulate", &simulate, py::arg("config") = py::none(), py::arg("start") = py::none(),
        py::arg("nights") = py::none(), py::arg("years") = py::none(), py::arg("seed") = 1,
        py::arg("out") = py::none(),
        "simulate(config=None, start=None, nights=None, years=None, seed=1, out=None) -> Run\n\n"
        "Simulates a survey (365 nights unless nights or years is given) from start (an MJD or ISO date; "
        "default the configuration's) with the weather seed. config: None, an fbsched.Config, a YAML path or "
        "a dict of overrides. With out, also writes the OpSim database there (the same file as `fbsched "
        "simulate --out`, renamed into place when complete). Releases the GIL while it runs; Ctrl-C raises "
        "KeyboardInterrupt.");
}

}  // namespace fbsched::python
