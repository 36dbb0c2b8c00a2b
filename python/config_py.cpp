// fbsched.Config: the configuration, loaded and validated as the command line does.
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "fbsched/setup/validate.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::python {

io::Config config_from(const py::object& config) {
  if (config.is_none()) return setup::load_validated_config("");
  if (py::isinstance<io::Config>(config)) {
    io::Config c = config.cast<io::Config>();
    setup::validate_config(c);
    return c;
  }
  if (py::isinstance<py::str>(config)) return setup::load_validated_config(config.cast<std::string>());
  if (py::isinstance<py::dict>(config)) {
    // A dict is JSON, and JSON is YAML: merged over the defaults like a file, with the same checks.
    const std::string text = py::module_::import("json").attr("dumps")(config).cast<std::string>();
    io::Config c = io::Config::from_text(text, "<dict>");
    setup::validate_config(c);
    return c;
  }
  throw Error("config must be None, an fbsched.Config, a path to a YAML file, or a dict of overrides");
}

void add_config(py::module_& m) {
  py::class_<io::Config>(
      m, "Config",
      "The effective configuration: the compiled-in defaults (config/defaults.yaml) with a "
      "YAML file and/or a nested dict of overrides merged over them. Validated completely "
      "on construction (unknown keys, wrong types, ranges, names), raising fbsched.Error.")
      .def(py::init([](const py::object& path, const py::object& overrides) {
             io::Config c = path.is_none() ? io::Config() : io::Config::from_file(path.cast<std::string>());
             if (!overrides.is_none()) {
               if (!py::isinstance<py::dict>(overrides)) throw Error("overrides must be a dict");
               const std::string text =
                   py::module_::import("json").attr("dumps")(overrides).cast<std::string>();
               c.merge_text(text, "<dict>");
             }
             setup::validate_config(c);
             return c;
           }),
           py::arg("path") = py::none(), py::arg("overrides") = py::none(),
           "Config(path=None, overrides=None): the defaults, then the YAML file at path, then overrides (a "
           "nested dict such as {'scheduler': {'theta': [1, 11, 0.2, 8, 1, 0.5]}}).")
      .def("dump", &io::Config::dump,
           "The complete effective configuration as YAML (as `fbsched config --dump`).")
      .def(
          "flatten",
          [](const io::Config& c) {
            py::dict d;
            for (const auto& [k, v] : c.flatten()) d[py::str(k)] = v;
            return d;
          },
          "Every key path (e.g. 'scheduler.theta') with its value as text, as recorded in a database's info "
          "table.")
      .def("__repr__", [](const io::Config&) { return std::string("<fbsched.Config>"); });
}

}  // namespace fbsched::python
