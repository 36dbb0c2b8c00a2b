// fbsched.metrics: the metrics of a database as the dict of `fbsched metrics --json`.
#include "bindings.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/io/visit_table_reader.hpp"
#include "fbsched/metrics/metrics.hpp"
#include "fbsched/metrics/metrics_json.hpp"
#include "fbsched/metrics/paper.hpp"

namespace fbsched::python {

void add_metrics(py::module_& m) {
  m.def(
      "metrics",
      [](const std::string& path, int nside, const py::object& config, bool paper, bool skip_bad_rows) {
        const io::Config c = config_from(config);
        nlohmann::json j;
        {
          py::gil_scoped_release release;
          const metrics::MetricsParams p = io::metrics_params_from(c, nside);
          const metrics::VisitTable t = io::read_visit_table(path, {skip_bad_rows, p.band_names});
          j = metrics::to_json(metrics::compute_metrics(t, p));
          j["skipped_rows"] = t.skipped_rows;
          if (paper) j["paper"] = metrics::paper_comparison(j);
        }
        return to_python(j);
      },
      py::arg("path"), py::arg("nside") = 64, py::arg("config") = py::none(), py::arg("paper") = false,
      py::arg("skip_bad_rows") = false,
      "metrics(path, nside=64, config=None, paper=False, skip_bad_rows=False) -> dict: the survey metrics of "
      "any OpSim database (Table 5 and Table 6 figures, pairs, gaps), the same nested dict as `fbsched "
      "metrics --json` (with paper=True, the paper's tables beside them under 'paper').");
}

}  // namespace fbsched::python
