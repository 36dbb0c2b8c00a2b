#pragma once
// Independent evaluations on a pool of threads (DESIGN.md: parallelise across simulations, not inside a
// decision). Results land in their own slots, so they do not depend on the thread count or timing.
#include <functional>
#include <vector>

#include "fbsched/train/de.hpp"

namespace fbsched::train {

// The number of hardware threads (at least 1).
int hardware_threads();

// out[i] = f(i) for i in [0, n), on `threads` threads (1: in the caller). The first exception thrown by any
// f(i) is rethrown after all threads stop.
std::vector<double> parallel_map(int n, int threads, const std::function<double(int)>& f);

// A batch evaluator of a point function on threads.
BatchEvaluator threaded_evaluator(std::function<double(const Vector&)> f, int threads);

}  // namespace fbsched::train
