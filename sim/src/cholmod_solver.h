// Sparse Cholesky (CHOLMOD) of the filtered system S A S + (I - S): the reference against which
// the PCG's solver error is measured. The pattern is analysed once; every solve refactorises
// numerically. It allocates per solve (CHOLMOD's dense results), so it is not for the 1 kHz path.
#pragma once

#include <memory>

#include "fabric/sim/model.h"
#include "fabric/sim/state.h"

namespace fabric::sim {

class CholmodSolver {
 public:
  explicit CholmodSolver(const Model& model);
  ~CholmodSolver();
  CholmodSolver(const CholmodSolver&) = delete;
  CholmodSolver& operator=(const CholmodSolver&) = delete;

  // Solves for state.dv from state.rhs, state.z and the filter. Returns false when the matrix
  // is not positive definite or CHOLMOD fails.
  bool Solve(const Model& model, State& state);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fabric::sim
