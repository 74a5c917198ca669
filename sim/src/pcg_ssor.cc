// The filtered PCG with a symmetric block SOR preconditioner, applied with Eisenstat's trick.
//
// The filter is folded into the matrix: the PCG solves Â y = S b' on range(S), with
// Â = S A S + (I - S), whose blocks are Â_ij = S_i A_ij S_j and D̂_i = S_i A_ii S_i + (I - S_i).
// Every vector below stays in range(S), so S_j x_j = x_j and a sweep only has to apply S_i to
// its row sum (folded into P_i = ω D̂_i⁻¹ S_i).
//
// With E = D̂/ω + L̂ (L̂ the strictly lower blocks), SSOR is M = (ω / (2 - ω)) E D̂⁻¹ Eᵀ, and
// PCG with M equals PCG on Ã = E⁻¹ Â E⁻ᵀ with the block-diagonal preconditioner G =
// ((2 - ω) / ω) D̂ (Eisenstat 1981). Since Â = E + Eᵀ - (2/ω - 1) D̂,
//   Ã p = t + E⁻¹ (p - G t),  t = E⁻ᵀ p,
// one backward and one forward sweep: the cost of one product with A, the same as an
// iteration of block Jacobi, while SSOR needs fewer iterations. The solution in the original
// variables grows by α t each iteration, so ỹ is never formed. r̃ = E⁻¹ r, and r̃' G r̃ =
// r' M⁻¹ r: the stopping test is on the preconditioned residual norm, as in the block-Jacobi
// PCG with its own M (so one tolerance means a somewhat different error under each).

#include <cmath>

#include "system.h"

