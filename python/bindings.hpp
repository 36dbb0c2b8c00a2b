#pragma once
#include <fmt/format.h>

#include "fbsched/util/error.hpp"
// Shared by the Python bindings (issue 14): registration of each part, and the conversions between the
// library's values and Python's.
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

#include "fbsched/io/config.hpp"
#include "fbsched/io/opsim_db.hpp"
#include "fbsched/io/survey_model.hpp"
#include "fbsched/sim/summary.hpp"
#include "fbsched/sim/survey_run.hpp"

namespace fbsched::python {

namespace py = pybind11;

void add_config(py::module_& m);
void add_simulate(py::module_& m);
void add_metrics(py::module_& m);
void add_plugins(py::module_& m);
void add_survey(py::module_& m);
void add_train(py::module_& m);

// JSON to Python objects (dict, list, float, int, str, None) through Python's json module, so the dict has
// exactly the keys and values of the command line's --json output.
py::object to_python(const nlohmann::json& j);

// The configuration a call names: None (the defaults), a Config, a path to a YAML file, or a dict of
// overrides (nested like the YAML). Validated completely, as every command does.
io::Config config_from(const py::object& config);

// OpSim columns (REFERENCE.md section 11) as numpy arrays keyed by column name: copies, owned by Python.
py::dict visit_arrays(const std::vector<sim::VisitRow>& v);
// One visit's columns as a dict of Python numbers and strings.
py::dict visit_dict(const sim::VisitRow& v);
// The survey length from nights or years (365 when neither), checked as the command line does.
int survey_nights(const py::object& nights, const py::object& years);
// A survey run's options and store from the arguments simulate() and Survey() share (start, nights or
// years, seed, out with resume or force), checked as the command line checks them.
struct RunArgs {
  sim::RunOptions options;
  sim::SurveyRun::StoreFactory store;  // empty: no database
};
RunArgs run_args(const io::Config& config, const io::SurveyModel& model, const py::object& start,
                 const py::object& nights, const py::object& years, const py::object& seed,
                 const py::object& out, bool resume, bool force);
// A seed: an int from 0 to 2^63 - 1, as the command line's (issue 23: 2**63 was taken); an Error naming the
// argument otherwise.
std::uint64_t seed_arg(const py::object& seed);
// An argument converted, or an Error naming it and what was given (not pybind11's "Unable to cast").
template <typename T>
T arg_as(const py::object& o, const char* name, const char* expected) {
  try {
    return o.cast<T>();
  } catch (const py::cast_error&) {
    throw Error(fmt::format("{}: expected {}, got {}", name, expected,
                            py::str(py::type::of(o).attr("__name__")).cast<std::string>()));
  }
}
// A survey's summary (`fbsched simulate`'s) as a dict.
py::dict summary_dict(const sim::Summary& s);

}  // namespace fbsched::python
