// The linear system A Δv = b of one step, as operators over the preallocated state
// (private to sim). A = M + c_m K_m + c_b (K_b ⊗ I3), with K_m the assembled membrane blocks.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "fabric/sim/model.h"
#include "fabric/sim/state.h"

namespace fabric::sim::internal {

// With K v0 computed once per row: rhs -= (h τ + h²) K v0 (membrane and bending), and
// force -= τ K v0, the viscous force.
void AddVelocityTerms(const Model& model, State& state) noexcept;

// state.reaction = (I - S)(A dv - b) / h, the force each constraint exerts on the cloth; only
// constrained vertices have a row to compute
void ComputeReactions(const Model& model, State& state) noexcept;

// y = A x. x and y must not alias.
void MultiplySystem(const Model& model, const State& state, const Eigen::VectorXd& x,
                    Eigen::VectorXd& y) noexcept;

// y += scale * (K_b ⊗ I3) x, on all rows or on the vertex rows [begin, end)
void AddBendingProduct(const Model& model, double scale, const Eigen::VectorXd& x,
                       Eigen::VectorXd& y) noexcept;
void AddBendingProduct(const Model& model, double scale, const Eigen::VectorXd& x, Eigen::VectorXd& y,
                       int begin, int end) noexcept;

// y += scale * K_m x (the assembled membrane stiffness blocks)
void AddMembraneProduct(const Model& model, const State& state, double scale,
                        const Eigen::VectorXd& x, Eigen::VectorXd& y) noexcept;

// S x for one vertex
inline Eigen::Vector3d Filtered(const State& state, int i, const Eigen::Vector3d& x) noexcept {
  switch (state.filter[i]) {
    case FilterKind::kFree: return x;
    case FilterKind::kOneAxis: return x - state.filter_p[i].dot(x) * state.filter_p[i];
    case FilterKind::kTwoAxes:
      return x - state.filter_p[i].dot(x) * state.filter_p[i] - state.filter_q[i].dot(x) * state.filter_q[i];
    case FilterKind::kFixed: return Eigen::Vector3d::Zero();
  }
  return x;
}

// Σ term(k) for k in [begin, end) into two interleaved sums: a row's products are short, and
// one running sum makes every addition wait for the one before (the loops were bound by that
// latency, not by memory)
template <typename Term>
inline Eigen::Vector3d SumOfTerms(int begin, int end, Term&& term) noexcept {
  Eigen::Vector3d even = Eigen::Vector3d::Zero(), odd = Eigen::Vector3d::Zero();
  int k = begin;
  for (; k + 1 < end; k += 2) {
    even += term(k);
    odd += term(k + 1);
  }
  if (k < end) even += term(k);
  return even + odd;
}

// Σ_k K(slot k) x_col(k) over the membrane slots [begin, end) of a row, all left of its diagonal
// (kLeft: their blocks are stored transposed) or all right of it
template <bool kLeft>
inline Eigen::Vector3d MembraneSlots(const Model& model, const State& state, const Eigen::VectorXd& x, int begin,
                                     int end) noexcept {
  const BlockPattern& p = model.pattern;
  return SumOfTerms(begin, end, [&](int k) -> Eigen::Vector3d {
    const auto stored = state.stiffness_blocks[p.block[k]].topRows<3>();
    if constexpr (kLeft) {
      return stored.transpose() * x.segment<3>(3 * p.col[k]);
    } else {
      return stored * x.segment<3>(3 * p.col[k]);
    }
  });
}

// Row i of the membrane stiffness: its strictly lower part (stored transposed), its diagonal
// block, its strictly upper part, and all of it, applied to x
inline Eigen::Vector3d MembraneLower(const Model& model, const State& state, const Eigen::VectorXd& x, int i) noexcept {
  return MembraneSlots<true>(model, state, x, model.pattern.row_start[i], model.pattern.diag[i]);
}
inline Eigen::Vector3d MembraneUpper(const Model& model, const State& state, const Eigen::VectorXd& x, int i) noexcept {
  return MembraneSlots<false>(model, state, x, model.pattern.diag[i] + 1, model.pattern.row_start[i + 1]);
}
// Σ_k K_b(i, k) x_k over the slots [begin, end) of the bending matrix's row
inline Eigen::Vector3d BendingTerms(const ScalarCsr& kb, const Eigen::VectorXd& x, int begin, int end) noexcept {
  return SumOfTerms(begin, end, [&](int k) -> Eigen::Vector3d { return kb.value[k] * x.segment<3>(3 * kb.col[k]); });
}
inline Eigen::Matrix3d MembraneDiagonal(const Model& model, const State& state, int i) noexcept {
  return state.stiffness_blocks[model.pattern.block[model.pattern.diag[i]]].topRows<3>();
}
inline Eigen::Vector3d MembraneRow(const Model& model, const State& state, const Eigen::VectorXd& x, int i) noexcept {
  return MembraneLower(model, state, x, i) + MembraneDiagonal(model, state, i) * x.segment<3>(3 * i) +
         MembraneUpper(model, state, x, i);
}

// S of one vertex as a matrix
inline Eigen::Matrix3d FilterMatrix(const State& state, int i) noexcept {
  switch (state.filter[i]) {
    case FilterKind::kFree: return Eigen::Matrix3d::Identity();
    case FilterKind::kOneAxis: return Eigen::Matrix3d::Identity() - state.filter_p[i] * state.filter_p[i].transpose();
    case FilterKind::kTwoAxes:
      return Eigen::Matrix3d::Identity() - state.filter_p[i] * state.filter_p[i].transpose() -
             state.filter_q[i] * state.filter_q[i].transpose();
    case FilterKind::kFixed: return Eigen::Matrix3d::Zero();
  }
  return Eigen::Matrix3d::Identity();
}

// (A x)_i for one vertex row
inline Eigen::Vector3d SystemRow(const Model& model, const State& state, const Eigen::VectorXd& x, int i) noexcept {
  const Eigen::Vector3d membrane = MembraneRow(model, state, x, i);
  Eigen::Vector3d y = model.mass[i] * x.segment<3>(3 * i) + state.membrane_coeff * membrane;
  if (model.components.bending) {
    const ScalarCsr& kb = model.bending;
    y += state.bending_coeff * BendingTerms(kb, x, kb.row_start[i], kb.row_start[i + 1]);
  }
  return y;
}

// q = (I - S) z, the prescribed velocity change, and b' = S (b - A q), the residual of a zero
// guess. A q is taken column by column at the few vertices with a prescribed change (the
// contacts), not as a product over the whole cloth.
void ZeroGuessResidual(const Model& model, const State& state, Eigen::VectorXd& q, Eigen::VectorXd& b) noexcept;

// x <- S x, per vertex
void ApplyFilter(const State& state, Eigen::VectorXd& x) noexcept;
// x <- (I - S) x, per vertex
void ApplyComplementFilter(const State& state, Eigen::VectorXd& x) noexcept;

// The PCG's stopping threshold on δ = r' M⁻¹ r: the tolerance relative to δ0, the zero guess's
// (as in Baraff & Witkin: a good warm start then needs few iterations instead of having to
// shrink its own small residual by the same factor), and a floor given as a velocity over the
// cloth that never goes below round-off, 1e-12 m/s (with none, a state at rest, whose b is
// round-off itself, made the PCG chase noise for thousands of iterations).
inline double StopThreshold(const Model& model, double delta0) noexcept {
  const double tol2 = model.solver.tolerance * model.solver.tolerance;
  const double v_floor = std::max(model.solver.velocity_tolerance, 1e-12);
  return std::max(tol2 * delta0, model.total_mass() * v_floor * v_floor);
}

// `stats` completed for a PCG that ended after k iterations with δ: indefinite (it met a
// negative or NaN curvature), or converged when δ <= stop
inline SolveStats EndedAt(SolveStats stats, int k, double delta, double stop, bool indefinite) noexcept {
  stats.iterations = k;
  stats.final_residual = std::sqrt(std::max(delta, 0.0));
  stats.indefinite = indefinite;
  stats.converged = !indefinite && delta <= stop;
  return stats;
}

// Builds the preconditioner the solver options ask for (after the filter is set). Returns false
// when a diagonal block of A is not positive definite.
bool BuildPreconditioner(const Model& model, State& state) noexcept;
// Inverts the diagonal blocks of A into state.precond (block Jacobi).
bool BuildBlockJacobi(const Model& model, State& state) noexcept;
// The SSOR factors of the filtered system, packed: state.ssor_precond = ω D̂⁻¹ S,
// state.ssor_diag = ((2 - ω) / ω) S A_ii S, with D̂ = S A_ii S + (I - S) per vertex.
bool BuildSsor(const Model& model, State& state) noexcept;

// The filtered PCG of Baraff & Witkin with the initial guess of Ascher & Boxerman. Solves for
// state.dv (warm start already in it) from state.rhs and state.z, with the preconditioner
// BuildPreconditioner made.
SolveStats SolvePcg(const Model& model, State& state) noexcept;
// the same with another iteration cap (the energy guard's rescue)
SolveStats SolvePcg(const Model& model, State& state, int max_iterations) noexcept;
SolveStats SolvePcgBlockJacobi(const Model& model, State& state, int max_iterations) noexcept;
SolveStats SolvePcgSsor(const Model& model, State& state, int max_iterations) noexcept;

}  // namespace fabric::sim::internal
