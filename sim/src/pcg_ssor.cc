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
// solves differ only in the order of the dot products' partial sums (round-off), except where
// two threads cut each half again into two chains (ThreadSplit::chain_a_end: a 64² cloth), so
// that each core, too, has two recurrences to overlap.
//
// The vectors and blocks are packed (State's Packed3 and PackedBlock, four doubles to a row):
// one step of a sweep is a few multiply-adds of whole AVX registers, with no 3-vector
// remainder loads.

#include <algorithm>
#include <cmath>

#include "packed.h"
#include "paired_sweeps.h"
#include "parallel.h"
#include "pcg_start.h"
#include "system.h"

namespace fabric::sim::internal {
namespace {

// The sweeps work on the packed vectors and blocks of State (packed.h): a block times a vector
// is three multiply-adds of whole registers, and a bending entry one.
using Packed = std::vector<Packed3>;

// What a sweep row reads, as raw pointers and values: the compiler keeps them in registers or
// one load away. (Reached through Model and State, they were reloaded for every row, and with
// two interleaved rows the sweep spent as many instructions on that as on its products.)
struct StreamView {
  const SweepRow* rows;
  const int* block_col;
  const int* block_mirror;  // backward only
  const int* bending_col;
  const double* bending_value;
};
struct SweepView {
  StreamView forward, backward;
  const PackedBlock* blocks;   // State::sweep_blocks
  const PackedBlock* precond;  // P_i
  double bending_coeff;
  double two_minus_omega;      // P_i G_i = (2 - ω) S_i (ForwardRow)
};

StreamView StreamOf(const SweepStream& stream) noexcept {
  return StreamView{stream.rows.data(), stream.block_col.data(), stream.block_mirror.data(),
                    stream.bending_col.data(), stream.bending_value.data()};
}

SweepView ViewOf(const Model& model, const State& state) noexcept {
  return SweepView{StreamOf(model.split.forward), StreamOf(model.split.backward), state.sweep_blocks.data(),
                   state.ssor_precond.data(), state.bending_coeff, 2.0 - model.solver.ssor_omega};
}

// Σ A_ij x_j over row i of a stream, for kN vectors x at once (the blocks are loaded once for
// all of them): its blocks (c_m K_ij with the bending entries of the membrane pattern folded
// in), then c_b Σ K_b,ij x_j over its bending entries outside the membrane pattern. Each x is a
// packed vector (four doubles a vertex), the columns offsets into it. A forward block is stored
// as its rows, A_ij x = (a0·x, a1·x, a2·x), summed lane by lane and reduced once; a backward
// one is the forward block of (j, i), whose rows are A_ij's columns, A_ij x = Σ_c x_c a_c.
template <bool kBending, bool kBackward, int kN>
FABRIC_INLINE void RowSums(const SweepView& v, int i, const double* const (&x)[kN], V4 (&sum)[kN]) noexcept {
  const StreamView& s = kBackward ? v.backward : v.forward;
  const SweepRow r = s.rows[i];
  V4 c0[kN] = {}, c1[kN] = {}, c2[kN] = {};
  for (int k = r.block_begin; k < r.block_end; ++k) {
    if constexpr (kBackward) {
      const double* a = v.blocks[s.block_mirror[k]].data();
      for (int n = 0; n < kN; ++n) {
        const V4 xj = Load(x[n] + s.block_col[k]);
        c0[n] = MultiplyAdd(Load(a), Broadcast<0>(xj), c0[n]);
        c1[n] = MultiplyAdd(Load(a + 4), Broadcast<1>(xj), c1[n]);
        c2[n] = MultiplyAdd(Load(a + 8), Broadcast<2>(xj), c2[n]);
      }
    } else {
      const double* a = v.blocks[k].data();
      for (int n = 0; n < kN; ++n) {
        const V4 xj = Load(x[n] + s.block_col[k]);
        c0[n] += Load(a) * xj;
        c1[n] += Load(a + 4) * xj;
        c2[n] += Load(a + 8) * xj;
      }
    }
  }
  for (int n = 0; n < kN; ++n) sum[n] = kBackward ? (c0[n] + c1[n]) + c2[n] : Sums(c0[n], c1[n], c2[n]);
  if constexpr (kBending) {
    V4 bending[kN] = {};
    for (int k = r.bending_begin; k < r.bending_end; ++k) {
      const V4 value = Splat(s.bending_value[k]);
      for (int n = 0; n < kN; ++n) bending[n] = MultiplyAdd(value, Load(x[n] + s.bending_col[k]), bending[n]);
    }
    for (int n = 0; n < kN; ++n) sum[n] += v.bending_coeff * bending[n];
  }
}
template <bool kBending, bool kBackward>
FABRIC_INLINE V4 RowSum(const SweepView& v, int i, const double* x) noexcept {
  V4 sum[1];
  RowSums<kBending, kBackward, 1>(v, i, {x}, sum);
  return sum[0];
}

// The vectors of one call of the sweeps (see Sweeps)
struct SweepVectors {
  Packed3* p;
  const Packed3* z;
  double beta;
  Packed3* t;
  const Packed3* src;
  Packed3* u;
  const Packed3* y;
  const Packed3* src2;  // a second forward sweep in the same pass, u2 = E⁻¹ src2 (kPair)
  Packed3* u2;
};

// One row of the forward sweep, u_i = P_i (w_i - Σ_earlier A_ij u_j) with w = src - G t in an
// iteration (w = src otherwise); in an iteration it adds y_i ∘ u_i to dot, lane by lane. There
// P_i G_i t_i = (2 - ω) t_i: P_i G_i = (2 - ω) D̂_i⁻¹ S_i D̂_i = (2 - ω) S_i (S_i commutes with
// D̂_i = S_i A_ii S_i + I - S_i), and t is in range(S), so the row takes one block product, not
// two (fabric-bench solve at 32², three alternated pairs: an iteration 1-3 % shorter). kPair
// (not in an iteration): the same row of u2 = E⁻¹ src2 too, with the blocks loaded once, and
// its recurrence independent of u's, so the core overlaps the two.
template <bool kBending, bool kIteration, bool kPair>
FABRIC_INLINE void ForwardRow(const SweepView& s, const SweepVectors& v, V4& dot, int i) noexcept {
  if constexpr (kPair) {
    V4 sum[2];
    RowSums<kBending, false, 2>(s, i, {v.u->data(), v.u2->data()}, sum);
    Store(v.u[i], Times(s.precond[i], Load(v.src[i]) - sum[0]));
    Store(v.u2[i], Times(s.precond[i], Load(v.src2[i]) - sum[1]));
    return;
  }
  V4 ui = Times(s.precond[i], Load(v.src[i]) - RowSum<kBending, false>(s, i, v.u->data()));
  if constexpr (kIteration) ui -= s.two_minus_omega * Load(v.t[i]);
  Store(v.u[i], ui);
  if constexpr (kIteration) dot += Load(v.y[i]) * ui;
}

// t = E⁻ᵀ p, one row: first p_i = z_i + β p_i when a direction update is pending (kUpdate),
// then t_i = P_i (p_i - Σ_later A_ij t_j); adds p_i ∘ t_i to dot
template <bool kBending, bool kUpdate>
FABRIC_INLINE void BackwardRow(const SweepView& s, const SweepVectors& v, V4& dot, int i) noexcept {
  V4 pi = Load(v.p[i]);
  if constexpr (kUpdate) {
    pi = Load(v.z[i]) + v.beta * pi;
    Store(v.p[i], pi);
  }
  const V4 ti = Times(s.precond[i], pi - RowSum<kBending, true>(s, i, v.t->data()));
  Store(v.t[i], ti);
  dot += pi * ti;
}

// Rows the forward sweep visits one after the other: first, first + step, ... (n rows, step
// 1 or -1); the backward sweep visits them in the reverse order
struct Chain {
  int first, step, n;
};
FABRIC_INLINE int ForwardRowOf(const Chain& c, int k) noexcept { return c.first + c.step * k; }
FABRIC_INLINE int BackwardRowOf(const Chain& c, int k) noexcept { return c.first + c.step * (c.n - 1 - k); }
// A part's rows (Model::split): chain A ascending, chain B descending, then its band
// (ThreadSplit::band_step)
struct PartChains {
  Chain a, b, band;
};
PartChains ChainsOf(const Model& model, int part) noexcept {
  const ThreadSplit& split = model.split;
  const auto [begin, end] = split.Part(part, model.num_vertices);
  const int a = split.chain_a_end[part], b = split.chain_b_begin[part];
  const Chain band = split.band_step[part] > 0 ? Chain{a, 1, b - a} : Chain{b - 1, -1, b - a};
  return PartChains{Chain{begin, 1, a - begin}, Chain{end - 1, -1, end - b}, band};
}

// Runs the rows of one part, or of both parts in one loop, a row of each in turn: a sweep is a
// recurrence (a row needs the row just before it), and two independent ones let the core work
// on one while the other waits (on one thread, about 15 % off the PCG at 32², measured
// against the parts one after the other).
//
// The rows add to a local sum, copied out once at the end: the caller's sums of the two parts
// share a cache line, and the rows' stores through double pointers may alias a V4 in memory, so
// adding to them row by row kept them in memory, and on two threads the line went back and forth
// between the cores at every row.
template <typename Row>
FABRIC_INLINE void RunPart(int n, V4& dot, Row&& row) noexcept {
  V4 sum = dot;
  for (int k = 0; k < n; ++k) row(k, sum);
  dot = sum;
}
template <typename Row0, typename Row1>
FABRIC_INLINE void RunInterleaved(int n0, V4& dot0, Row0&& row0, int n1, V4& dot1, Row1&& row1) noexcept {
  V4 sum0 = dot0, sum1 = dot1;
  const int both = std::min(n0, n1);
  for (int k = 0; k < both; ++k) {
    row0(k, sum0);
    row1(k, sum1);
  }
  for (int k = both; k < n0; ++k) row0(k, sum0);
  for (int k = both; k < n1; ++k) row1(k, sum1);
  dot0 = sum0, dot1 = sum1;
}

// The sweeps visit the vertices in the order of Model::split: the two parts at once (on two
// threads; one thread interleaves part 0's only chain with part 1's), each part's chains a row
// of each in turn and then its band, and last the separator ascending; the backward sweep in
// the reverse order. u = E⁻¹ w over the whole cloth; in an iteration (kIteration) the backward
// sweep t = E⁻ᵀ p runs first, part by part, and the call returns p·t + y·u. kUpdate: p = z + β p
// row by row inside the backward sweep.
template <bool kBending, bool kIteration, bool kUpdate, bool kPair = false>
double SweepsOf(const Model& model, const State& state, const SweepVectors& v) noexcept {
  const SweepView s = ViewOf(model, state);
  const ThreadSplit& split = model.split;
  const PartChains chains[2] = {ChainsOf(model, 0), ChainsOf(model, 1)};
  auto back = [&](int i, V4& dot) FABRIC_INLINE_LAMBDA { BackwardRow<kBending, kUpdate>(s, v, dot, i); };
  auto forward = [&](int i, V4& dot) FABRIC_INLINE_LAMBDA { ForwardRow<kBending, kIteration, kPair>(s, v, dot, i); };
  const Chain separator{split.part0_end, 1, split.part1_begin - split.part0_end};
  V4 dot = {};
  if constexpr (kIteration) {
    RunPart(separator.n, dot, [&](int k, V4& sum) FABRIC_INLINE_LAMBDA { back(BackwardRowOf(separator, k), sum); });
  }
  // two chains, a row of each in turn, in the backward and in the forward sweep's order
  auto back_pair = [&](const Chain& x, V4& dot_x, const Chain& y, V4& dot_y) FABRIC_INLINE_LAMBDA {
    RunInterleaved(
        x.n, dot_x, [&](int k, V4& sum) FABRIC_INLINE_LAMBDA { back(BackwardRowOf(x, k), sum); },
        y.n, dot_y, [&](int k, V4& sum) FABRIC_INLINE_LAMBDA { back(BackwardRowOf(y, k), sum); });
  };
  auto forward_pair = [&](const Chain& x, V4& dot_x, const Chain& y, V4& dot_y) FABRIC_INLINE_LAMBDA {
    RunInterleaved(
        x.n, dot_x, [&](int k, V4& sum) FABRIC_INLINE_LAMBDA { forward(ForwardRowOf(x, k), sum); },
        y.n, dot_y, [&](int k, V4& sum) FABRIC_INLINE_LAMBDA { forward(ForwardRowOf(y, k), sum); });
  };
  // the dot products of each part's chain A (with its band) and chain B
  V4 chain_dot[2][2] = {{{}, {}}, {{}, {}}};
  // one part on its thread: backward its band, then its chains; forward its chains, then its band
  auto run_part = [&](int m) FABRIC_INLINE_LAMBDA {
    const PartChains& c = chains[m];
    V4(&d)[2] = chain_dot[m];
    if constexpr (kIteration) {
      RunPart(c.band.n, d[0], [&](int k, V4& sum) FABRIC_INLINE_LAMBDA { back(BackwardRowOf(c.band, k), sum); });
      back_pair(c.a, d[0], c.b, d[1]);
    }
    forward_pair(c.a, d[0], c.b, d[1]);
    RunPart(c.band.n, d[0], [&](int k, V4& sum) FABRIC_INLINE_LAMBDA { forward(ForwardRowOf(c.band, k), sum); });
  };
  // uncut, part 0 is its chain A and part 1 its chain B
  const bool cut = chains[0].b.n > 0 || chains[1].a.n > 0;
  if (state.workers || cut) {  // (only two threads cut)
    RunParts(state, run_part);
  } else {  // one thread: part 0's only chain and part 1's, a row of each in turn
    if constexpr (kIteration) back_pair(chains[0].a, chain_dot[0][0], chains[1].b, chain_dot[1][1]);
    forward_pair(chains[0].a, chain_dot[0][0], chains[1].b, chain_dot[1][1]);
  }
  RunPart(separator.n, dot, [&](int k, V4& sum) FABRIC_INLINE_LAMBDA { forward(ForwardRowOf(separator, k), sum); });
  // uncut, the last two are zero: the sum of one thread's order, to the bit
  return Sum(chain_dot[0][0]) + Sum(chain_dot[1][1]) + Sum(dot) + Sum(chain_dot[0][1]) + Sum(chain_dot[1][0]);
}

// One iteration's sweeps: with p̃ = z̃ + β p̃ first when z is given, t = E⁻ᵀ p̃ and
// u = E⁻¹ (p̃ - G t); returns p̃'t + p̃'u
double IterationSweeps(const Model& model, const State& state, Packed& p, const Packed* z, double beta, Packed& t,
                       Packed& u) noexcept {
  const SweepVectors v{p.data(), z ? z->data() : nullptr, beta, t.data(), p.data(), u.data(), p.data(), nullptr, nullptr};
  if (model.components.bending) {
    return z ? SweepsOf<true, true, true>(model, state, v) : SweepsOf<true, true, false>(model, state, v);
  }
  return z ? SweepsOf<false, true, true>(model, state, v) : SweepsOf<false, true, false>(model, state, v);
}

// u = E⁻¹ src and u2 = E⁻¹ src2 over the whole cloth, in one pass
void ForwardSweeps(const Model& model, const State& state, const Packed& src, Packed& u, const Packed& src2,
                   Packed& u2) noexcept {
  const SweepVectors v{nullptr, nullptr, 0.0, nullptr, src.data(), u.data(), nullptr, src2.data(), u2.data()};
  if (model.components.bending) {
    SweepsOf<true, false, false, true>(model, state, v);
  } else {
    SweepsOf<false, false, false, true>(model, state, v);
  }
}

// The step's right-hand side and the residual of x, in one pass over A's rows:
//   rhs = impulse - (A - M) v0, that is b = h (f0 + friction) - (h τ + h²) K v0 (the viscous
//         and the implicit velocity terms, membrane and bending),
//   out = S (rhs - A x),
// with x and v0 packed into scratch_x and scratch_v first. A's off-diagonal blocks are the
// sweeps' (just made by BuildSsor, so still in cache, and without a block index to chase), its
// diagonal block c_m K_ii + (m_i + c_b K_b,ii) I.
//
// With a direction d (kDirection), also Â d = S A d (d in range(S)) into ad, d packed into
// scratch_d first, the blocks loaded once for all three vectors.
template <bool kDirection>
void RhsAndResidual(const Model& model, State& state, const Eigen::VectorXd& x, Packed& scratch_x,
                    Packed& scratch_v, Packed& out, const Eigen::VectorXd* d, Packed* scratch_d,
                    Eigen::VectorXd* ad) noexcept {
  const int nv = model.num_vertices;
  ParallelFor(state, nv, [&](int begin, int end, int) {
    for (int i = begin; i < end; ++i) {
      Store(scratch_x[i], Load3(x.data() + 3 * i));
      Store(scratch_v[i], Load3(state.v.data() + 3 * i));
      if constexpr (kDirection) Store((*scratch_d)[i], Load3(d->data() + 3 * i));
    }
  });
  const SweepView s = ViewOf(model, state);
  const bool bending = model.components.bending;
  const double cm = state.membrane_coeff;
  constexpr int kN = kDirection ? 3 : 2;
  const double* vectors[kN] = {scratch_x.data()->data(), scratch_v.data()->data()};
  if constexpr (kDirection) vectors[2] = scratch_d->data()->data();
  ParallelFor(state, nv, [&](int begin, int end, int) {
    for (int i = begin; i < end; ++i) {
      const V4 xi = Load(scratch_x[i]), vi = Load(scratch_v[i]);
      const PackedBlock& kii = state.stiffness_blocks[model.pattern.block[model.pattern.diag[i]]];
      V4 lower[kN], upper[kN];
      if (bending) {
        RowSums<true, false, kN>(s, i, vectors, lower);
        RowSums<true, true, kN>(s, i, vectors, upper);
      } else {
        RowSums<false, false, kN>(s, i, vectors, lower);
        RowSums<false, true, kN>(s, i, vectors, upper);
      }
      // DiagonalAdd's bending part, with the flag hoisted out of the loop (a helper that reads
      // the flag row by row cost this pass 2 % more instructions, 7.03 M against 6.89 M in
      // callgrind's 20 steps of `fabric-bench work --size 32`)
      const double kb_ii = bending ? state.bending_coeff * model.bending.diag[i] : 0.0;
      // (c_m K_ii + c_b K_b,ii I) y, the diagonal block's part of A - M
      auto diagonal = [&](V4 y) FABRIC_INLINE_LAMBDA { return kb_ii * y + cm * Times(kii, y); };
      const V4 kv = diagonal(vi) + (lower[1] + upper[1]);  // (A - M) v0
      const V4 bi = Load3(state.impulse.data() + 3 * i) - kv;
      Store3(state.rhs.data() + 3 * i, bi);
      const V4 ax = model.mass[i] * xi + diagonal(xi) + (lower[0] + upper[0]);
      const V4 ri = bi - ax;
      const bool free = state.filter[i] == FilterKind::kFree;
      if (free) {
        Store(out[i], ri);
      } else {
        out[i] = Pack(Filtered(state, i, Unpack(ri)));
      }
      if constexpr (kDirection) {
        const V4 di = Load((*scratch_d)[i]);
        const V4 a_d = model.mass[i] * di + diagonal(di) + (lower[2] + upper[2]);
        if (free) {
          Store3(ad->data() + 3 * i, a_d);
        } else {
          ad->segment<3>(3 * i) = Filtered(state, i, Unpack(a_d));
        }
      }
    }
  });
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

}  // namespace

SolveStats SolvePcgSsor(const Model& model, State& state, int max_iterations) noexcept {
  Eigen::VectorXd& dv = state.dv;
  Packed& r = state.ssor_r;  // r̃
  Packed& p = state.ssor_p;  // search direction p̃
  Packed& u = state.ssor_u;  // E⁻¹ (p̃ - G t), then z̃ = G r̃
  Packed& t = state.ssor_t;  // E⁻ᵀ p̃, and scratch
  const int nv = model.num_vertices;

  // the prescribed part q = (I - S) z;  dv = S dv_warm + q
  Eigen::VectorXd& q = state.pcg_q;
  PrescribedChange(model, state, q);
  ApplyFilter(model, state, dv);
  // the warm start's extrapolation d = S dv_warm - S dv_last (BestInPlane)
  const bool plane = model.solver.warm_start && state.start_in_plane;
  Eigen::VectorXd& direction = state.pcg_r;
  Eigen::VectorXd& a_direction = state.pcg_c;
  if (plane) {
    direction = state.dv_before;
    ApplyFilter(model, state, direction);
    direction = dv - direction;
  }
  dv += q;
  // b = impulse - (A - M) v0, and r = S (b - A dv) into t (and Â d)
  if (plane) {
    RhsAndResidual<true>(model, state, dv, p, u, t, &direction, &r, &a_direction);
  } else {
    RhsAndResidual<false>(model, state, dv, p, u, t, nullptr, nullptr, nullptr);
  }
  // b' = S (b - A q), the residual of a zero guess, into p
  Eigen::VectorXd& b0 = state.pcg_s;
  ZeroGuessResidual(model, state, q, b0);
  // whether the extrapolation missed much of the change (a contact changed the motion, a
  // stiff cloth turned): then the next step starts from the plane (Step)
  const bool poor = model.solver.warm_start && PoorStart(model, state, t, b0);
  StartPlane c;
  if (plane && BestInPlane(model, state, dv, q, direction, a_direction, b0, t, c)) {
    MoveToPlane(model, state, c, dv, q, direction, a_direction, b0, t);
  }
  if (model.paired.enabled) {
    SolveStats stats;
    stats.plane = plane;
    stats.poor_start = poor;
    return PairedIterations(model, state, t, b0, dv, stats, max_iterations);
  }
  for (int i = 0; i < nv; ++i) Store(p[i], Load3(b0.data() + 3 * i));
  // r̃ = E⁻¹ r, and r̃ of the zero guess into u: δ0 = b'' M⁻¹ b'
  ForwardSweeps(model, state, t, r, p, u);
  const double delta0 = GNorm2(model, state, u);

  SolveStats stats;
  stats.plane = plane;
  stats.poor_start = poor;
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
  if (!StartedAt(stats, delta0, delta)) return stats;
  const double stop = StopThreshold(model, delta0);
  int k = 0;
  double beta = 0.0;
  while (delta > stop && k < max_iterations) {
    // p̃ = z̃ + β p̃ (from the second iteration on, row by row inside the backward sweep), and
    // q̃ = Ã p̃ = t + u,  t = E⁻ᵀ p̃,  u = E⁻¹ (p̃ - G t);  p̃'q̃ = p̃'t + p̃'u
    const double pq = IterationSweeps(model, state, p, k > 0 ? &u : nullptr, beta, t, u);
    if (!(pq > 0.0)) return EndedAt(stats, k, delta, stop, true);  // loss of positive definiteness (or NaN)
    const double alpha = delta / pq;
    // dv += α t;  r̃ -= α q̃;  z̃ = G r̃ (into u, read row by row first);  δ = r̃' z̃
    const double delta_new = ParallelSum(state, nv, [&](int begin, int end) {
      V4 d = {};
      for (int i = begin; i < end; ++i) {
        const V4 ti = Load(t[i]);
        Store3(dv.data() + 3 * i, Load3(dv.data() + 3 * i) + alpha * ti);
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
