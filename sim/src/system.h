// The linear system A Δv = b of one step, as operators over the preallocated state
// (private to sim). A = M + c_m K_m + c_b (K_b ⊗ I3), with K_m the assembled membrane blocks.
#pragma once

#include <Eigen/Core>

#include "fabric/sim/model.h"
#include "fabric/sim/state.h"

namespace fabric::sim::internal {

// y = A x. x and y must not alias.
void MultiplySystem(const Model& model, const State& state, const Eigen::VectorXd& x,
                    Eigen::VectorXd& y) noexcept;

// y += scale * (K_b ⊗ I3) x
void AddBendingProduct(const Model& model, double scale, const Eigen::VectorXd& x,
                       Eigen::VectorXd& y) noexcept;

// y += scale * K_m x (the assembled membrane stiffness blocks)
void AddMembraneProduct(const Model& model, const State& state, double scale,
                        const Eigen::VectorXd& x, Eigen::VectorXd& y) noexcept;

// x <- S x, per vertex
void ApplyFilter(const State& state, Eigen::VectorXd& x) noexcept;
// x <- (I - S) x, per vertex
void ApplyComplementFilter(const State& state, Eigen::VectorXd& x) noexcept;

// Inverts the diagonal blocks of A into state.precond (block Jacobi). Returns false when a
// block is not positive definite.
bool BuildBlockJacobi(const Model& model, State& state) noexcept;

// The filtered PCG of Baraff & Witkin with the initial guess of Ascher & Boxerman. Solves for
// state.dv (warm start already in it) from state.rhs and state.z.
SolveStats SolvePcg(const Model& model, State& state) noexcept;

}  // namespace fabric::sim::internal
