#pragma once
// Our eDE: an adaptive, parameter-free differential evolution (REFERENCE.md section 9). Success-history
// adaptation of F and CR with current-to-pbest/1 mutation and an archive of replaced parents (SHADE, Tanabe &
// Fukunaga 2013, after JADE, Zhang & Sanderson 2009), plus an entropy measure of population diversity
// (per-gene histogram entropy normalised to [0, 1]) that re-seeds the worst part of the population when
// diversity collapses. It minimises; coordinates with lower == upper are fixed (theta1 in the paper).
//
// Deterministic: every random draw of generation g comes from a stream seeded by (seed, g), trials of a
// generation are generated before any is evaluated, and selection runs in a fixed order, so the result does
// not depend on how a batch is evaluated (threads, MPI ranks). The whole state after a generation is a JSON
// checkpoint; resuming from it gives the same run as never stopping.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace fbsched::train {

using Vector = std::vector<double>;
// Evaluates a batch of points (any order, in parallel if it likes); returns one value per point.
using BatchEvaluator = std::function<std::vector<double>(const std::vector<Vector>&)>;

struct DeParams {
  int population = 50;
  int generations = 50;      // budget in generations (0: no limit)
  long max_evaluations = 0;  // budget in evaluations, initial population included (0: no limit)
  std::uint64_t seed = 1;
  Vector lower, upper;               // bounds per coordinate; lower == upper fixes it
  int memory_size = 10;              // SHADE's H
  double p_best_max = 0.2;           // p drawn uniformly in [2/NP, p_best_max]
  int histogram_bins = 10;           // for the diversity entropy
  double diversity_threshold = 0.2;  // re-seed when the mean normalised gene entropy falls below this
  double reseed_fraction = 0.3;      // the worst fraction re-drawn uniformly within the bounds
  // Points placed first in the initial population (clamped to the bounds; fixed coordinates take their
  // value), e.g. the policy in use, so the result is never worse on the objective than a known good point.
  std::vector<Vector> initial;
  // What is being optimised (objective, episodes, basis functions), for checkpoints: a checkpoint of another
  // objective's run is refused, never mixed in (its fitness values mean something else).
  std::string context;
  void validate() const;
};

struct DeGeneration {
  int generation = 0;  // 0: the initial population
  long evaluations = 0;
  double best = 0.0, mean = 0.0, diversity = 0.0;
  Vector best_x;
  bool reseeded = false;
};

struct DeState {
  int generation = 0;
  long evaluations = 0;
  std::vector<Vector> population, archive;
  std::vector<double> fitness;
  std::vector<double> memory_cr, memory_f;
  int memory_index = 0;
  std::vector<DeGeneration> history;
};

class DifferentialEvolution {
 public:
  explicit DifferentialEvolution(DeParams params);

  // Runs to the budget from a fresh start, or from the checkpoint file if it exists (which must have been
  // written with the same parameters); writes the checkpoint after every generation when a path is given.
  // progress (optional) is called after every generation.
  DeState run(const BatchEvaluator& evaluate, const std::string& checkpoint_path = "",
              const std::function<void(const DeGeneration&)>& progress = {}) const;

  // The pieces, for tests and custom drivers.
  DeState initial(const BatchEvaluator& evaluate) const;
  void step(DeState& state, const BatchEvaluator& evaluate) const;
  bool done(const DeState& state) const;
  double diversity(const std::vector<Vector>& population) const;

  const DeParams& params() const { return p_; }

 private:
  DeGeneration summarize(const DeState& s, bool reseeded) const;
  DeParams p_;
};

// Checkpoint files (JSON; written to a temporary file and renamed, so never half-written).
void save_checkpoint(const std::string& path, const DeParams& params, const DeState& state);
// Throws Error when the file is corrupt or was written with other parameters.
DeState load_checkpoint(const std::string& path, const DeParams& params);

}  // namespace fbsched::train
