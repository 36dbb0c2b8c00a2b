#include "fbsched/train/de_job.hpp"

#include <fmt/format.h>

#include "fbsched/util/error.hpp"
#include "fbsched/util/parallel.hpp"

namespace fbsched::train {

DeJob::DeJob(const io::Config& config, const DeJobOptions& o) : model_(io::SurveyModel::build(config)) {
  const io::ConfigView tc = config["train"];
  episodes_ = episodes_from(tc["episodes"], model_->start_mjd);
  if (o.start_mjd)
    for (Episode& e : episodes_) e.start_mjd = *o.start_mjd;
  if (o.nights > 0)
    for (Episode& e : episodes_) e.nights = o.nights;
  if (o.hours >= 0.0)
    for (Episode& e : episodes_) e.hours = o.hours;
  if (!o.seeds.empty()) {
    const Episode e0 = episodes_[0];
    episodes_.clear();
    for (std::uint64_t s : o.seeds) episodes_.push_back({e0.start_mjd, e0.nights, e0.hours, s});
  }
  objective_ = o.objective.empty() ? tc.text("objective") : o.objective;
  dp_ = de_params_from(config, dim());
  if (o.population) dp_.population = *o.population;
  if (o.generations) dp_.generations = *o.generations;
  if (o.max_evaluations) dp_.max_evaluations = *o.max_evaluations;
  if (o.seed) dp_.seed = *o.seed;
  if (dp_.generations < 0 || dp_.max_evaluations < 0)
    throw Error("generations and max_evaluations must be non-negative");
  if (dp_.generations == 0 && dp_.max_evaluations == 0)
    throw Error("give a budget: generations or max_evaluations above 0");
  dp_.validate();  // here, not at the first generation: a front end fails before it starts anything
  threads_ = o.threads > 0 ? o.threads : util::hardware_threads();
  if (threads_ > 256) throw Error(fmt::format("threads {} is out of range [1, 256]", threads_));
  std::string eps;
  for (const Episode& e : episodes_)
    eps += fmt::format("{}{:.6f}/{}/{:g}/{}", eps.empty() ? "" : ",", e.start_mjd, e.nights, e.hours, e.seed);
  dp_.context = fmt::format("objective {}; episodes {}; basis functions {}",
                            o.objective_label.empty() ? objective_ : o.objective_label, eps,
                            fmt::join(model_->scheduler.basis_functions, ","));
  f_ = std::make_unique<ThetaObjective>(*model_, episodes_, objective_);
}

BatchEvaluator DeJob::local_evaluator() const {
  const ThetaObjective* f = f_.get();
  return threaded_evaluator([f](const Vector& x) { return -(*f)(x); }, threads_);
}

DeState DeJob::run(const BatchEvaluator& evaluate, const std::string& checkpoint,
                   const std::function<void(const DeGeneration&)>& progress) const {
  const DifferentialEvolution de(dp_);
  return de.run(evaluate, checkpoint, progress);
}

std::string DeJob::history_csv(const DeState& s) const {
  std::string csv = "generation,evaluations,best,mean,diversity,reseeded";
  for (std::size_t k = 0; k < dim(); ++k) csv += fmt::format(",theta{}", k + 1);
  csv += "\n";
  for (const DeGeneration& h : s.history) {
    csv += fmt::format("{},{},{:.9g},{:.9g},{:.6f},{}", h.generation, h.evaluations, -h.best, -h.mean,
                       h.diversity, h.reseeded ? 1 : 0);
    for (double t : h.best_x) csv += fmt::format(",{:.9g}", t);
    csv += "\n";
  }
  return csv;
}

}  // namespace fbsched::train
