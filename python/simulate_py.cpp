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
#include "fbsched/io/model_config.hpp"
#include "fbsched/io/opsim_db.hpp"
#include "fbsched/io/run_info.hpp"
#include "fbsched/io/survey_model.hpp"
#include "fbsched/io/survey_output.hpp"
#include "fbsched/sim/record_columns.hpp"
#include "fbsched/sim/simulator.hpp"
#include "fbsched/sim/summary.hpp"
#include "fbsched/sim/survey_run.hpp"
#include "fbsched/util/error.hpp"
#include "fbsched/util/file_lock.hpp"
#include "fbsched/util/limits.hpp"

namespace fbsched::python {
py::dict visit_arrays(const std::vector<sim::VisitRow>& v) {
  py::dict d;
  sim::for_each_column([&](const char* name, auto get) {
    using T = decltype(get(std::declval<const sim::VisitRow&>()));
    if constexpr (std::is_same_v<T, std::string>) {
      py::list l;
      for (const auto& x : v) l.append(get(x));
      d[name] = py::module_::import("numpy").attr("array")(l, py::arg("dtype") = "U");
    } else {
      py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
      T* w = a.mutable_data();
      for (std::size_t i = 0; i < v.size(); ++i) w[i] = get(v[i]);
      d[name] = a;
    }
  });
  return d;
}

py::dict visit_dict(const sim::VisitRow& v) {
  py::dict d;
  sim::for_each_column([&](const char* name, auto get) { d[name] = get(v); });
  return d;
}

py::dict summary_dict(const sim::Summary& s) {
  py::dict d;
  d["visits"] = s.visits;
  py::dict bands;
  for (int b = 0; b < sky::kNumBands; ++b)
    if (s.band_names.present(b)) bands[py::str(s.band_names.str(b))] = s.band_visits[b];
  d["visits_per_band"] = bands;
  d["nights"] = s.nights;
  d["nights_observed"] = s.nights_observed;
  d["nights_cloudy"] = s.nights_cloudy;
  d["nights_down"] = s.nights_down;
  d["open_shutter_fraction"] = s.open_shutter_fraction;
  d["exposure_per_open_dome"] = s.exposure_per_open_dome;
  d["median_airmass"] = s.median_airmass;
  d["visits_per_observed_night"] = s.visits_per_observed_night;
  d["wfd_pair_success"] = s.wfd_pair_success();
  d["deep_drilling_fraction"] = s.deep_drilling_fraction;
  d["footprint_balance"] = s.footprint_balance();
  py::dict regions;
  for (std::size_t r = 0; r < s.region_names.size(); ++r) {
    py::dict reg, share, target;
    for (int b = 0; b < sky::kNumBands; ++b) {
      if (!s.band_names.present(b)) continue;
      const std::string band = s.band_names.str(b);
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

namespace {

// The result of fbsched.simulate.
struct Run {
  py::dict visits;
  py::dict summary;
  int nights = 0;
  std::string out;
};

Run simulate(const py::object& config, const py::object& start, const py::object& nights,
             const py::object& years, const py::object& seed_obj, const py::object& out, bool resume,
             bool force) {
  const io::Config c = config_from(config);
  auto model = io::SurveyModel::build(c);
  RunArgs ra = run_args(c, *model, start, nights, years, seed_obj, out, resume, force);
  const sim::RunOptions& ro = ra.options;
  sim::SurveyRun run(*model, io::sim_params_from(c), ro, ra.store);
  while (!run.done()) {
    {
      py::gil_scoped_release release;
      run.step();
    }
    // Ctrl-C: KeyboardInterrupt within a night's simulation (well under a second).
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
  run.finish();
  Run result;
  // A resumed survey's summary and visits are the whole survey's, as `fbsched simulate --resume` prints.
  const std::vector<sim::VisitRow> visits = run.visits();
  result.visits = visit_arrays(visits);
  result.summary = summary_dict(run.summary());
  result.nights = ro.nights;
  if (run.store()) result.out = dynamic_cast<io::SurveyOutput&>(*run.store()).path();
  return result;
}

}  // namespace

int survey_nights(const py::object& nights, const py::object& years) {
  std::optional<long long> n;
  std::optional<double> y;
  if (!nights.is_none()) {
    if (py::isinstance<py::bool_>(nights) || !py::isinstance<py::int_>(nights))
      throw Error(fmt::format("nights: expected an int, got {}",
                              py::str(py::type::of(nights).attr("__name__")).cast<std::string>()));
    n = arg_as<long long>(nights, "nights", "an int");
  }
  if (!years.is_none()) y = arg_as<double>(years, "years", "a number");
  return sim::RunOptions::nights_from(n, y);
}

RunArgs run_args(const io::Config& config, const io::SurveyModel& model, const py::object& start,
                 const py::object& nights, const py::object& years, const py::object& seed,
                 const py::object& out, bool resume, bool force) {
  RunArgs ra;
  sim::RunOptions& ro = ra.options;
  ro.seed = seed_arg(seed);
  if (!start.is_none()) ro.start_mjd = astro::parse_time_mjd(py::str(start).cast<std::string>());
  ro.nights = survey_nights(nights, years);
  ro.keep_records = true;
  if ((resume || force) && out.is_none()) throw Error("resume and force need out, a database path");
  if (!out.is_none()) {
    io::SurveyOutputOptions o;
    o.nights = ro.nights;
    o.resume = resume;
    o.force = force;
    ra.store = io::database_store(py::str(out).cast<std::string>(), config, model, ro.seed, o);
  }
  return ra;
}

std::uint64_t seed_arg(const py::object& seed) {
  if (py::isinstance<py::bool_>(seed) || !py::isinstance<py::int_>(seed))
    throw Error(fmt::format("seed: expected an int, got {}",
                            py::str(py::type::of(seed).attr("__name__")).cast<std::string>()));
  const py::int_ v = seed;
  if (v < py::int_(0) || v > py::int_(INT64_MAX))
    throw Error(
        fmt::format("seed {} is out of range [0, 9223372036854775807]", py::str(seed).cast<std::string>()));
  return seed.cast<std::uint64_t>();
}

void add_simulate(py::module_& m) {
  py::class_<Run>(m, "Run", "A simulated survey: .visits, .summary, .nights, .out.")
      .def_readonly("visits", &Run::visits,
                    "dict of numpy arrays (copies owned by Python) keyed by the OpSim column names; "
                    "pandas.DataFrame(run.visits) gives the observations table")
      .def_readonly("summary", &Run::summary,
                    "dict: visits, visits_per_band, open_shutter_fraction (the paper's: exposure / (slew + "
                    "visit time)), "
                    "exposure_per_open_dome, median_airmass, wfd_pair_success, "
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
        py::arg("out") = py::none(), py::arg("resume") = false, py::arg("force") = false,
        "simulate(config=None, start=None, nights=None, years=None, seed=1, out=None, resume=False, "
        "force=False) -> Run\n\n"
        "Simulates a survey (365 nights unless nights or years is given) from start (an MJD or ISO date; "
        "default the configuration's) with the weather seed. config: None, an fbsched.Config, a YAML path or "
        "a dict of overrides. With out, also writes the OpSim database there (the same file as `fbsched "
        "simulate --out`, moved into place after its first night); resume continues the database at out (as "
        "`fbsched simulate --resume`: the same configuration and seed, its nights replayed; Run then holds "
        "the whole survey), force replaces one. Releases the GIL while it runs; Ctrl-C raises "
        "KeyboardInterrupt.");
}

}  // namespace fbsched::python
