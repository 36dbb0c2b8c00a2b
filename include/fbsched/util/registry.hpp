#pragma once
// Named factories (DESIGN.md, plug-in points): basis functions, constraints, seeing and cloud models,
// objectives each register by name so a configuration can name them. One template for all five (issue 24):
// the built-ins are registered on first use, a name taken already is an error unless replacing is asked for
// (issue 23), and an unknown name's error lists the known ones.
#include <fmt/format.h>

#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "fbsched/util/error.hpp"

namespace fbsched::util {

template <typename Factory>
class Registry {
 public:
  // kind names the entries in messages ("basis function"); builtins registers the built-in entries (through
  // add, which then neither waits for itself nor counts them as duplicates).
  Registry(std::string kind, std::function<void()> builtins)
      : kind_(std::move(kind)), builtins_(std::move(builtins)) {}

  void add(const std::string& name, Factory factory, bool replace = false) {
    const bool loading = loader_ == std::this_thread::get_id();
    if (!loading) ensure();
    if (name.empty()) throw Error(fmt::format("a {} needs a name", kind_));
    std::lock_guard lock(mutex_);
    if (!replace && !loading && factories_.count(name))
      throw Error(fmt::format("a {} named '{}' is registered already (pass replace=True to replace it)",
                              kind_, name));
    factories_[name] = std::move(factory);
  }

  // The factory of name; an Error naming the known ones when there is none.
  Factory get(const std::string& name) {
    ensure();
    std::lock_guard lock(mutex_);
    auto it = factories_.find(name);
    if (it == factories_.end())
      throw Error(fmt::format("unknown {} '{}' (known: {})", kind_, name, fmt::join(names_locked(), ", ")));
    return it->second;
  }

  bool contains(const std::string& name) {
    ensure();
    std::lock_guard lock(mutex_);
    return factories_.count(name) > 0;
  }

  std::vector<std::string> names() {
    ensure();
    std::lock_guard lock(mutex_);
    return names_locked();
  }

 private:
  void ensure() {
    std::call_once(once_, [this] {
      loader_ = std::this_thread::get_id();
      if (builtins_) builtins_();
      loader_ = std::thread::id();
    });
  }
  std::vector<std::string> names_locked() const {
    std::vector<std::string> out;
    for (const auto& kv : factories_) out.push_back(kv.first);
    return out;
  }

  std::string kind_;
  std::function<void()> builtins_;
  std::once_flag once_;
  std::thread::id loader_;
  std::mutex mutex_;
  std::map<std::string, Factory> factories_;
};

}  // namespace fbsched::util
