#include "fbsched/train/parallel.hpp"

namespace fbsched::train {

BatchEvaluator threaded_evaluator(std::function<double(const Vector&)> f, int threads) {
  return [f = std::move(f), threads](const std::vector<Vector>& xs) {
    return util::parallel_map(static_cast<int>(xs.size()), threads, [&](int i) { return f(xs[i]); });
  };
}

}  // namespace fbsched::train
