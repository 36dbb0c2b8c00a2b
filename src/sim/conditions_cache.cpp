#include "fbsched/sim/conditions_cache.hpp"

namespace fbsched::sim {

std::shared_ptr<const sky::Conditions> ConditionsCache::get(double mjd, const Compute& compute,
                                                            std::uint64_t* id) {
  std::promise<std::shared_ptr<const sky::Conditions>> promise;
  std::shared_future<std::shared_ptr<const sky::Conditions>> value;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = entries_.find(mjd);
    if (it != entries_.end()) {
      *id = it->second.id;
      value = it->second.value;
    } else {
      Entry e;
      e.value = promise.get_future().share();
      e.id = entries_.size() + 1;
      *id = e.id;
      entries_.emplace(mjd, e);
      value = std::shared_future<std::shared_ptr<const sky::Conditions>>();
    }
  }
  if (value.valid()) return value.get();
  // This caller computes it, outside the lock; the others wait on the future.
  auto c = std::make_shared<sky::Conditions>();
  try {
    compute(*c);
  } catch (...) {
    promise.set_exception(std::current_exception());
    throw;
  }
  promise.set_value(c);
  return c;
}

std::size_t ConditionsCache::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return entries_.size();
}

}  // namespace fbsched::sim