namespace fabric::sim::internal {
namespace {

// Σ_{j<i} A_ij x_j (lower) or Σ_{j>i} A_ij x_j (upper), without the mass (diagonal only)
template <bool kLower>
inline Eigen::Vector3d OffDiagonalRow(const Model& model, const State& state, const Eigen::VectorXd& x,
                                      int i) noexcept {
  Eigen::Vector3d sum =
      state.membrane_coeff * (kLower ? MembraneLower(model, state, x, i) : MembraneUpper(model, state, x, i));
  if (model.components.bending) {
    const ScalarCsr& kb = model.bending;
    const int b = kLower ? kb.row_start[i] : kb.upper_begin[i];
    const int e = kLower ? kb.lower_end[i] : kb.row_start[i + 1];
    sum += state.bending_coeff * BendingTerms(kb, x, b, e);
  }
  return sum;
}

// u = E⁻¹ w with w = src - G t (or w = src when t is null), forward over the vertices
void ForwardSweep(const Model& model, const State& state, const Eigen::VectorXd& src,
                  const Eigen::VectorXd* t, Eigen::VectorXd& u) noexcept {
  for (int i = 0; i < model.num_vertices; ++i) {
    Eigen::Vector3d w = src.segment<3>(3 * i);
    if (t) w -= state.diag_block[i] * t->segment<3>(3 * i);
    u.segment<3>(3 * i) = state.precond[i] * (w - OffDiagonalRow<true>(model, state, u, i));
  }
}

// t = E⁻ᵀ p, backward over the vertices
void BackwardSweep(const Model& model, const State& state, const Eigen::VectorXd& p, Eigen::VectorXd& t) noexcept {
  for (int i = model.num_vertices - 1; i >= 0; --i) {
    t.segment<3>(3 * i) = state.precond[i] * (p.segment<3>(3 * i) - OffDiagonalRow<false>(model, state, t, i));
  }
}

// x' G x
double GNorm2(const State& state, const Eigen::VectorXd& x) noexcept {
  double d = 0.0;
  for (int i = 0; i < static_cast<int>(state.diag_block.size()); ++i) {
    d += x.segment<3>(3 * i).dot(state.diag_block[i] * x.segment<3>(3 * i));
  }
  return d;
}

// The inverse of a symmetric 3x3 matrix by cofactors, false unless it is positive definite
// (Sylvester: the leading minors are positive) and finite
bool InvertSpd(const Eigen::Matrix3d& m, Eigen::Matrix3d& inverse) noexcept {
  const double c00 = m(1, 1) * m(2, 2) - m(1, 2) * m(1, 2);
  const double c01 = m(0, 2) * m(1, 2) - m(0, 1) * m(2, 2);
  const double c02 = m(0, 1) * m(1, 2) - m(0, 2) * m(1, 1);
  const double det = m(0, 0) * c00 + m(0, 1) * c01 + m(0, 2) * c02;
  const double minor2 = m(0, 0) * m(1, 1) - m(0, 1) * m(0, 1);
  if (!(m(0, 0) > 0.0) || !(minor2 > 0.0) || !(det > 0.0) || !std::isfinite(det)) return false;
  const double c11 = m(0, 0) * m(2, 2) - m(0, 2) * m(0, 2);
  const double c12 = m(0, 2) * m(0, 1) - m(0, 0) * m(1, 2);
  inverse << c00, c01, c02, c01, c11, c12, c02, c12, minor2;
  inverse /= det;
  return inverse.allFinite();
}

}  // namespace

bool BuildSsor(const Model& model, State& state) noexcept {
  const double omega = model.solver.ssor_omega;
  const double g_scale = (2.0 - omega) / omega;
  bool ok = true;
  for (int i = 0; i < model.num_vertices; ++i) {
    Eigen::Matrix3d a = state.membrane_coeff * MembraneDiagonal(model, state, i);
    a.diagonal().array() += model.mass[i];
    if (model.components.bending) a.diagonal().array() += state.bending_coeff * model.bending.diag[i];
    // S A S + (I - S) and its inverse; a free vertex (most of them) has S = I
    const bool free = state.filter[i] == FilterKind::kFree;
    const Eigen::Matrix3d s = free ? Eigen::Matrix3d::Identity() : FilterMatrix(state, i);
    const Eigen::Matrix3d sas = free ? a : Eigen::Matrix3d(s * a * s);
    Eigen::Matrix3d inverse;
    if (!InvertSpd(free ? sas : Eigen::Matrix3d(sas + (Eigen::Matrix3d::Identity() - s)), inverse)) {
      ok = false;
      state.precond[i].setZero();
      state.diag_block[i].setZero();
      continue;
    }
    state.precond[i] = free ? Eigen::Matrix3d(omega * inverse) : Eigen::Matrix3d(omega * inverse * s);
    state.diag_block[i] = g_scale * sas;
  }
  return ok;
}

SolveStats SolvePcgSsor(const Model& model, State& state, int max_iterations) noexcept {
  Eigen::VectorXd& dv = state.dv;
  Eigen::VectorXd& r = state.pcg_r;  // r̃
  Eigen::VectorXd& p = state.pcg_c;  // search direction p̃
  Eigen::VectorXd& q = state.pcg_q;  // Ã p̃
  Eigen::VectorXd& t = state.pcg_s;  // E⁻ᵀ p̃, and scratch
  const int nv = model.num_vertices;

  // prescribed part (I - S) z, and b' = S (b - A (I - S) z), the residual of a zero guess
  ZeroGuessResidual(model, state, q, t);
  // δ0 = b'' M⁻¹ b' through r̃ of the zero guess
  ForwardSweep(model, state, t, nullptr, r);
  const double delta0 = GNorm2(state, r);
  // dv = S dv_warm + (I - S) z;  r = S (b - A dv), r̃ = E⁻¹ r
  ApplyFilter(state, dv);
  dv += q;
  for (int i = 0; i < nv; ++i) {
    t.segment<3>(3 * i) = Filtered(state, i, state.rhs.segment<3>(3 * i) - SystemRow(model, state, dv, i));
  }
  ForwardSweep(model, state, t, nullptr, r);

  SolveStats stats;
  stats.initial_residual = std::sqrt(std::max(delta0, 0.0));
  // z̃ = G r̃, p̃ = z̃
  double delta = 0.0;
  for (int i = 0; i < nv; ++i) {
    const Eigen::Vector3d zi = state.diag_block[i] * r.segment<3>(3 * i);
    p.segment<3>(3 * i) = zi;
    delta += r.segment<3>(3 * i).dot(zi);
  }
  if (!(delta >= 0.0) || !(delta0 >= 0.0)) {  // negative or NaN: A is not positive definite
    stats.indefinite = true;
    return stats;
  }
  const double tol2 = model.solver.tolerance * model.solver.tolerance;
  const double v_floor = std::max(model.solver.velocity_tolerance, 1e-12);
  const double stop = std::max(tol2 * delta0, model.total_mass() * v_floor * v_floor);
  int k = 0;
  while (delta > stop && k < max_iterations) {
    // q̃ = Ã p̃ = t + E⁻¹ (p̃ - G t),  t = E⁻ᵀ p̃
    BackwardSweep(model, state, p, t);
    ForwardSweep(model, state, p, &t, q);
    double pq = 0.0;
    for (int i = 0; i < nv; ++i) {
      q.segment<3>(3 * i) += t.segment<3>(3 * i);
      pq += p.segment<3>(3 * i).dot(q.segment<3>(3 * i));
    }
    if (!(pq > 0.0)) {  // loss of positive definiteness (or NaN)
      stats.iterations = k;
      stats.final_residual = std::sqrt(std::max(delta, 0.0));
      stats.indefinite = true;
      return stats;
    }
    const double alpha = delta / pq;
    // dv += α t;  r̃ -= α q̃;  δ = r̃' G r̃
    double delta_new = 0.0;
    for (int i = 0; i < nv; ++i) {
      dv.segment<3>(3 * i) += alpha * t.segment<3>(3 * i);
      const Eigen::Vector3d ri = r.segment<3>(3 * i) - alpha * q.segment<3>(3 * i);
      r.segment<3>(3 * i) = ri;
      // z̃_i = G_i r̃_i, kept in q (no longer needed) for the direction update
      q.segment<3>(3 * i) = state.diag_block[i] * ri;
      delta_new += ri.dot(q.segment<3>(3 * i));
    }
    const double beta = delta_new / delta;
    delta = delta_new;
    p = q + beta * p;
    ++k;
  }
  stats.iterations = k;
  stats.final_residual = std::sqrt(std::max(delta, 0.0));
  stats.converged = delta <= stop;
  return stats;
}

bool BuildPreconditioner(const Model& model, State& state) noexcept {
  return model.solver.effective_preconditioner() == PreconditionerType::kSsor ? BuildSsor(model, state)
                                                                            : BuildBlockJacobi(model, state);
}

SolveStats SolvePcg(const Model& model, State& state, int max_iterations) noexcept {
  return model.solver.effective_preconditioner() == PreconditionerType::kSsor
             ? SolvePcgSsor(model, state, max_iterations)
             : SolvePcgBlockJacobi(model, state, max_iterations);
}

SolveStats SolvePcg(const Model& model, State& state) noexcept {
  return SolvePcg(model, state, model.solver.max_iterations);
}

}  // namespace fabric::sim::internal
