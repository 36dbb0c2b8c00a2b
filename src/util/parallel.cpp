#include "fbsched/util/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

namespace fbsched::util {

int hardware_threads() {
  return std::max(1u, std::thread::hardware_concurrency());
}

std::vector<double> parallel_map(int n, int threads, const std::function<double(int)>& f) {
  std::vector<double> out(static_cast<std::size_t>(std::max(0, n)));
  threads = std::clamp(threads, 1, std::max(1, n));
  if (threads == 1) {
    for (int i = 0; i < n; ++i) out[i] = f(i);
    return out;
  }
  // Work is handed out one index at a time: episodes differ in length, so static blocks would idle.
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (int i = next++; i < n; i = next++) {
      try {
        out[i] = f(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = n;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return out;
}

}  // namespace fbsched::util
