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
// "Lower" is in the order the sweeps visit the vertices (Model::split, below): the cloth's two
// halves at once (on two threads, or a row of each in turn on one) and the rows between them
// last. Any order gives a valid SSOR; this one is the same for one thread and two, so the two
// solves differ only in the order of the dot products' partial sums (round-off).
//
// The vectors and blocks are packed (State's Packed3 and PackedBlock, four doubles to a row):
// one step of a sweep is a few multiply-adds of whole AVX registers, with no 3-vector
// remainder loads.

#include <algorithm>
#include <cmath>
#include <optional>

#include "packed.h"
#include "parallel.h"
#include "system.h"

namespace fabric::sim::internal {
namespace {

// The sweeps work on the packed vectors and blocks of State (packed.h): a block times a vector
// is three multiply-adds of whole registers, and a bending entry one.
using Packed = std::vector<Packed3>;

// Σ_k K(slot k) x_col(k) over the membrane slots [begin, end) of a row, all left of its
// diagonal (kLeft: their blocks are stored transposed, Bᵀ x = (b0·x, b1·x, b2·x), so each
// column's products are summed lane by lane and reduced once per row) or all right of it (B x:
// two interleaved sums, so that an addition need not wait for the one before)
template <bool kLeft>
FABRIC_INLINE V4 MembraneSlots(const Model& model, const State& state, const Packed& x, int begin, int end) noexcept {
  const BlockPattern& p = model.pattern;
  const PackedBlock* blocks = state.stiffness_blocks.data();
  if constexpr (kLeft) {
    V4 c0 = {}, c1 = {}, c2 = {};
    for (int k = begin; k < end; ++k) {
      const double* b = blocks[p.block[k]].data();
      const V4 xj = Load(x[p.col[k]]);
      c0 += Load(b) * xj;
      c1 += Load(b + 4) * xj;
      c2 += Load(b + 8) * xj;
    }
    return Sums(c0, c1, c2);
  } else {
    V4 even = {}, odd = {};
    int k = begin;
    for (; k + 1 < end; k += 2) {
      even += Times(blocks[p.block[k]], Load(x[p.col[k]]));
      odd += Times(blocks[p.block[k + 1]], Load(x[p.col[k + 1]]));
    }
    if (k < end) even += Times(blocks[p.block[k]], Load(x[p.col[k]]));
    return even + odd;
  }
}

// Σ_k K_b(i, k) x_k over the bending slots [begin, end) of a row
FABRIC_INLINE V4 BendingSlots(const ScalarCsr& kb, const Packed& x, int begin, int end) noexcept {
  V4 even = {}, odd = {};
  int k = begin;
  for (; k + 1 < end; k += 2) {
    even += kb.value[k] * Load(x[kb.col[k]]);
    odd += kb.value[k + 1] * Load(x[kb.col[k + 1]]);
  }
  if (k < end) even += kb.value[k] * Load(x[kb.col[k]]);
  return even + odd;
}

// c_m Σ K_ij x_j + c_b Σ K_b,ij x_j over the membrane slots [mb, me) and the bending slots
// [bb, be) of a row, all left of its diagonal (kLower) or all right of it
template <bool kLower>
FABRIC_INLINE V4 OffDiagonalSlots(const Model& model, const State& state, const Packed& x, int mb, int me, int bb,
                                  int be) noexcept {
  V4 sum = state.membrane_coeff * MembraneSlots<kLower>(model, state, x, mb, me);
  if (model.components.bending) sum += state.bending_coeff * BendingSlots(model.bending, x, bb, be);
  return sum;
}

// Σ_{j<i} A_ij x_j (lower) or Σ_{j>i} A_ij x_j (upper), without the mass (diagonal only)
template <bool kLower>
FABRIC_INLINE V4 OffDiagonalRow(const Model& model, const State& state, const Packed& x, int i) noexcept {
  const BlockPattern& p = model.pattern;
  const ScalarCsr& kb = model.bending;
  const bool bending = model.components.bending;
  if constexpr (kLower) {
    return OffDiagonalSlots<true>(model, state, x, p.row_start[i], p.diag[i], bending ? kb.row_start[i] : 0,
                                  bending ? kb.lower_end[i] : 0);
  } else {
    return OffDiagonalSlots<false>(model, state, x, p.diag[i] + 1, p.row_start[i + 1], bending ? kb.upper_begin[i] : 0,
                                   bending ? kb.row_start[i + 1] : 0);
  }
}

// A separator row's upper part splits at part 1's first column: the slots before it (the
// separator rows above, visited later) and from it on (part 1, visited earlier)
inline V4 SeparatorUpperNear(const Model& model, const State& state, const Packed& x, int i) noexcept {
  const ThreadSplit& s = model.split;
  const int r = i - s.part0_end;
  const bool bending = model.components.bending;
  return OffDiagonalSlots<false>(model, state, x, model.pattern.diag[i] + 1, s.separator_membrane_far[r],
                                 bending ? model.bending.upper_begin[i] : 0, bending ? s.separator_bending_far[r] : 0);
}
inline V4 SeparatorUpperFar(const Model& model, const State& state, const Packed& x, int i) noexcept {
  const ThreadSplit& s = model.split;
  const int r = i - s.part0_end;
  const bool bending = model.components.bending;
  return OffDiagonalSlots<false>(model, state, x, s.separator_membrane_far[r], model.pattern.row_start[i + 1],
                                 bending ? s.separator_bending_far[r] : 0, bending ? model.bending.row_start[i + 1] : 0);
}

// The sweeps visit the vertices in the order of Model::split: part 0 ascending and part 1
// descending (at once: on two threads, or interleaved on one), then the separator ascending;
// the backward sweep in the reverse order. A row's "earlier" terms are those of the vertices
// visited before it: for part 0 its lower part, for part 1 its upper part (part 1 runs
// backwards), for a separator row all of part 0 and part 1 and the separator rows below it.

// One row of the forward sweep, u_i = P_i (w_i - Σ_earlier A_ij u_j); adds y_i ∘ u_i to dot
// lane by lane (y null: nothing)
template <typename Earlier>
FABRIC_INLINE void ForwardRow(const State& state, const Packed& src, const Packed* t, Packed& u, const Packed* y,
                              V4& dot, int i, Earlier&& earlier) noexcept {
  V4 w = Load(src[i]);
  if (t) w -= Times(state.ssor_diag[i], Load((*t)[i]));
  const V4 ui = Times(state.ssor_precond[i], w - earlier(i));
  Store(u[i], ui);
  if (y) dot += Load((*y)[i]) * ui;
}

// t = E⁻ᵀ p, one row: first p_i = z_i + β p_i when a direction update is pending (z null: none),
// then t_i = P_i (p_i - Σ_later A_ij t_j); adds p_i ∘ t_i to dot
template <typename Later>
FABRIC_INLINE void BackwardRow(const State& state, Packed& p, const Packed* z, double beta, Packed& t, V4& dot, int i,
                               Later&& later) noexcept {
  V4 pi = Load(p[i]);
  if (z) {
    pi = Load((*z)[i]) + beta * pi;
    Store(p[i], pi);
  }
  const V4 ti = Times(state.ssor_precond[i], pi - later(i));
  Store(t[i], ti);
  dot += pi * ti;
}

int PartSize(const Model& model, int part) noexcept {
  return part == 0 ? model.split.part0_end : model.num_vertices - model.split.part1_begin;
}

// The k-th row a part visits in the forward sweep (part 0 ascending, part 1 descending), with
// the lower part of A (kPart 0) or its upper part (kPart 1) as the rows visited before it
template <int kPart>
struct ForwardStep {
  const Model& model;
  const State& state;
  const Packed& src;
  const Packed* t;
  Packed& u;
  const Packed* y;
  V4 dot = {};
  FABRIC_INLINE void operator()(int k) noexcept {
    const int i = kPart == 0 ? k : model.num_vertices - 1 - k;
    ForwardRow(state, src, t, u, y, dot, i, [&](int r) { return OffDiagonalRow<kPart == 0>(model, state, u, r); });
  }
};
// The same for the backward sweep (part 0 descending, part 1 ascending)
template <int kPart>
struct BackwardStep {
  const Model& model;
  const State& state;
  Packed& p;
  const Packed* z;
  double beta;
  Packed& t;
  V4 dot = {};
  FABRIC_INLINE void operator()(int k) noexcept {
    const int i = kPart == 0 ? model.split.part0_end - 1 - k : model.split.part1_begin + k;
    BackwardRow(state, p, z, beta, t, dot, i, [&](int r) { return OffDiagonalRow<kPart == 1>(model, state, t, r); });
  }
};

// Runs the steps of one part, or of both parts in one loop, a row of each in turn: a sweep is a
// recurrence (a row needs the row just before it), and two independent ones let the core work
// on one while the other waits (on one thread, about 15 % off the PCG at 32², measured
// against the parts one after the other).
template <typename Step>
void RunPart(int n, Step& step) noexcept {
  for (int k = 0; k < n; ++k) step(k);
}
template <typename Step0, typename Step1>
void RunInterleaved(int n0, Step0& step0, int n1, Step1& step1) noexcept {
  const int both = std::min(n0, n1);
  for (int k = 0; k < both; ++k) {
    step0(k);
    step1(k);
  }
  for (int k = both; k < n0; ++k) step0(k);
  for (int k = both; k < n1; ++k) step1(k);
}

// The separator's rows, after (forward) or before (backward) both parts, on one thread
double ForwardSeparator(const Model& model, const State& state, const Packed& src, const Packed* t, Packed& u,
                        const Packed* y) noexcept {
  const ThreadSplit& s = model.split;
  V4 dot = {};
  for (int i = s.part0_end; i < s.part1_begin; ++i) {
    ForwardRow(state, src, t, u, y, dot, i, [&](int r) {
      return OffDiagonalRow<true>(model, state, u, r) + SeparatorUpperFar(model, state, u, r);
    });
  }
  return Sum(dot);
}
double BackwardSeparator(const Model& model, const State& state, Packed& p, const Packed* z, double beta,
                         Packed& t) noexcept {
  const ThreadSplit& s = model.split;
  V4 dot = {};
  for (int i = s.part1_begin - 1; i >= s.part0_end; --i) {
    BackwardRow(state, p, z, beta, t, dot, i, [&](int r) { return SeparatorUpperNear(model, state, t, r); });
  }
  return Sum(dot);
}

// u = E⁻¹ w with w = src - G t (or w = src when t is null) over both parts, then the
// separator; returns Σ y_i·u_i (y null: 0). With `back` (p, z, β, t), the backward sweep
// t = E⁻ᵀ p of the same iteration runs first, part by part, and its p·t is added.
struct BackwardArgs {
  Packed& p;
  const Packed* z;
  double beta;
  Packed& t;
};
double Sweeps(const Model& model, const State& state, BackwardArgs* back, const Packed& src, const Packed* t,
              Packed& u, const Packed* y) noexcept {
  const int n0 = PartSize(model, 0), n1 = PartSize(model, 1);
  double dot = back ? BackwardSeparator(model, state, back->p, back->z, back->beta, back->t) : 0.0;
  std::optional<BackwardStep<0>> back0;
  std::optional<BackwardStep<1>> back1;
  if (back) {
    back0.emplace(model, state, back->p, back->z, back->beta, back->t);
    back1.emplace(model, state, back->p, back->z, back->beta, back->t);
  }
  ForwardStep<0> forward0{model, state, src, t, u, y};
  ForwardStep<1> forward1{model, state, src, t, u, y};
  if (state.workers) {  // each thread sweeps its part backward, then forward
    RunParts(state, [&](int m) {
      if (m == 0) {
        if (back0) RunPart(n0, *back0);
        RunPart(n0, forward0);
      } else {
        if (back1) RunPart(n1, *back1);
        RunPart(n1, forward1);
      }
    });
  } else {
    if (back0) RunInterleaved(n0, *back0, n1, *back1);
    RunInterleaved(n0, forward0, n1, forward1);
  }
  if (back0) dot += Sum(back0->dot) + Sum(back1->dot);
  dot += Sum(forward0.dot) + Sum(forward1.dot);
  return dot + ForwardSeparator(model, state, src, t, u, y);
}

// u = E⁻¹ src over the whole cloth
void ForwardSweep(const Model& model, const State& state, const Packed& src, Packed& u) noexcept {
  Sweeps(model, state, nullptr, src, nullptr, u, nullptr);
}

// x' G x
double GNorm2(const Model& model, const State& state, const Packed& x) noexcept {
  return ParallelSum(state, model.num_vertices, [&](int begin, int end) {
    V4 sum = {};
    for (int i = begin; i < end; ++i) {
      const V4 xi = Load(x[i]);
      sum += xi * Times(state.ssor_diag[i], xi);
    }
    return Sum(sum);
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
  inverse *= 1.0 / det;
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
        state.ssor_precond[i].setZero();
        state.ssor_diag[i].setZero();
        continue;
      }
      state.ssor_precond[i] = Pack(free ? Eigen::Matrix3d(omega * inverse) : Eigen::Matrix3d(omega * inverse * s));
      state.ssor_diag[i] = Pack(Eigen::Matrix3d(g_scale * sas));
    }
  });
  return ok[0] && ok[1];
}

