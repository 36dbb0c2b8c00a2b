#include "fbsched/util/registry.hpp"

#include <fmt/format.h>

#include "fbsched/scheduler/plugins.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::scheduler {
namespace {

util::Registry<BasisFunctionFactory>& basis_registry() {
  static util::Registry<BasisFunctionFactory> r("basis function", [] { register_builtin_basis_functions(); });
  return r;
}

util::Registry<ConstraintFactory>& constraint_registry() {
  static util::Registry<ConstraintFactory> r("constraint", [] { register_builtin_constraints(); });
  return r;
}

}  // namespace

void register_basis_function(const std::string& name, BasisFunctionFactory factory, bool replace) {
  basis_registry().add(name, std::move(factory), replace);
}

void register_constraint(const std::string& name, ConstraintFactory factory, bool replace) {
  constraint_registry().add(name, std::move(factory), replace);
}

std::unique_ptr<BasisFunction> make_basis_function(const std::string& name, const SchedulerModel& model) {
  return basis_registry().get(name)(model);
}

std::unique_ptr<Constraint> make_constraint(const std::string& name, const SchedulerModel& model) {
  return constraint_registry().get(name)(model);
}

std::vector<std::string> basis_function_names() {
  return basis_registry().names();
}

std::vector<std::string> constraint_names() {
  return constraint_registry().names();
}

}  // namespace fbsched::scheduler
