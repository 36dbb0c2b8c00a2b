// `import fbsched`: the Feature-Based scheduler from Python (issue 14). The same library as the command
// line; names and units as in the C++ API and the OpSim schema.
#include "bindings.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::python {

py::object to_python(const nlohmann::json& j) {
  // Imported per call (a dictionary lookup): a static Python object would be released after the
  // interpreter has finalised.
  return py::module_::import("json").attr("loads")(j.dump());
}

}  // namespace fbsched::python

PYBIND11_MODULE(fbsched, m) {
  namespace py = pybind11;
  m.doc() =
      "fbsched: the Feature-Based telescope scheduler (Naghib et al. 2019, AJ 157:151) and survey "
      "simulator.\n\n"
      "Configuration: fbsched.Config (defaults, a YAML file, or a nested dict of overrides).\n"
      "Whole runs: fbsched.simulate(...) -> Run with .visits (numpy arrays by OpSim column) and .summary.\n"
      "Stepping: fbsched.Survey(...) with next(), conditions(), policy(), execute(), observe().\n"
      "Plug-ins: fbsched.register_basis_function(name, fn), fbsched.register_constraint(name, fn).\n"
      "Training: fbsched.train_de(objective) with a spec string or a Python callable.\n"
      "Metrics: fbsched.metrics(path, nside=64) -> the dict of `fbsched metrics --json`.\n"
      "Errors: fbsched.Error (a ValueError) with the command line's one-line message.";
  m.attr("__version__") = FBSCHED_VERSION;
  // Every bad input raises fbsched.Error carrying the same one-line message as the command line.
  // Never destroyed: it lives as long as the interpreter, which owns the type (no release at exit).
  static auto* error = new py::exception<fbsched::Error>(m, "Error", PyExc_ValueError);
  error->attr("__doc__") =
      "Bad input (a missing file, an unknown configuration key, a value out of range, a corrupt database, "
      "impossible dates): a ValueError whose message is the command line's one-line message naming the "
      "problem.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const fbsched::Error& e) {
      PyErr_SetString(error->ptr(), e.what());
    }
  });
  fbsched::python::add_config(m);
  fbsched::python::add_simulate(m);
  fbsched::python::add_metrics(m);
  fbsched::python::add_plugins(m);
  fbsched::python::add_survey(m);
  fbsched::python::add_train(m);
}
