#include "fbsched/train/de.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numeric>

#include "fbsched/util/error.hpp"
#include "fbsched/util/files.hpp"
#include "fbsched/util/random.hpp"

namespace fbsched::train {
namespace {

using util::uniform01;

constexpr double kPi = 3.14159265358979323846;

int uniform_int(std::mt19937_64& g, int n) {
  return std::min(n - 1, static_cast<int>(uniform01(g) * n));
}

// Cauchy(loc, scale) by inversion.
double cauchy(std::mt19937_64& g, double loc, double scale) {
  return loc + scale * std::tan(kPi * (uniform01(g) - 0.5));
}

bool is_fixed(const DeParams& p, std::size_t j) {
  return p.lower[j] == p.upper[j];
}

Vector random_point(const DeParams& p, std::mt19937_64& g) {
  Vector x(p.lower.size());
  for (std::size_t j = 0; j < x.size(); ++j)
    x[j] = is_fixed(p, j) ? p.lower[j] : p.lower[j] + (p.upper[j] - p.lower[j]) * uniform01(g);
  return x;
}

void check_values(const std::vector<double>& f, std::size_t n) {
  if (f.size() != n) throw Error(fmt::format("optimizer: {} values returned for {} points", f.size(), n));
}

}  // namespace

void DeParams::validate() const {
  if (population < 5) throw Error("de: population must be at least 5");
  if (generations < 0 || max_evaluations < 0) throw Error("de: the budget must be non-negative");
  if (generations == 0 && max_evaluations == 0)
    throw Error("de: give a budget in generations or evaluations");
  if (lower.empty() || lower.size() != upper.size())
    throw Error("de: bounds must have one value per coordinate");
  for (std::size_t j = 0; j < lower.size(); ++j)
    if (!(std::isfinite(lower[j]) && std::isfinite(upper[j]) && lower[j] <= upper[j]))
      throw Error(fmt::format("de: bad bounds for coordinate {}: [{}, {}]", j + 1, lower[j], upper[j]));
  for (const Vector& x : initial) {
    if (x.size() != lower.size())
      throw Error(
          fmt::format("de: an initial point has {} values for {} coordinates", x.size(), lower.size()));
    for (double v : x)
      if (!std::isfinite(v)) throw Error("de: initial points must be finite");
  }
  if (memory_size < 1) throw Error("de: memory_size must be at least 1");
  if (!(p_best_max > 0.0 && p_best_max <= 1.0)) throw Error("de: p_best_max must be in (0, 1]");
  if (histogram_bins < 2) throw Error("de: histogram_bins must be at least 2");
  if (!(diversity_threshold >= 0.0 && diversity_threshold < 1.0))
    throw Error("de: diversity_threshold must be in [0, 1)");
  if (!(reseed_fraction >= 0.0 && reseed_fraction < 1.0))
    throw Error("de: reseed_fraction must be in [0, 1)");
}

DifferentialEvolution::DifferentialEvolution(DeParams params) : p_(std::move(params)) {
  p_.validate();
}

double DifferentialEvolution::diversity(const std::vector<Vector>& pop) const {
  // Mean over the free genes of the histogram entropy of the population's values, normalised by log(bins).
  const int bins = p_.histogram_bins;
  double sum = 0.0;
  int genes = 0;
  std::vector<int> count(bins);
  for (std::size_t j = 0; j < p_.lower.size(); ++j) {
    if (is_fixed(p_, j)) continue;
    std::fill(count.begin(), count.end(), 0);
    const double w = p_.upper[j] - p_.lower[j];
    for (const Vector& x : pop) {
      const int b = static_cast<int>((x[j] - p_.lower[j]) / w * bins);
      ++count[std::clamp(b, 0, bins - 1)];
    }
    double h = 0.0;
    for (int c : count)
      if (c > 0) {
        const double q = static_cast<double>(c) / static_cast<double>(pop.size());
        h -= q * std::log(q);
      }
    // The most a population of this size can spread over the bins.
    const double h_max = std::log(static_cast<double>(std::min<std::size_t>(bins, pop.size())));
    sum += h_max > 0.0 ? h / h_max : 0.0;
    ++genes;
  }
  return genes > 0 ? sum / genes : 0.0;
}

DeGeneration DifferentialEvolution::summarize(const DeState& s, bool reseeded) const {
  DeGeneration g;
  g.generation = s.generation;
  g.evaluations = s.evaluations;
  const auto best = std::min_element(s.fitness.begin(), s.fitness.end());
  g.best = *best;
  g.best_x = s.population[static_cast<std::size_t>(best - s.fitness.begin())];
  g.mean = std::accumulate(s.fitness.begin(), s.fitness.end(), 0.0) / static_cast<double>(s.fitness.size());
  g.diversity = diversity(s.population);
  g.reseeded = reseeded;
  return g;
}

DeState DifferentialEvolution::initial(const BatchEvaluator& evaluate) const {
  DeState s;
  std::mt19937_64 g = util::make_stream(p_.seed, util::Stream::kOptimizer, 0);
  for (int i = 0; i < p_.population; ++i) s.population.push_back(random_point(p_, g));
  // Given points replace the first random ones (drawn all the same, so the others do not depend on them).
  for (std::size_t i = 0; i < p_.initial.size() && i < s.population.size(); ++i)
    for (std::size_t j = 0; j < p_.lower.size(); ++j)
      s.population[i][j] =
          is_fixed(p_, j) ? p_.lower[j] : std::clamp(p_.initial[i][j], p_.lower[j], p_.upper[j]);
  s.fitness = evaluate(s.population);
  check_values(s.fitness, s.population.size());
  s.evaluations = p_.population;
  s.memory_cr.assign(p_.memory_size, 0.5);
  s.memory_f.assign(p_.memory_size, 0.5);
  s.history.push_back(summarize(s, false));
  return s;
}

bool DifferentialEvolution::done(const DeState& s) const {
  if (p_.generations > 0 && s.generation >= p_.generations) return true;
  if (p_.max_evaluations > 0 && s.evaluations + p_.population > p_.max_evaluations) return true;
  return false;
}

void DifferentialEvolution::step(DeState& s, const BatchEvaluator& evaluate) const {
  const int np = p_.population;
  const std::size_t dim = p_.lower.size();
  std::mt19937_64 g = util::make_stream(p_.seed, util::Stream::kOptimizer, s.generation + 1);

  // Ranks for the p-best choice (ties by index: deterministic).
  std::vector<int> order(np);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return s.fitness[a] < s.fitness[b]; });

  std::vector<Vector> trials(np);
  std::vector<double> cr(np), f(np);
  for (int i = 0; i < np; ++i) {
    const int r = uniform_int(g, p_.memory_size);
    // CR ~ N(M_CR, 0.1) clipped to [0, 1]; F ~ Cauchy(M_F, 0.1), redrawn while <= 0, truncated at 1.
    cr[i] = std::clamp(s.memory_cr[r] + 0.1 * util::standard_normal(g), 0.0, 1.0);
    double fi = 0.0;
    for (int tries = 0; tries < 100 && fi <= 0.0; ++tries) fi = cauchy(g, s.memory_f[r], 0.1);
    f[i] = std::clamp(fi, 1e-3, 1.0);
    const double p_min = 2.0 / np;
    const double p = p_min + (std::max(p_min, p_.p_best_max) - p_min) * uniform01(g);
    const int top = std::max(1, static_cast<int>(std::round(p * np)));
    const int pbest = order[uniform_int(g, top)];
    int r1 = i;
    while (r1 == i) r1 = uniform_int(g, np);
    const int pool = np + static_cast<int>(s.archive.size());
    int r2 = i;
    while (r2 == i || r2 == r1) r2 = uniform_int(g, pool);
    const Vector& x = s.population[i];
    const Vector& xb = s.population[pbest];
    const Vector& x1 = s.population[r1];
    const Vector& x2 = r2 < np ? s.population[r2] : s.archive[r2 - np];
    Vector u = x;
    const int j_rand = uniform_int(g, static_cast<int>(dim));
    for (std::size_t j = 0; j < dim; ++j) {
      const double cross = uniform01(g);
      if (is_fixed(p_, j)) continue;
      if (!(cross < cr[i] || static_cast<int>(j) == j_rand)) continue;
      double v = x[j] + f[i] * (xb[j] - x[j]) + f[i] * (x1[j] - x2[j]);
      // Out of bounds: halfway between the parent and the bound (SHADE).
      if (v < p_.lower[j]) v = 0.5 * (p_.lower[j] + x[j]);
      if (v > p_.upper[j]) v = 0.5 * (p_.upper[j] + x[j]);
      u[j] = v;
    }
    trials[i] = std::move(u);
  }
  const std::vector<double> fu = evaluate(trials);
  check_values(fu, trials.size());
  s.evaluations += np;

  // Selection in index order; successes feed the memories, replaced parents the archive.
  std::vector<double> s_cr, s_f, s_w;
  for (int i = 0; i < np; ++i) {
    if (!(fu[i] <= s.fitness[i])) continue;
    if (fu[i] < s.fitness[i]) {
      s_cr.push_back(cr[i]);
      s_f.push_back(f[i]);
      s_w.push_back(s.fitness[i] - fu[i]);
      s.archive.push_back(s.population[i]);
    }
    s.population[i] = trials[i];
    s.fitness[i] = fu[i];
  }
  while (static_cast<int>(s.archive.size()) > np)
    s.archive.erase(s.archive.begin() + uniform_int(g, static_cast<int>(s.archive.size())));
  if (!s_w.empty()) {
    // Weighted arithmetic mean for CR, weighted Lehmer mean for F (Tanabe & Fukunaga 2013, eq. 7-9).
    const double wsum = std::accumulate(s_w.begin(), s_w.end(), 0.0);
    double mcr = 0.0, num = 0.0, den = 0.0;
    for (std::size_t k = 0; k < s_w.size(); ++k) {
      const double w = wsum > 0.0 ? s_w[k] / wsum : 1.0 / static_cast<double>(s_w.size());
      mcr += w * s_cr[k];
      num += w * s_f[k] * s_f[k];
      den += w * s_f[k];
    }
    s.memory_cr[s.memory_index] = mcr;
    s.memory_f[s.memory_index] = den > 0.0 ? num / den : s.memory_f[s.memory_index];
    s.memory_index = (s.memory_index + 1) % p_.memory_size;
  }

  // Entropy-based diversity control: when the genes have collapsed into few histogram bins, the worst part
  // of the population is re-drawn (and evaluated) so the search can leave a premature basin; the best stay.
  bool reseeded = false;
  if (p_.reseed_fraction > 0.0 && diversity(s.population) < p_.diversity_threshold) {
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return s.fitness[a] < s.fitness[b]; });
    const int k = static_cast<int>(std::floor(p_.reseed_fraction * np));
    std::vector<Vector> fresh;
    std::vector<int> slots(order.end() - k, order.end());
    std::sort(slots.begin(), slots.end());
    for (std::size_t i = 0; i < slots.size(); ++i) fresh.push_back(random_point(p_, g));
    if (!fresh.empty()) {
      const std::vector<double> ff = evaluate(fresh);
      check_values(ff, fresh.size());
      s.evaluations += static_cast<long>(fresh.size());
      for (std::size_t i = 0; i < slots.size(); ++i) {
        s.population[slots[i]] = fresh[i];
        s.fitness[slots[i]] = ff[i];
      }
      // Start the parameter memories afresh too: the old successes came from the collapsed basin.
      std::fill(s.memory_cr.begin(), s.memory_cr.end(), 0.5);
      std::fill(s.memory_f.begin(), s.memory_f.end(), 0.5);
      reseeded = true;
    }
  }
  ++s.generation;
  s.history.push_back(summarize(s, reseeded));
}

