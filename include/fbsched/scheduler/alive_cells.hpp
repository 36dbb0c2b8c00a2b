#pragma once
// The bookkeeping kernels of a decision's feasibility pass, kept apart from the algorithm in scheduler.cpp:
// pairs carry the code of the first constraint that excluded them (0: still feasible), and the list of alive
// cells (those with at least one feasible pair) is refreshed between constraints so that later constraints
// look only at those. Refreshing also counts, per constraint code, the pairs excluded since the last refresh
// (each pair once: constraints only touch alive cells). Vectorised byte masks; see the tests for the
// reference semantics.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace fbsched::scheduler {

class AliveCells {
 public:
  // excluded: per pair (band-major, band * num_cells + cell) the code of the excluding constraint or 0, for
  // num_bands bands. alive: cells in increasing order (all of them, or the list after an earlier refresh).
  // Drops every alive cell whose pairs are all excluded, and adds to counts[k - 1] the pairs of the alive
  // cells carrying code k, for code_lo < k <= code_hi (codes up to code_lo were counted before).
  void refresh(std::span<const std::uint8_t> excluded, int num_cells, int num_bands, std::vector<int>& alive,
               int code_lo, int code_hi, std::span<int> counts);
  // refresh() and then the feasible pairs (code 0) of the alive cells into pairs, band-major and by cell,
  // in one pass: the end of a decision's feasibility pass.
  void collect(std::span<const std::uint8_t> excluded, int num_cells, int num_bands, std::vector<int>& alive,
               int code_lo, int code_hi, std::span<int> counts, std::vector<int>& pairs);

 private:
  std::vector<std::uint8_t> any_;
  std::array<int, 4 * 256> hist_{};
};

}  // namespace fbsched::scheduler
