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
#include "fbsched/io/opsim_columns.hpp"
#include "fbsched/io/opsim_db.hpp"
#include "fbsched/io/survey_model.hpp"
#include "fbsched/sim/run_info.hpp"
#include "fbsched/sim/simulator.hpp"
#include "fbsched/sim/summary.hpp"
#include "fbsched/sim/survey_output.hpp"
#include "fbsched/util/error.hpp"
#include "fbsched/util/file_lock.hpp"
#include "fbsched/util/limits.hpp"

namespace fbsched::python {
py::dict visit_arrays(const std::vector<io::VisitRow>& v) {
  py::dict d;
  io::for_each_column([&](const char* name, auto get) {
    using T = decltype(get(std::declval<const io::VisitRow&>()));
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

py::dict visit_dict(const io::VisitRow& v) {
  py::dict d;
  io::for_each_column([&](const char* name, auto get) { d[name] = get(v); });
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
  const std::uint64_t seed = seed_arg(seed_obj);
  const io::Config c = config_from(config);
  auto model = io::SurveyModel::build(c);
  if (!start.is_none()) model->start_mjd = astro::parse_time_mjd(py::str(start).cast<std::string>());
  const int n = survey_nights(nights, years);
  limits::check_memory(limits::simulation_bytes(model->grid.size(), n, 0), "the simulation");
  if ((resume || force) && out.is_none()) throw Error("resume and force need out, a database path");
  sim::Simulator s(*model, seed, sim::sim_params_from(c));
  std::optional<sim::SurveyOutput> output;
  if (!out.is_none()) {
    sim::SurveyOutputOptions o;
    o.nights = n;
    o.resume = resume;
    o.force = force;
    output.emplace(py::str(out).cast<std::string>(), c, *model, s, seed, o);
  }
  const int first = output ? output->first_night() : 0;
  std::vector<io::VisitRow> visits;
  std::vector<io::NightRow> night_rows;
  for (int k = first; k < n; ++k) {
    sim::NightResult r;
    {
      py::gil_scoped_release release;
      r = s.run_night(k);
      if (output) output->write_night(r);
    }
    visits.insert(visits.end(), r.visits.begin(), r.visits.end());
    night_rows.push_back(r.row);
    // Ctrl-C: KeyboardInterrupt within a night's simulation (well under a second).
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
  Run run;
  if (output) {
    output->finish();
    // A resumed survey's summary and visits are the whole survey's, as `fbsched simulate --resume` prints.
    if (first > 0) {
      visits = output->db().visits();
      night_rows = output->db().nights();
    }
    run.out = output->path();
  }
  run.visits = visit_arrays(visits);
  run.summary = summary_dict(sim::summarize(visits, night_rows, *model));
  run.nights = n;
  return run;
}

}  // namespace

int survey_nights(const py::object& nights, const py::object& years) {
  if (!nights.is_none() && !years.is_none()) throw Error("give nights or years, not both");
  if (!nights.is_none()) {
    if (py::isinstance<py::bool_>(nights) || !py::isinstance<py::int_>(nights))
      throw Error(fmt::format("nights: expected an int, got {}",
                              py::str(py::type::of(nights).attr("__name__")).cast<std::string>()));
    const long long n = arg_as<long long>(nights, "nights", "an int");
    if (n < 1 || n > limits::kMaxNights)
      throw Error(fmt::format("nights {} is out of range [1, {}]", n, limits::kMaxNights));
    return static_cast<int>(n);
  }
  if (!years.is_none()) {
    const double y = arg_as<double>(years, "years", "a number");
    if (!(y > 0.0 && y <= limits::kMaxNights / 365.25))
      throw Error(fmt::format("years {} is out of range (0, {:g}]", y, limits::kMaxNights / 365.25));
    if (y * 365.25 < 0.5) throw Error(fmt::format("years {:g} is less than one night", y));
    return static_cast<int>(std::lround(y * 365.25));
  }
  return 365;
}

std::uint64_t seed_arg(const py::object& seed) {
  if (py::isinstance<py::bool_>(seed) || !py::isinstance<py::int_>(seed))
    throw Error(fmt::format("seed: expected an int, got {}",
                            py::str(py::type::of(seed).attr("__name__")).cast<std::string>()));
  const py::int_ v = seed;
  if (v < py::int_(0) || v > py::int_(INT64_MAX))
    throw Error(fmt::format("seed {} is out of range [0, 9223372036854775807]", py::str(seed).cast<std::string>()));
  return seed.cast<std::uint64_t>();
}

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