DeState DifferentialEvolution::run(const BatchEvaluator& evaluate, const std::string& checkpoint,
                                   const std::function<void(const DeGeneration&)>& progress) const {
  DeState s;
  if (!checkpoint.empty() && std::filesystem::exists(checkpoint)) {
    s = load_checkpoint(checkpoint, p_);
  } else {
    s = initial(evaluate);
    if (!checkpoint.empty()) save_checkpoint(checkpoint, p_, s);
    if (progress) progress(s.history.back());
  }
  while (!done(s)) {
    step(s, evaluate);
    if (!checkpoint.empty()) save_checkpoint(checkpoint, p_, s);
    if (progress) progress(s.history.back());
  }
  return s;
}

namespace {

nlohmann::json params_json(const DeParams& p) {
  // What must match to resume (the budget may grow).
  return {{"population", p.population},
          {"seed", p.seed},
          {"lower", p.lower},
          {"upper", p.upper},
          {"memory_size", p.memory_size},
          {"p_best_max", p.p_best_max},
          {"histogram_bins", p.histogram_bins},
          {"diversity_threshold", p.diversity_threshold},
          {"reseed_fraction", p.reseed_fraction},
          {"initial", p.initial},
          {"context", p.context}};
}

// Doubles as their exact bit patterns' decimal: "%.17g" round-trips.
nlohmann::json exact(const std::vector<double>& v) {
  nlohmann::json j = nlohmann::json::array();
  for (double x : v) j.push_back(fmt::format("{:.17g}", x));
  return j;
}
std::vector<double> exact_back(const nlohmann::json& j) {
  std::vector<double> v;
  for (const auto& x : j) v.push_back(std::stod(x.get<std::string>()));
  return v;
}
nlohmann::json exact_rows(const std::vector<Vector>& rows) {
  nlohmann::json j = nlohmann::json::array();
  for (const Vector& r : rows) j.push_back(exact(r));
  return j;
}
std::vector<Vector> exact_rows_back(const nlohmann::json& j) {
  std::vector<Vector> rows;
  for (const auto& r : j) rows.push_back(exact_back(r));
  return rows;
}

}  // namespace

