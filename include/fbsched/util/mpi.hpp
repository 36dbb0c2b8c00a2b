#pragma once
// Distributed evaluation over MPI ranks (Debian Open MPI): `mpirun -np K fbsched train de ...` (or `fbsched
// ensemble`) starts K copies of the same command line; rank 0 runs the optimizer and every rank evaluates its
// share of each batch (point i on rank i mod K, on its own threads). Values go back to rank 0 in their slots,
// so the result is the same for any K. Without mpirun (or in a build without MPI) the session is inactive:
// one process.
#include <functional>
#include <string>
#include <vector>

namespace fbsched::util {

// Evaluates a batch of points (each a vector of numbers) into one value each.
using BatchEvaluator = std::function<std::vector<double>(const std::vector<std::vector<double>>&)>;

class MpiSession {
 public:
  // Initialises MPI only when launched by an MPI launcher (its environment variables are set).
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  bool active() const { return size_ > 1; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  static bool available();  // built with MPI

  // Rank 0: a batch evaluator spreading each batch over all ranks (local evaluates this rank's share).
  BatchEvaluator distribute(BatchEvaluator local) const;
  // Other ranks: evaluate shares of batches until rank 0 calls finish().
  void serve(const BatchEvaluator& local) const;
  // Rank 0: release the serving ranks.
  void finish() const;
  // Every rank waits here for the others (no-op when inactive).
  void barrier() const;
  // Rank 0: every rank's text, in rank order (its own first); other ranks: empty. An ensemble's records.
  std::vector<std::string> gather_texts(const std::string& mine) const;
  // Ends every rank at once (an error on one would leave the others waiting in a collective).
  [[noreturn]] void abort(int code) const;

 private:
  bool initialised_ = false;
  int rank_ = 0, size_ = 1;
};

}  // namespace fbsched::util
