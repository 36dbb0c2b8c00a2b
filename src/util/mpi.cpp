#include "fbsched/util/mpi.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>

#ifdef FBSCHED_HAVE_MPI
#include <mpi.h>
#endif

namespace fbsched::util {

using Vector = std::vector<double>;

#ifdef FBSCHED_HAVE_MPI
namespace {

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

// Rank 0 sends the batch; each rank evaluates points i with i % size == rank; a sum reduction returns the
// values in their slots (every other rank contributes 0 there).
std::vector<double> evaluate_share(const std::vector<Vector>& batch, const BatchEvaluator& local, int rank,
                                   int size) {
  int n = static_cast<int>(batch.size());
  int dim = n > 0 ? static_cast<int>(batch[0].size()) : 0;
  std::vector<Vector> mine;
  std::vector<int> index;
  for (int i = rank; i < n; i += size) {
    mine.push_back(batch[i]);
    index.push_back(i);
  }
  std::vector<double> part(static_cast<std::size_t>(n), 0.0), all(static_cast<std::size_t>(n), 0.0);
  if (!mine.empty()) {
    const std::vector<double> v = local(mine);
    for (std::size_t k = 0; k < index.size(); ++k) part[index[k]] = v[k];
  }
  (void)dim;
  MPI_Reduce(part.data(), all.data(), n, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
  return all;
}

std::vector<Vector> receive_batch() {
  int header[2] = {0, 0};
  MPI_Bcast(header, 2, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<Vector> batch;
  if (header[0] < 0) return batch;
  std::vector<double> flat(static_cast<std::size_t>(header[0]) * header[1]);
  MPI_Bcast(flat.data(), static_cast<int>(flat.size()), MPI_DOUBLE, 0, MPI_COMM_WORLD);
  for (int i = 0; i < header[0]; ++i)
    batch.emplace_back(flat.begin() + static_cast<long>(i) * header[1],
                       flat.begin() + static_cast<long>(i + 1) * header[1]);
  return batch;
}

}  // namespace

bool MpiSession::available() {
  return true;
}

MpiSession::MpiSession() {
  if (!launched_by_mpi()) return;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  initialised_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  if (initialised_) MPI_Finalize();
}

void MpiSession::abort(int code) const {
  if (initialised_) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

BatchEvaluator MpiSession::distribute(BatchEvaluator local) const {
  if (!active()) return local;
  const int rank = rank_, size = size_;
  return [local = std::move(local), rank, size](const std::vector<Vector>& batch) {
    if (batch.empty()) return std::vector<double>();  // nothing to send (the workers wait for a real one)
    int header[2] = {static_cast<int>(batch.size()), batch.empty() ? 0 : static_cast<int>(batch[0].size())};
    MPI_Bcast(header, 2, MPI_INT, 0, MPI_COMM_WORLD);
    std::vector<double> flat;
    for (const Vector& x : batch) flat.insert(flat.end(), x.begin(), x.end());
    MPI_Bcast(flat.data(), static_cast<int>(flat.size()), MPI_DOUBLE, 0, MPI_COMM_WORLD);
    return evaluate_share(batch, local, rank, size);
  };
}

void MpiSession::serve(const BatchEvaluator& local) const {
  if (!active()) return;
  for (;;) {
    const std::vector<Vector> batch = receive_batch();
    if (batch.empty()) break;  // finish(): rank 0 never sends an empty batch
    evaluate_share(batch, local, rank_, size_);
  }
}

void MpiSession::finish() const {
  if (!active() || rank_ != 0) return;
  int header[2] = {-1, 0};
  MPI_Bcast(header, 2, MPI_INT, 0, MPI_COMM_WORLD);
}

void MpiSession::barrier() const {
  if (active()) MPI_Barrier(MPI_COMM_WORLD);
}

std::vector<std::string> MpiSession::gather_texts(const std::string& mine) const {
  if (!active()) return {mine};
  // Lengths first, then the bytes at their offsets.
  int length = static_cast<int>(mine.size());
  std::vector<int> lengths(static_cast<std::size_t>(size_), 0), offsets(static_cast<std::size_t>(size_), 0);
  MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<char> all;
  if (rank_ == 0) {
    long total = 0;
    for (int r = 0; r < size_; ++r) {
      offsets[static_cast<std::size_t>(r)] = static_cast<int>(total);
      total += lengths[static_cast<std::size_t>(r)];
    }
    all.resize(static_cast<std::size_t>(std::max(1L, total)));
  }
  MPI_Gatherv(mine.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR, 0,
              MPI_COMM_WORLD);
  std::vector<std::string> out;
  if (rank_ == 0)
    for (int r = 0; r < size_; ++r)
      out.emplace_back(all.data() + offsets[static_cast<std::size_t>(r)],
                       static_cast<std::size_t>(lengths[static_cast<std::size_t>(r)]));
  return out;
}

#else

bool MpiSession::available() {
  return false;
}
MpiSession::MpiSession() = default;
MpiSession::~MpiSession() = default;
BatchEvaluator MpiSession::distribute(BatchEvaluator local) const {
  return local;
}
void MpiSession::serve(const BatchEvaluator&) const {}
void MpiSession::finish() const {}
void MpiSession::barrier() const {}
std::vector<std::string> MpiSession::gather_texts(const std::string& mine) const {
  return {mine};
}
void MpiSession::abort(int code) const {
  std::exit(code);
}

#endif

}  // namespace fbsched::util
