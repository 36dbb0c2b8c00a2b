#pragma once
// A batch evaluator of a point function on the thread pool (util/parallel.hpp).
#include <functional>
#include <vector>

#include "fbsched/train/de.hpp"
#include "fbsched/util/parallel.hpp"

namespace fbsched::train {

// A batch evaluator of a point function on threads.
BatchEvaluator threaded_evaluator(std::function<double(const Vector&)> f, int threads);

}  // namespace fbsched::train