SolveStats SolvePcgSsor(const Model& model, State& state, int max_iterations) noexcept {
  Eigen::VectorXd& dv = state.dv;
  Packed& r = state.ssor_r;  // r̃
  Packed& p = state.ssor_p;  // search direction p̃
  Packed& u = state.ssor_u;  // E⁻¹ (p̃ - G t), then z̃ = G r̃
  Packed& t = state.ssor_t;  // E⁻ᵀ p̃, and scratch
  const int nv = model.num_vertices;

  // prescribed part q = (I - S) z, and b' = S (b - A q), the residual of a zero guess
  Eigen::VectorXd& q = state.pcg_q;
  Eigen::VectorXd& b0 = state.pcg_s;
  ZeroGuessResidual(model, state, q, b0);
  // dv = S dv_warm + q
  ApplyFilter(state, dv);
  dv += q;
  // δ0 = b'' M⁻¹ b' through r̃ of the zero guess
  for (int i = 0; i < nv; ++i) t[i] = Pack(Eigen::Vector3d(b0.segment<3>(3 * i)));
  ForwardSweep(model, state, t, r);
  const double delta0 = GNorm2(model, state, r);
  // r = S (b - A dv), r̃ = E⁻¹ r
  ParallelFor(state, nv, [&](int begin, int end, int) {
    for (int i = begin; i < end; ++i) {
      t[i] = Pack(Filtered(state, i, state.rhs.segment<3>(3 * i) - SystemRow(model, state, dv, i)));
    }
  });
  ForwardSweep(model, state, t, r);

  SolveStats stats;
  stats.initial_residual = std::sqrt(std::max(delta0, 0.0));
  // z̃ = G r̃, p̃ = z̃, δ = r̃' z̃
  double delta = ParallelSum(state, nv, [&](int begin, int end) {
    V4 d = {};
    for (int i = begin; i < end; ++i) {
      const V4 ri = Load(r[i]), zi = Times(state.ssor_diag[i], ri);
      Store(p[i], zi);
      d += ri * zi;
    }
    return Sum(d);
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
    BackwardArgs back{p, k > 0 ? &u : nullptr, beta, t};
    const double pq = Sweeps(model, state, &back, p, &t, u, &p);
    if (!(pq > 0.0)) return EndedAt(stats, k, delta, stop, true);  // loss of positive definiteness (or NaN)
    const double alpha = delta / pq;
    // dv += α t;  r̃ -= α q̃;  z̃ = G r̃ (into u, read row by row first);  δ = r̃' z̃
    const double delta_new = ParallelSum(state, nv, [&](int begin, int end) {
      V4 d = {};
      for (int i = begin; i < end; ++i) {
        const V4 ti = Load(t[i]);
        dv.segment<3>(3 * i) += alpha * t[i].head<3>();
        const V4 ri = Load(r[i]) - alpha * (Load(u[i]) + ti), zi = Times(state.ssor_diag[i], ri);
        Store(r[i], ri);
        Store(u[i], zi);
        d += ri * zi;
      }
      return Sum(d);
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
