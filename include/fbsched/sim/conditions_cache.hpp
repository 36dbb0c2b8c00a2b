#pragma once
// Conditions snapshots shared by simulations of the same nights (a training population evaluates every
// candidate theta on the same episodes): the weather is a function of (seed, time) and the snapshot times lie
// on a fixed grid from each night's start, so a snapshot depends only on its time, whatever the policy.
// Computed once by whichever simulation asks first; thread-safe; the snapshots are read-only.
#include <cstdint>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <mutex>

#include "fbsched/sky/conditions.hpp"

namespace fbsched::sim {

class ConditionsCache {
 public:
  using Compute = std::function<void(sky::Conditions&)>;
  // The snapshot at mjd, computed by compute() the first time it is asked for. Its id is unique within the
  // cache (the scheduler's snapshot id).
  std::shared_ptr<const sky::Conditions> get(double mjd, const Compute& compute, std::uint64_t* id);
  std::size_t size() const;

 private:
  struct Entry {
    std::shared_future<std::shared_ptr<const sky::Conditions>> value;
    std::uint64_t id = 0;
  };
  mutable std::mutex mutex_;
  std::map<double, Entry> entries_;
};

}  // namespace fbsched::sim
