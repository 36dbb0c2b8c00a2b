#include <fmt/format.h>

#include <map>
#include <mutex>

#include "fbsched/scheduler/plugins.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::scheduler {
namespace {

struct Registry {
  std::mutex mutex;
  std::map<std::string, BasisFunctionFactory> basis;
  std::map<std::string, ConstraintFactory> constraints;
  bool builtins = false;
};

Registry& registry() {
  static Registry r;
  return r;
}

// The built-ins register themselves through the public functions (marked, so that they neither wait for
// themselves nor count as duplicates).
thread_local bool registering_builtins = false;
void ensure_builtins() {
  static std::once_flag once;
  std::call_once(once, [] {
    registering_builtins = true;
    register_builtin_basis_functions();
    register_builtin_constraints();
    registering_builtins = false;
  });
}

// A name taken already is an error unless replacing is asked for (issue 23: a Python basis function named
// "slew" replaced the built-in one in silence).
template <typename Map, typename F>
void add(Map& m, const char* kind, const std::string& name, F&& factory, bool replace) {
  if (!registering_builtins) ensure_builtins();
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  if (!replace && !registering_builtins && m.count(name))
    throw Error(fmt::format("a {} named '{}' is registered already (pass replace=True to replace it)", kind,
                            name));
  m[name] = std::forward<F>(factory);
}

template <typename Map>
std::vector<std::string> names_of(const Map& m) {
  std::vector<std::string> out;
  for (const auto& [name, f] : m) out.push_back(name);
  return out;
}

}  // namespace

void register_basis_function(const std::string& name, BasisFunctionFactory factory, bool replace) {
  add(registry().basis, "basis function", name, std::move(factory), replace);
}

void register_constraint(const std::string& name, ConstraintFactory factory, bool replace) {
  add(registry().constraints, "constraint", name, std::move(factory), replace);
}

std::unique_ptr<BasisFunction> make_basis_function(const std::string& name, const SchedulerModel& model) {
  ensure_builtins();
  BasisFunctionFactory f;
  {
    Registry& r = registry();
    std::lock_guard lock(r.mutex);
    auto it = r.basis.find(name);
    if (it == r.basis.end())
      throw Error(fmt::format("unknown basis function '{}' (registered: {})", name,
                              fmt::join(names_of(r.basis), ", ")));
    f = it->second;
  }
  return f(model);
}

std::unique_ptr<Constraint> make_constraint(const std::string& name, const SchedulerModel& model) {
  ensure_builtins();
  ConstraintFactory f;
  {
    Registry& r = registry();
    std::lock_guard lock(r.mutex);
    auto it = r.constraints.find(name);
    if (it == r.constraints.end())
      throw Error(fmt::format("unknown constraint '{}' (registered: {})", name,
                              fmt::join(names_of(r.constraints), ", ")));
    f = it->second;
  }
  return f(model);
}

std::vector<std::string> basis_function_names() {
  ensure_builtins();
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  return names_of(r.basis);
}

std::vector<std::string> constraint_names() {
  ensure_builtins();
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  return names_of(r.constraints);
}

}  // namespace fbsched::scheduler
