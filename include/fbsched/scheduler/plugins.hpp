#pragma once
// The scheduler's extension points (DESIGN.md): basis functions and feasibility constraints are named
// plug-ins created from a registry, so a user adds one by registering a factory, without touching the core.
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "fbsched/scheduler/context.hpp"

namespace fbsched::scheduler {

// Phi_k(features): a cost per pair; the policy minimises sum_k theta_k Phi_k over the feasible pairs.
class BasisFunction {
 public:
  virtual ~BasisFunction() = default;
  virtual std::string name() const = 0;
  // out[i] = Phi(pairs[i]) for the feasible pairs of this decision.
  virtual void evaluate(const DecisionContext& ctx, std::span<const int> pairs, float* out) = 0;
  // What a basis function builds once per conditions snapshot may be built ahead (issue 29): the simulator
  // calls prepare_snapshot with the next snapshot's context (its conditions, id and loaded filters; no
  // feature state beyond its size) on its prefetch core while evaluate() runs for the current snapshot on
  // the other, so it must write only state that evaluate() does not read; adopt_snapshot(), between
  // decisions, makes that state current, for evaluate() to use when the ids and filters match.
  virtual void prepare_snapshot(const DecisionContext& /*next*/) {}
  virtual void adopt_snapshot() {}
  // The fused policy pass (issue 29): when every basis function of a policy is fused(), the scheduler sums
  // the cost block by block, cost[j] += theta Phi(pairs[j]) for a block's pairs with their cells and bands
  // worked out once for all terms, instead of a pass per basis function over every pair. begin_cost() once a
  // decision, then add_cost() per block; the values must be evaluate()'s, bit for bit. The default (for
  // plug-ins, which are called once a decision with every pair) evaluates into scratch and adds.
  virtual bool fused() const { return false; }
  virtual void begin_cost(const DecisionContext& /*ctx*/) {}
  virtual void add_cost(const DecisionContext& ctx, std::span<const int> pairs, const int* /*cells*/,
                        const int* /*bands*/, float theta, float* cost, float* scratch) {
    evaluate(ctx, pairs, scratch);
    for (std::size_t j = 0; j < pairs.size(); ++j) cost[j] += theta * scratch[j];
  }
  // A lower bound of Phi over the feasible pairs of one band in this decision (after begin_cost): phi_min <=
  // Phi(p) for each. With bounds from every basis function, the fused pass skips a band whose pairs cannot
  // beat the best pair found so far (issue 29: a filter change costs ~20 in Phi1, so most decisions stay in
  // the beam's band). false: no bound, and no band is skipped (the default, for plug-ins).
  virtual bool phi_lower_bound(const DecisionContext& /*ctx*/, int /*band*/, float& /*phi_min*/) {
    return false;
  }
};

// A feasibility rule (paper Table 4). apply() sets excluded[p] = code for every pair it rules out among those
// still feasible (excluded[p] == 0); the first constraint to exclude a pair is the one recorded for it.
class Constraint {
 public:
  virtual ~Constraint() = default;
  virtual std::string name() const = 0;
  // Constraints that read f1 (the slew map) run after it is computed for the cells the others leave.
  virtual bool needs_slew() const { return false; }
  // True when the result depends only on the model, the conditions snapshot, the loaded filters and whether
  // the dome is open (not on the feature state, the telescope's position or the time within a snapshot): a
  // leading run of such constraints is applied once per snapshot and reused by every decision in it.
  virtual bool snapshot_only() const { return false; }
  virtual void apply(const DecisionContext& ctx, std::uint8_t code,
                     std::vector<std::uint8_t>& excluded) const = 0;
  // A phrase for "no feasible pair" messages, e.g. "above the airmass horizon X = 1.5".
  virtual std::string describe(const DecisionContext& ctx) const = 0;
};

using BasisFunctionFactory = std::function<std::unique_ptr<BasisFunction>(const SchedulerModel&)>;
using ConstraintFactory = std::function<std::unique_ptr<Constraint>(const SchedulerModel&)>;

// Registration (a name already taken is replaced). The built-ins are registered on first use.
// A name registered already is an Error unless replace is true.
void register_basis_function(const std::string& name, BasisFunctionFactory factory, bool replace = false);
void register_constraint(const std::string& name, ConstraintFactory factory, bool replace = false);
// Throws Error naming the unknown plug-in and the registered ones.
std::unique_ptr<BasisFunction> make_basis_function(const std::string& name, const SchedulerModel& model);
std::unique_ptr<Constraint> make_constraint(const std::string& name, const SchedulerModel& model);
std::vector<std::string> basis_function_names();
std::vector<std::string> constraint_names();

// Used by the registry to add the built-ins (basis_functions.cpp, constraints.cpp).
void register_builtin_basis_functions();
void register_builtin_constraints();
void register_footprint_deficit();  // footprint_deficit.cpp

}  // namespace fbsched::scheduler
