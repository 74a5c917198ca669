// The linear system A Δv = b of one step, as operators over the preallocated state
// (private to sim). A = M + c_m K_m + c_b (K_b ⊗ I3), with K_m the assembled membrane blocks.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "fabric/sim/model.h"
#include "fabric/sim/state.h"
#include "packed.h"

namespace fabric::sim::internal {

// rhs = impulse - (A - M) v0 = h (f0 + friction) - (h τ + h²) K v0 (membrane and bending: the
// viscous and the implicit velocity terms), over the pattern's rows. The SSOR PCG makes rhs in
// its first pass over the rows instead (RhsAndResidual in pcg_ssor.cc).
void CompleteRhs(const Model& model, State& state) noexcept;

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

// Whether every entry of m is finite: x * 0 is 0 for a finite x and NaN for an infinite or NaN
// one, so the sum is 0 exactly then (a vectorised sum, where Eigen's allFinite() tests entry by
// entry)
template <typename Derived>
bool AllFinite(const Eigen::MatrixBase<Derived>& m) noexcept {
  return (m.array() * 0.0).sum() == 0.0;
}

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

// The row products below run on packed registers (packed.h): a 3-vector of an Eigen vector is
// loaded as (x, y, z, 0), a block times it is three multiply-adds, and the result is unpacked
// once per row.

// Σ_k K(slot k) x_col(k) over the membrane slots [begin, end) of a row, all left of its diagonal
// (kLeft: their blocks are stored transposed, Bᵀ x = (b0·x, b1·x, b2·x), summed lane by lane
// and reduced once) or all right of it
template <bool kLeft>
FABRIC_INLINE V4 MembraneSlots(const Model& model, const State& state, const double* x, int begin, int end) noexcept {
  const BlockPattern& p = model.pattern;
  const PackedBlock* blocks = state.stiffness_blocks.data();
  if constexpr (kLeft) {
    V4 c0 = {}, c1 = {}, c2 = {};
    for (int k = begin; k < end; ++k) {
      const double* b = blocks[p.block[k]].data();
      const V4 xj = Load3(x + 3 * p.col[k]);
      c0 += Load(b) * xj;
      c1 += Load(b + 4) * xj;
      c2 += Load(b + 8) * xj;
    }
    return Sums(c0, c1, c2);
  } else {
    V4 sum = {};
    for (int k = begin; k < end; ++k) sum += Times(blocks[p.block[k]], x + 3 * p.col[k]);
    return sum;
  }
}

// Σ_k K_b(i, k) x_k over the slots [begin, end) of the bending matrix's row
FABRIC_INLINE V4 BendingSlots(const ScalarCsr& kb, const double* x, int begin, int end) noexcept {
  // two sums, the even and the odd slots, so that a row's adds form two chains, not one
  V4 even = {}, odd = {};
  int k = begin;
  for (; k + 1 < end; k += 2) {
    even += kb.value[k] * Load3(x + 3 * kb.col[k]);
    odd += kb.value[k + 1] * Load3(x + 3 * kb.col[k + 1]);
  }
  if (k < end) even += kb.value[k] * Load3(x + 3 * kb.col[k]);
  return even + odd;
}

// Row i of the membrane stiffness (its lower part, stored transposed, its diagonal block and its
// upper part) and row i of the bending matrix, applied to x
FABRIC_INLINE V4 MembraneRowPacked(const Model& model, const State& state, const double* x, int i) noexcept {
  const BlockPattern& p = model.pattern;
  return MembraneSlots<true>(model, state, x, p.row_start[i], p.diag[i]) +
         Times(state.stiffness_blocks[p.block[p.diag[i]]], x + 3 * i) +
         MembraneSlots<false>(model, state, x, p.diag[i] + 1, p.row_start[i + 1]);
}
FABRIC_INLINE V4 BendingRowPacked(const ScalarCsr& kb, const double* x, int i) noexcept {
  return BendingSlots(kb, x, kb.row_start[i], kb.row_start[i + 1]);
}
FABRIC_INLINE Eigen::Vector3d Unpack(V4 v) noexcept { return Eigen::Vector3d(v[0], v[1], v[2]); }

inline Eigen::Vector3d MembraneRow(const Model& model, const State& state, const Eigen::VectorXd& x, int i) noexcept {
  return Unpack(MembraneRowPacked(model, state, x.data(), i));
}
inline Eigen::Vector3d BendingRow(const ScalarCsr& kb, const Eigen::VectorXd& x, int i) noexcept {
  return Unpack(BendingRowPacked(kb, x.data(), i));
}
inline Eigen::Matrix3d MembraneDiagonal(const Model& model, const State& state, int i) noexcept {
  return state.stiffness_blocks[model.pattern.block[model.pattern.diag[i]]].topRows<3>();
}
// The scalar part of A's diagonal block of vertex i, A_ii = c_m K_ii + (m_i + c_b K_b,ii) I
inline double DiagonalAdd(const Model& model, const State& state, int i) noexcept {
  return model.mass[i] + (model.components.bending ? state.bending_coeff * model.bending.diag[i] : 0.0);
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
  const double* xd = x.data();
  V4 y = model.mass[i] * Load3(xd + 3 * i) + state.membrane_coeff * MembraneRowPacked(model, state, xd, i);
  if (model.components.bending) y += state.bending_coeff * BendingRowPacked(model.bending, xd, i);
  return Unpack(y);
}

// Calls f(i) for each vertex whose filter is not free. Only pins and contacts constrain a
// vertex (ResetFilterToPins, then the contacts, and a pinned vertex takes no contact), so the
// filters' passes and the reactions visit these lists instead of every vertex.
template <typename F>
inline void ForEachConstrained(const Model& model, const State& state, F&& f) noexcept {
  for (int i : model.pinned) {
    if (state.filter[i] != FilterKind::kFree) f(i);
  }
  for (int i : state.contact_vertices) {
    if (state.filter[i] != FilterKind::kFree) f(i);
  }
}

// q = (I - S) z, the prescribed velocity change (zero on the free vertices)
void PrescribedChange(const Model& model, const State& state, Eigen::VectorXd& q) noexcept;
// b' = S (b - A q), the residual of a zero guess, from q = (I - S) z. A q is taken column by
// column at the few vertices with a prescribed change (the contacts), not as a product over the
// whole cloth.
void ZeroGuessResidual(const Model& model, const State& state, const Eigen::VectorXd& q, Eigen::VectorXd& b) noexcept;

// x <- S x, per vertex (a free vertex's S is I: only the constrained ones change)
void ApplyFilter(const Model& model, const State& state, Eigen::VectorXd& x) noexcept;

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

// `stats` begun for a PCG whose zero guess has δ0 and whose start δ (r' M⁻¹ r): its initial and
// start residuals, and its first solve; false (and stats.indefinite) where either is negative or
// NaN, A then not positive definite
inline bool StartedAt(SolveStats& stats, double delta0, double delta) noexcept {
  stats.initial_residual = std::sqrt(std::max(delta0, 0.0));
  if (!(delta >= 0.0) || !(delta0 >= 0.0)) {
    stats.indefinite = true;
    return false;
  }
  stats.start_residual = std::sqrt(delta);
  stats.solves = 1;
  return true;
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
