// fbsched.train_de: the eDE of `fbsched train de` from Python (issue 14), with the objective a spec string
// (as on the command line) or a Python callable scoring an episode's visits. The episodes run on the C++
// evaluator's threads with the GIL released; a Python objective takes the GIL only while it runs.
#include <fmt/format.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>

#include "bindings.hpp"
#include "fbsched/io/survey_model.hpp"
#include "fbsched/train/de_job.hpp"
#include "fbsched/train/parallel.hpp"
#include "fbsched/train/trainer.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::python {
namespace {

// A Python callable as a mission objective: fn(visits) -> float, higher is better, visits the episode's
// OpSim columns as numpy arrays (copies).
class PyObjective final : public train::Objective {
 public:
  PyObjective(std::string name, PyObject* fn) : name_(std::move(name)), fn_(fn) {}
  std::string name() const override { return name_; }
  double score(const train::EpisodeResult& e) const override {
    py::gil_scoped_acquire gil;
    const py::object r = py::reinterpret_borrow<py::function>(fn_)(visit_arrays(e.visits));
    double v = NAN;
    try {
      v = r.cast<double>();
    } catch (const py::cast_error&) {
    }
    if (!std::isfinite(v))
      throw Error(fmt::format("objective '{}' must return a finite number, got {}", name_,
                              py::repr(r).cast<std::string>().substr(0, 80)));
    return v;
  }

 private:
  std::string name_;
  PyObject* fn_;
};

py::dict train_de(const py::object& objective, const py::object& config, const py::object& threads,
                  const py::object& population, const py::object& generations,
                  const py::object& max_evaluations, const py::object& seed, const py::object& checkpoint,
                  const py::object& progress) {
  const io::Config c = config_from(config);
  train::DeJobOptions jo;
  // A callable is registered under a name of its own for this call; the callable is held (never released:
  // the objective registry outlives the interpreter) by a reference taken here.
  if (objective.is_none()) {
    jo.objective = "";
  } else if (py::isinstance<py::str>(objective)) {
    jo.objective = objective.cast<std::string>();
  } else if (PyCallable_Check(objective.ptr())) {
    static std::atomic<int> serial{0};
    jo.objective = fmt::format("python{}", ++serial);
    jo.objective_label = "python";
    PyObject* fn = objective.ptr();
    Py_INCREF(fn);
    const std::string name = jo.objective;
    train::register_objective(
        name, [name, fn](const train::ObjectiveContext&) { return std::make_unique<PyObjective>(name, fn); });
  } else {
    throw Error(
        "objective must be None, a spec string such as 'U2' or 'footprint_balance:3,U2:1', or a "
        "callable scoring an episode's visits");
  }
  if (!population.is_none()) jo.population = population.cast<int>();
  if (!generations.is_none()) jo.generations = generations.cast<int>();
  if (!max_evaluations.is_none()) jo.max_evaluations = max_evaluations.cast<long>();
  if (!seed.is_none()) jo.seed = seed.cast<std::uint64_t>();
  if (!threads.is_none()) {
    jo.threads = threads.cast<int>();
    if (jo.threads < 1) throw Error(fmt::format("threads {} is out of range [1, 256]", jo.threads));
  }
  const train::DeJob job(c, jo);
  const train::BatchEvaluator evaluate = job.local_evaluator();
  const std::string cp = checkpoint.is_none() ? std::string() : py::str(checkpoint).cast<std::string>();
  train::DeState s;
  {
    py::gil_scoped_release release;
    s = job.run(evaluate, cp, [&](const train::DeGeneration& g) {
      py::gil_scoped_acquire gil;
      if (!progress.is_none())
        progress(py::dict(py::arg("generation") = g.generation, py::arg("evaluations") = g.evaluations,
                          py::arg("best") = -g.best, py::arg("mean") = -g.mean, py::arg("theta") = g.best_x));
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    });
  }
  py::list history;
  for (const train::DeGeneration& h : s.history)
    history.append(py::dict(py::arg("generation") = h.generation, py::arg("evaluations") = h.evaluations,
                            py::arg("best") = -h.best, py::arg("mean") = -h.mean,
                            py::arg("diversity") = h.diversity, py::arg("reseeded") = h.reseeded,
                            py::arg("theta") = h.best_x));
  const train::DeGeneration& best = s.history.back();
  py::dict out;
  out["theta"] = best.best_x;
  out["objective"] = -best.best;
  out["evaluations"] = best.evaluations;
  out["generations"] = best.generation;
  out["basis_functions"] = job.model().scheduler.basis_functions;
  out["history"] = history;
  return out;
}

}  // namespace

void add_train(py::module_& m) {
  m.def("train_de", &train_de, py::arg("objective") = py::none(), py::arg("config") = py::none(),
        py::arg("threads") = py::none(), py::arg("population") = py::none(),
        py::arg("generations") = py::none(), py::arg("max_evaluations") = py::none(),
        py::arg("seed") = py::none(), py::arg("checkpoint") = py::none(), py::arg("progress") = py::none(),
        "train_de(objective=None, config=None, threads=None, population=None, generations=None, "
        "max_evaluations=None, seed=None, checkpoint=None, progress=None) -> dict\n\n"
        "Trains theta by the adaptive differential evolution of `fbsched train de` (paper section 3.2) on "
        "the configuration's train.episodes. objective: None (train.objective), a spec string as on the "
        "command line, or a callable fn(visits) -> float (higher is better; visits: the episode's OpSim "
        "columns as numpy arrays), called on the evaluator's threads with the GIL held only while it runs. "
        "The others override train.de; checkpoint resumes and saves the run; progress(dict) is called "
        "after every generation. Returns theta, objective, evaluations, generations, basis_functions and "
        "history (one dict per generation).");
}

}  // namespace fbsched::python
