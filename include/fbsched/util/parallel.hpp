#pragma once
// Independent evaluations on a pool of threads (DESIGN.md: parallelise across simulations, not inside a
// decision; used by training and ensembles). Results land in their own slots, so they do not depend on the
// thread count or timing.
#include <functional>
#include <vector>

namespace fbsched::util {

// The number of hardware threads (at least 1).
int hardware_threads();

// out[i] = f(i) for i in [0, n), on `threads` threads (1: in the caller). The first exception thrown by any
// f(i) is rethrown after all threads stop.
std::vector<double> parallel_map(int n, int threads, const std::function<double(int)>& f);

}  // namespace fbsched::util
