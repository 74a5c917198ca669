// The step's data-parallel loops over the two parts of Model::split (private to sim): on the
// State's second thread when it has one, else one after the other on this one.
#pragma once

#include "fabric/sim/state.h"
#include "worker_pair.h"

namespace fabric::sim::internal {

// Calls fn(0) and fn(1), at once when the state has a worker.
template <typename Fn>
void RunParts(const State& state, Fn&& fn) noexcept {
  if (!state.workers) {
    fn(0);
    fn(1);
    return;
  }
  state.workers->Run(fn);
}

// Half `part` (0 or 1) of [0, n): [0, n / 2) or [n / 2, n)
struct Range {
  int begin, end;
};
inline Range Half(int n, int part) noexcept { return part == 0 ? Range{0, n / 2} : Range{n / 2, n}; }

// Runs fn(begin, end, part) over [0, n), split in two halves when the state has a worker.
template <typename Fn>
void ParallelFor(const State& state, int n, Fn&& fn) noexcept {
  if (!state.workers) {
    fn(0, n, 0);
    return;
  }
  auto half = [&](int part) {
    const Range r = Half(n, part);
    fn(r.begin, r.end, part);
  };
  state.workers->Run(half);
}

// Σ of fn(begin, end) over the halves of [0, n) that ParallelFor runs (a dot product's partial
// sums, added in a fixed order)
template <typename Fn>
double ParallelSum(const State& state, int n, Fn&& fn) noexcept {
  double part[2] = {0.0, 0.0};
  ParallelFor(state, n, [&](int begin, int end, int k) { part[k] = fn(begin, end); });
  return part[0] + part[1];
}

}  // namespace fabric::sim::internal
