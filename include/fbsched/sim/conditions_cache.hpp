#pragma once
// Snapshots shared by simulations of the same nights, keyed by their time: the snapshot times lie on a fixed
// grid from each night's start, so a snapshot depends only on its time (and, for full conditions, on the
// weather seed), whatever the policy. Computed once by whichever simulation asks first; thread-safe; the
// snapshots are read-only.
// - ConditionsCache: full conditions, shared by the candidates of a training population (same episodes, so
//   the same weather).
// - SkyCache: the weather-independent part, shared by the realisations of an ensemble (issue 16), which
//   differ only in their weather.
#include <algorithm>
#include <cstdint>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <mutex>

#include "fbsched/astro/almanac.hpp"
#include "fbsched/sky/conditions.hpp"

namespace fbsched::sim {

template <typename T>
class SnapshotCache {
 public:
  using Compute = std::function<void(T&)>;
  // The snapshot at mjd, computed by compute() the first time it is asked for. Its id is unique within the
  // cache (the scheduler's snapshot id).
  std::shared_ptr<const T> get(double mjd, const Compute& compute, std::uint64_t* id = nullptr) {
    std::promise<std::shared_ptr<const T>> promise;
    std::shared_future<std::shared_ptr<const T>> value;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = entries_.find(mjd);
      if (it != entries_.end()) {
        if (id) *id = it->second.id;
        value = it->second.value;
      } else {
        Entry e;
        e.value = promise.get_future().share();
        e.id = ++next_id_;
        if (id) *id = e.id;
        entries_.emplace(mjd, e);
        peak_ = std::max(peak_, entries_.size());
      }
    }
    if (value.valid()) return value.get();
    // This caller computes it, outside the lock; the others wait on the future.
    auto c = std::make_shared<T>();
    try {
      compute(*c);
    } catch (...) {
      promise.set_exception(std::current_exception());
      throw;
    }
    promise.set_value(c);
    return c;
  }
  std::size_t size() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return entries_.size();
  }
  // The most snapshots held at once, and how many were computed (a bound on what erase_before keeps).
  std::size_t peak_size() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return peak_;
  }
  std::uint64_t computed() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return next_id_;
  }
  // Forgets the snapshots before mjd (those still in use stay alive with their users).
  void erase_before(double mjd) {
    std::lock_guard<std::mutex> lock(mutex_);
    entries_.erase(entries_.begin(), entries_.lower_bound(mjd));
  }

 private:
  struct Entry {
    std::shared_future<std::shared_ptr<const T>> value;
    std::uint64_t id = 0;
  };
  mutable std::mutex mutex_;
  std::map<double, Entry> entries_;
  std::uint64_t next_id_ = 0;
  std::size_t peak_ = 0;
};

using ConditionsCache = SnapshotCache<sky::Conditions>;
using SkyCache = SnapshotCache<sky::SkySnapshot>;
// The almanac's nights, keyed by night index: simulations of the same site and survey start share them.
using NightCache = SnapshotCache<astro::NightTimes>;

}  // namespace fbsched::sim
