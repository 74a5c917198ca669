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
//
// "Lower" is in the order the sweeps visit the vertices (Model::split, below): with one thread
// the index order; with two, the cloth's two halves at once and the rows between them last.
// Any order gives a valid SSOR (another M), so the two-thread solve agrees with the one-thread
// one to the tolerance, not bit for bit.

#include <cmath>

#include "parallel.h"
#include "system.h"

namespace fabric::sim::internal {
namespace {

// c_m Σ K_ij x_j + c_b Σ K_b,ij x_j over the membrane slots [mb, me) and the bending slots
// [bb, be) of a row, all left of its diagonal (kLower) or all right of it
template <bool kLower>
inline Eigen::Vector3d OffDiagonalSlots(const Model& model, const State& state, const Eigen::VectorXd& x, int mb,
                                        int me, int bb, int be) noexcept {
  Eigen::Vector3d sum = state.membrane_coeff * MembraneSlots<kLower>(model, state, x, mb, me);
  if (model.components.bending) sum += state.bending_coeff * BendingTerms(model.bending, x, bb, be);
  return sum;
}

// Σ_{j<i} A_ij x_j (lower) or Σ_{j>i} A_ij x_j (upper), without the mass (diagonal only)
template <bool kLower>
inline Eigen::Vector3d OffDiagonalRow(const Model& model, const State& state, const Eigen::VectorXd& x,
                                      int i) noexcept {
  const BlockPattern& p = model.pattern;
  const ScalarCsr& kb = model.bending;
  if constexpr (kLower) {
    return OffDiagonalSlots<true>(model, state, x, p.row_start[i], p.diag[i], model.components.bending ? kb.row_start[i] : 0,
                                  model.components.bending ? kb.lower_end[i] : 0);
  } else {
    return OffDiagonalSlots<false>(model, state, x, p.diag[i] + 1, p.row_start[i + 1],
                                   model.components.bending ? kb.upper_begin[i] : 0,
                                   model.components.bending ? kb.row_start[i + 1] : 0);
  }
}

// A separator row's upper part splits at part 1's first column: the slots before it (the
// separator rows above, visited later) and from it on (part 1, visited earlier)
inline Eigen::Vector3d SeparatorUpperNear(const Model& model, const State& state, const Eigen::VectorXd& x, int i) noexcept {
  const ThreadSplit& s = model.split;
  const int r = i - s.part0_end;
  return OffDiagonalSlots<false>(model, state, x, model.pattern.diag[i] + 1, s.separator_membrane_far[r],
                                 model.components.bending ? model.bending.upper_begin[i] : 0,
                                 model.components.bending ? s.separator_bending_far[r] : 0);
}
inline Eigen::Vector3d SeparatorUpperFar(const Model& model, const State& state, const Eigen::VectorXd& x, int i) noexcept {
  const ThreadSplit& s = model.split;
  const int r = i - s.part0_end;
  return OffDiagonalSlots<false>(model, state, x, s.separator_membrane_far[r], model.pattern.row_start[i + 1],
                                 model.components.bending ? s.separator_bending_far[r] : 0,
                                 model.components.bending ? model.bending.row_start[i + 1] : 0);
}

// The sweeps visit the vertices in the order of Model::split: part 0 ascending and part 1
// descending (at once, on two threads), then the separator ascending; the backward sweep in the
// reverse order. A row's "earlier" terms are those of the vertices visited before it: for part 0
// its lower part, for part 1 its upper part (part 1 runs backwards), for a separator row all of
// part 0 and part 1 and the separator rows below it.

// One row of the forward sweep, u_i = P_i (w_i - Σ_earlier A_ij u_j)
template <typename Earlier>
inline void ForwardRow(const State& state, const Eigen::VectorXd& src, const Eigen::VectorXd* t,
                       Eigen::VectorXd& u, int i, Earlier&& earlier) noexcept {
  Eigen::Vector3d w = src.segment<3>(3 * i);
  if (t) w -= state.diag_block[i] * t->segment<3>(3 * i);
  u.segment<3>(3 * i) = state.precond[i] * (w - earlier(i));
}

// u = E⁻¹ w with w = src - G t (or w = src when t is null), over one part; returns Σ y_i·u_i
// (y null: 0)
double ForwardPart(const Model& model, const State& state, int part, const Eigen::VectorXd& src,
                   const Eigen::VectorXd* t, Eigen::VectorXd& u, const Eigen::VectorXd* y) noexcept {
  const ThreadSplit& s = model.split;
  double dot = 0.0;
  if (part == 0) {
    for (int i = 0; i < s.part0_end; ++i) {
      ForwardRow(state, src, t, u, i, [&](int r) { return OffDiagonalRow<true>(model, state, u, r); });
      if (y) dot += y->segment<3>(3 * i).dot(u.segment<3>(3 * i));
    }
  } else {
    for (int i = model.num_vertices - 1; i >= s.part1_begin; --i) {
      ForwardRow(state, src, t, u, i, [&](int r) { return OffDiagonalRow<false>(model, state, u, r); });
      if (y) dot += y->segment<3>(3 * i).dot(u.segment<3>(3 * i));
    }
  }
  return dot;
}
double ForwardSeparator(const Model& model, const State& state, const Eigen::VectorXd& src,
                        const Eigen::VectorXd* t, Eigen::VectorXd& u, const Eigen::VectorXd* y) noexcept {
  const ThreadSplit& s = model.split;
  double dot = 0.0;
  for (int i = s.part0_end; i < s.part1_begin; ++i) {
    ForwardRow(state, src, t, u, i, [&](int r) {
      return Eigen::Vector3d(OffDiagonalRow<true>(model, state, u, r) + SeparatorUpperFar(model, state, u, r));
    });
    if (y) dot += y->segment<3>(3 * i).dot(u.segment<3>(3 * i));
  }
  return dot;
}

// t = E⁻ᵀ p, one row: first p_i = z_i + β p_i when a direction update is pending (z null: none),
// then t_i = P_i (p_i - Σ_later A_ij t_j); returns p_i·t_i
template <typename Later>
inline double BackwardRow(const State& state, Eigen::VectorXd& p, const Eigen::VectorXd* z, double beta,
                          Eigen::VectorXd& t, int i, Later&& later) noexcept {
  if (z) p.segment<3>(3 * i) = z->segment<3>(3 * i) + beta * p.segment<3>(3 * i);
  t.segment<3>(3 * i) = state.precond[i] * (p.segment<3>(3 * i) - later(i));
  return p.segment<3>(3 * i).dot(t.segment<3>(3 * i));
}

double BackwardSeparator(const Model& model, const State& state, Eigen::VectorXd& p, const Eigen::VectorXd* z,
                         double beta, Eigen::VectorXd& t) noexcept {
  const ThreadSplit& s = model.split;
  double dot = 0.0;
  for (int i = s.part1_begin - 1; i >= s.part0_end; --i) {
    dot += BackwardRow(state, p, z, beta, t, i, [&](int r) { return SeparatorUpperNear(model, state, t, r); });
  }
  return dot;
}
double BackwardPart(const Model& model, const State& state, int part, Eigen::VectorXd& p, const Eigen::VectorXd* z,
                    double beta, Eigen::VectorXd& t) noexcept {
  const ThreadSplit& s = model.split;
  double dot = 0.0;
  if (part == 0) {
    for (int i = s.part0_end - 1; i >= 0; --i) {
      dot += BackwardRow(state, p, z, beta, t, i, [&](int r) { return OffDiagonalRow<false>(model, state, t, r); });
    }
  } else {
    for (int i = s.part1_begin; i < model.num_vertices; ++i) {
      dot += BackwardRow(state, p, z, beta, t, i, [&](int r) { return OffDiagonalRow<true>(model, state, t, r); });
    }
  }
  return dot;
}

// u = E⁻¹ src over the whole cloth
void ForwardSweep(const Model& model, const State& state, const Eigen::VectorXd& src, Eigen::VectorXd& u) noexcept {
  RunParts(state, [&](int k) { ForwardPart(model, state, k, src, nullptr, u, nullptr); });
  ForwardSeparator(model, state, src, nullptr, u, nullptr);
}

// x' G x
double GNorm2(const Model& model, const State& state, const Eigen::VectorXd& x) noexcept {
  return ParallelSum(state, model.num_vertices, [&](int begin, int end) {
    double sum = 0.0;
    for (int i = begin; i < end; ++i) sum += x.segment<3>(3 * i).dot(state.diag_block[i] * x.segment<3>(3 * i));
    return sum;
  });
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
  bool ok[2] = {true, true};
  ParallelFor(state, model.num_vertices, [&](int begin, int end, int part) {
    for (int i = begin; i < end; ++i) {
      Eigen::Matrix3d a = state.membrane_coeff * MembraneDiagonal(model, state, i);
      a.diagonal().array() += model.mass[i];
      if (model.components.bending) a.diagonal().array() += state.bending_coeff * model.bending.diag[i];
      // S A S + (I - S) and its inverse; a free vertex (most of them) has S = I
      const bool free = state.filter[i] == FilterKind::kFree;
      const Eigen::Matrix3d s = free ? Eigen::Matrix3d::Identity() : FilterMatrix(state, i);
      const Eigen::Matrix3d sas = free ? a : Eigen::Matrix3d(s * a * s);
      Eigen::Matrix3d inverse;
      if (!InvertSpd(free ? sas : Eigen::Matrix3d(sas + (Eigen::Matrix3d::Identity() - s)), inverse)) {
        ok[part] = false;
        state.precond[i].setZero();
        state.diag_block[i].setZero();
        continue;
      }
      state.precond[i] = free ? Eigen::Matrix3d(omega * inverse) : Eigen::Matrix3d(omega * inverse * s);
      state.diag_block[i] = g_scale * sas;
    }
  });
  return ok[0] && ok[1];
}

SolveStats SolvePcgSsor(const Model& model, State& state, int max_iterations) noexcept {
  Eigen::VectorXd& dv = state.dv;
  Eigen::VectorXd& r = state.pcg_r;  // r̃
  Eigen::VectorXd& p = state.pcg_c;  // search direction p̃
  Eigen::VectorXd& u = state.pcg_q;  // E⁻¹ (p̃ - G t), then z̃ = G r̃
  Eigen::VectorXd& t = state.pcg_s;  // E⁻ᵀ p̃, and scratch
  const int nv = model.num_vertices;

  // prescribed part (I - S) z, and b' = S (b - A (I - S) z), the residual of a zero guess
  ZeroGuessResidual(model, state, u, t);
  // dv = S dv_warm + (I - S) z
  ApplyFilter(state, dv);
  dv += u;
  // δ0 = b'' M⁻¹ b' through r̃ of the zero guess
  ForwardSweep(model, state, t, r);
  const double delta0 = GNorm2(model, state, r);
  // r = S (b - A dv), r̃ = E⁻¹ r
  ParallelFor(state, nv, [&](int begin, int end, int) {
    for (int i = begin; i < end; ++i) {
      t.segment<3>(3 * i) = Filtered(state, i, state.rhs.segment<3>(3 * i) - SystemRow(model, state, dv, i));
    }
  });
  ForwardSweep(model, state, t, r);

  SolveStats stats;
  stats.initial_residual = std::sqrt(std::max(delta0, 0.0));
  // z̃ = G r̃, p̃ = z̃, δ = r̃' z̃
  double delta = ParallelSum(state, nv, [&](int begin, int end) {
    double d = 0.0;
    for (int i = begin; i < end; ++i) {
      const Eigen::Vector3d zi = state.diag_block[i] * r.segment<3>(3 * i);
      p.segment<3>(3 * i) = zi;
      d += r.segment<3>(3 * i).dot(zi);
    }
    return d;
  });
  if (!(delta >= 0.0) || !(delta0 >= 0.0)) {  // negative or NaN: A is not positive definite
    stats.indefinite = true;
    return stats;
  }
  const double stop = StopThreshold(model, delta0);
  int k = 0;
  double beta = 0.0;
  while (delta > stop && k < max_iterations) {
    // p̃ = z̃ + β p̃ (from the second iteration on, row by row inside the backward sweep), and
    // q̃ = Ã p̃ = t + u,  t = E⁻ᵀ p̃,  u = E⁻¹ (p̃ - G t);  p̃'q̃ = p̃'t + p̃'u
    const Eigen::VectorXd* z = k > 0 ? &u : nullptr;
    double pq = BackwardSeparator(model, state, p, z, beta, t);
    double part[2];
    RunParts(state, [&](int m) {
      part[m] = BackwardPart(model, state, m, p, z, beta, t);
      part[m] += ForwardPart(model, state, m, p, &t, u, &p);
    });
    pq += part[0] + part[1] + ForwardSeparator(model, state, p, &t, u, &p);
    if (!(pq > 0.0)) return EndedAt(stats, k, delta, stop, true);  // loss of positive definiteness (or NaN)
    const double alpha = delta / pq;
    // dv += α t;  r̃ -= α q̃;  z̃ = G r̃ (into u, read row by row first);  δ = r̃' z̃
    const double delta_new = ParallelSum(state, nv, [&](int begin, int end) {
      double d = 0.0;
      for (int i = begin; i < end; ++i) {
        dv.segment<3>(3 * i) += alpha * t.segment<3>(3 * i);
        const Eigen::Vector3d ri = r.segment<3>(3 * i) - alpha * (u.segment<3>(3 * i) + t.segment<3>(3 * i));
        r.segment<3>(3 * i) = ri;
        u.segment<3>(3 * i) = state.diag_block[i] * ri;
        d += ri.dot(u.segment<3>(3 * i));
      }
      return d;
    });
    beta = delta_new / delta;
    delta = delta_new;
    ++k;
  }
  return EndedAt(stats, k, delta, stop, false);
}

bool BuildPreconditioner(const Model& model, State& state) noexcept {
  return model.solver.preconditioner == PreconditionerType::kSsor ? BuildSsor(model, state)
                                                                            : BuildBlockJacobi(model, state);
}

SolveStats SolvePcg(const Model& model, State& state, int max_iterations) noexcept {
  return model.solver.preconditioner == PreconditionerType::kSsor
             ? SolvePcgSsor(model, state, max_iterations)
             : SolvePcgBlockJacobi(model, state, max_iterations);
}

SolveStats SolvePcg(const Model& model, State& state) noexcept {
  return SolvePcg(model, state, model.solver.max_iterations);
}

}  // namespace fabric::sim::internal