void save_checkpoint(const std::string& path, const DeParams& params, const DeState& s) {
  nlohmann::json j;
  j["format"] = "fbsched-de-checkpoint-1";
  j["params"] = params_json(params);
  j["generation"] = s.generation;
  j["evaluations"] = s.evaluations;
  j["population"] = exact_rows(s.population);
  j["fitness"] = exact(s.fitness);
  j["archive"] = exact_rows(s.archive);
  j["memory_cr"] = exact(s.memory_cr);
  j["memory_f"] = exact(s.memory_f);
  j["memory_index"] = s.memory_index;
  nlohmann::json h = nlohmann::json::array();
  for (const DeGeneration& g : s.history)
    h.push_back({{"generation", g.generation},
                 {"evaluations", g.evaluations},
                 {"best", fmt::format("{:.17g}", g.best)},
                 {"mean", fmt::format("{:.17g}", g.mean)},
                 {"diversity", fmt::format("{:.17g}", g.diversity)},
                 {"best_x", exact(g.best_x)},
                 {"reseeded", g.reseeded}});
  j["history"] = h;
  util::write_file_atomically(path, j.dump() + "\n");
}

DeState load_checkpoint(const std::string& path, const DeParams& params) {
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("cannot read checkpoint {}", path));
  DeState s;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.at("format") != "fbsched-de-checkpoint-1") throw Error("not an fbsched DE checkpoint");
    if (j.at("params") != params_json(params))
      throw Error(fmt::format("it was written with other optimizer parameters ({})", j.at("params").dump()));
    s.generation = j.at("generation").get<int>();
    s.evaluations = j.at("evaluations").get<long>();
    s.population = exact_rows_back(j.at("population"));
    s.fitness = exact_back(j.at("fitness"));
    s.archive = exact_rows_back(j.at("archive"));
    s.memory_cr = exact_back(j.at("memory_cr"));
    s.memory_f = exact_back(j.at("memory_f"));
    s.memory_index = j.at("memory_index").get<int>();
    for (const auto& h : j.at("history")) {
      DeGeneration g;
      g.generation = h.at("generation").get<int>();
      g.evaluations = h.at("evaluations").get<long>();
      g.best = std::stod(h.at("best").get<std::string>());
      g.mean = std::stod(h.at("mean").get<std::string>());
      g.diversity = std::stod(h.at("diversity").get<std::string>());
      g.best_x = exact_back(h.at("best_x"));
      g.reseeded = h.at("reseeded").get<bool>();
      s.history.push_back(g);
    }
  } catch (const Error& e) {
    throw Error(fmt::format("checkpoint {}: {}", path, e.what()));
  } catch (const std::exception& e) {
    throw Error(fmt::format("checkpoint {} is corrupt: {}", path, e.what()));
  }
  const std::size_t np = static_cast<std::size_t>(params.population);
  const std::size_t dim = params.lower.size();
  bool ok = s.population.size() == np && s.fitness.size() == np && s.memory_cr.size() == s.memory_f.size() &&
            static_cast<int>(s.memory_cr.size()) == params.memory_size && s.memory_index >= 0 &&
            s.memory_index < params.memory_size && !s.history.empty();
  for (const Vector& x : s.population) ok = ok && x.size() == dim;
  for (const Vector& x : s.archive) ok = ok && x.size() == dim;
  if (!ok) throw Error(fmt::format("checkpoint {} is corrupt: inconsistent sizes", path));
  // Values: every member inside the bounds, every fitness and memory finite (a NaN would win or lose
  // every comparison in silence).
  auto in_bounds = [&](const Vector& x) {
    for (std::size_t k = 0; k < dim; ++k)
      if (!(x[k] >= params.lower[k] && x[k] <= params.upper[k])) return false;
    return true;
  };
  for (std::size_t i = 0; i < np; ++i) {
    if (!std::isfinite(s.fitness[i]))
      throw Error(fmt::format("checkpoint {} is corrupt: fitness of member {} is {}", path, i, s.fitness[i]));
    if (!in_bounds(s.population[i]))
      throw Error(fmt::format("checkpoint {} is corrupt: member {} is outside the bounds", path, i));
  }
  for (const Vector& x : s.archive)
    if (!in_bounds(x))
      throw Error(fmt::format("checkpoint {} is corrupt: an archived point is outside the bounds", path));
  for (std::size_t k = 0; k < s.memory_cr.size(); ++k)
    if (!(s.memory_cr[k] >= 0.0 && s.memory_cr[k] <= 1.0 && s.memory_f[k] > 0.0 && s.memory_f[k] <= 1.0))
      throw Error(fmt::format("checkpoint {} is corrupt: memory entry {} is out of range", path, k));
  if (s.generation < 0 || s.evaluations < 0)
    throw Error(fmt::format("checkpoint {} is corrupt: negative generation or evaluation count", path));
  return s;
}

}  // namespace fbsched::train
