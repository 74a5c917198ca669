// The SSOR PCG's iterations on the paired sweeps (paired_sweeps.h): the same preconditioner and
// the same recurrences as pcg_ssor.cc, in floats, pair rows of eight lanes (a vertex and its
// partner) and single rows of four (the separator's).

#include <algorithm>
#include <cmath>

#include "packed.h"
#include "paired_sweeps.h"
#include "system.h"

#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#endif

namespace fabric::sim::internal {

#if defined(__AVX2__) && defined(__FMA__)
namespace {

using F8 = __m256;  // a pair: the first vertex's (x, y, z, 0), then its partner's
using F4 = __m128;  // one vertex

// What the rows read, as raw pointers (see SweepView in pcg_ssor.cc)
struct View {
  const PairedSweeps::Row* forward;
  const PairedSweeps::Row* backward;
  const int* pair_col;
  const int* pair_block;
  const std::uint8_t* pair_swap;
  const int* pair_bending_col;
  const std::uint8_t* pair_bending_swap;
  const float* pair_bending_value;
  const int* single_col;
  const int* single_block;
  const int* single_bending_col;
  const float* single_bending_value;
  const float* pair_blocks;
  const float* single_blocks;
  const float* precond;  // P, paired: 24 floats a pair, column c at 8 c
  float bending_coeff;
  float two_minus_omega;
  int nv;
};

View ViewOf(const Model& model, const State& state) noexcept {
  const PairedSweeps& p = model.paired;
  return View{p.forward.data(),
              p.backward.data(),
              p.pair_col.data(),
              p.pair_block.data(),
              p.pair_swap.data(),
              p.pair_bending_col.data(),
              p.pair_bending_swap.data(),
              p.pair_bending_value.data(),
              p.single_col.data(),
              p.single_block.data(),
              p.single_bending_col.data(),
              p.single_bending_value.data(),
              state.paired_blocks.data(),
              state.paired_blocks.data() + 24 * p.num_pair_blocks,
              state.paired_precond.data(),
              static_cast<float>(state.bending_coeff),
              static_cast<float>(2.0 - model.solver.ssor_omega),
              model.num_vertices};
}

// vertex v's P (or G) in a paired block array: its pair's 24 floats, its half
FABRIC_INLINE int BlockOffset(int v, int nv) noexcept { return 2 * v < nv ? 24 * v : 24 * (nv - 1 - v) + 4; }

// The two kinds of row as one code: a pair row's eight floats (a vertex and its partner) and a
// single row's four, with their slots and blocks in the View and their registers' operations
struct PairLanes {
  using V = F8;
  static constexpr int kWidth = 8;  // floats a vector and a row of a block
  FABRIC_INLINE static V Zero() noexcept { return _mm256_setzero_ps(); }
  FABRIC_INLINE static V Load(const float* f) noexcept { return _mm256_loadu_ps(f); }
  FABRIC_INLINE static void Store(float* f, V v) noexcept { _mm256_storeu_ps(f, v); }
  FABRIC_INLINE static V Set(float s) noexcept { return _mm256_set1_ps(s); }
  FABRIC_INLINE static V Add(V a, V b) noexcept { return _mm256_add_ps(a, b); }
  FABRIC_INLINE static V Sub(V a, V b) noexcept { return _mm256_sub_ps(a, b); }
  FABRIC_INLINE static V Mul(V a, V b) noexcept { return _mm256_mul_ps(a, b); }
  FABRIC_INLINE static V Fma(V a, V b, V c) noexcept { return _mm256_fmadd_ps(a, b, c); }
  FABRIC_INLINE static V Fnma(V a, V b, V c) noexcept { return _mm256_fnmadd_ps(a, b, c); }
  FABRIC_INLINE static V Hadd(V a, V b) noexcept { return _mm256_hadd_ps(a, b); }
  template <int kLane>  // component kLane of each half in all its lanes
  FABRIC_INLINE static V Lane(V x) noexcept {
    return _mm256_permute_ps(x, kLane * 0x55);
  }
  // a neighbour's pair, its halves swapped where the pair holds the neighbour second
  FABRIC_INLINE static V Neighbour(const float* x, int col, bool swap) noexcept {
    const V v = Load(x + col);
    return swap ? _mm256_permute2f128_ps(v, v, 1) : v;
  }
  FABRIC_INLINE static const int* Cols(const View& v) noexcept { return v.pair_col; }
  FABRIC_INLINE static const int* Blocks(const View& v) noexcept { return v.pair_block; }
  FABRIC_INLINE static const float* BlockFloats(const View& v) noexcept { return v.pair_blocks; }
  FABRIC_INLINE static const std::uint8_t* Swaps(const View& v) noexcept { return v.pair_swap; }
  FABRIC_INLINE static const int* BendingCols(const View& v) noexcept { return v.pair_bending_col; }
  FABRIC_INLINE static const float* BendingValues(const View& v) noexcept { return v.pair_bending_value; }
  // bending entry s of a pair row: its two floats (the row's K_b(i, j), the partner's), each
  // spread over its half
  FABRIC_INLINE static V BendingValue(const float* values, int s) noexcept {
    const __m128 two = _mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(values + 2 * s)));
    return _mm256_permutevar8x32_ps(_mm256_castps128_ps256(two), _mm256_set_epi32(1, 1, 1, 1, 0, 0, 0, 0));
  }
  FABRIC_INLINE static const std::uint8_t* BendingSwaps(const View& v) noexcept { return v.pair_bending_swap; }
};
struct SingleLanes {
  using V = F4;
  static constexpr int kWidth = 4;
  FABRIC_INLINE static V Zero() noexcept { return _mm_setzero_ps(); }
  FABRIC_INLINE static V Load(const float* f) noexcept { return _mm_loadu_ps(f); }
  FABRIC_INLINE static void Store(float* f, V v) noexcept { _mm_storeu_ps(f, v); }
  FABRIC_INLINE static V Set(float s) noexcept { return _mm_set1_ps(s); }
  FABRIC_INLINE static V Add(V a, V b) noexcept { return _mm_add_ps(a, b); }
  FABRIC_INLINE static V Sub(V a, V b) noexcept { return _mm_sub_ps(a, b); }
  FABRIC_INLINE static V Mul(V a, V b) noexcept { return _mm_mul_ps(a, b); }
  FABRIC_INLINE static V Fma(V a, V b, V c) noexcept { return _mm_fmadd_ps(a, b, c); }
  FABRIC_INLINE static V Fnma(V a, V b, V c) noexcept { return _mm_fnmadd_ps(a, b, c); }
  FABRIC_INLINE static V Hadd(V a, V b) noexcept { return _mm_hadd_ps(a, b); }
  template <int kLane>
  FABRIC_INLINE static V Lane(V x) noexcept {
    return _mm_permute_ps(x, kLane * 0x55);
  }
  FABRIC_INLINE static V Neighbour(const float* x, int col, bool) noexcept { return Load(x + col); }
  FABRIC_INLINE static const int* Cols(const View& v) noexcept { return v.single_col; }
  FABRIC_INLINE static const int* Blocks(const View& v) noexcept { return v.single_block; }
  FABRIC_INLINE static const float* BlockFloats(const View& v) noexcept { return v.single_blocks; }
  FABRIC_INLINE static const std::uint8_t* Swaps(const View&) noexcept { return nullptr; }
  FABRIC_INLINE static const int* BendingCols(const View& v) noexcept { return v.single_bending_col; }
  FABRIC_INLINE static const float* BendingValues(const View& v) noexcept { return v.single_bending_value; }
  FABRIC_INLINE static V BendingValue(const float* values, int s) noexcept { return _mm_broadcast_ss(values + s); }
  FABRIC_INLINE static const std::uint8_t* BendingSwaps(const View&) noexcept { return nullptr; }
};

// (a0·x, a1·x, a2·x, 0) in each half, from the lane-wise products of the three rows
template <typename L>
FABRIC_INLINE typename L::V RowDots(typename L::V c0, typename L::V c1, typename L::V c2) noexcept {
  return L::Hadd(L::Hadd(c0, c1), L::Hadd(c2, L::Zero()));
}

// a 3x3 block of the paired P or G (three columns, 8 floats apart) times w, in each half
template <typename L>
FABRIC_INLINE typename L::V Times(const float* b, typename L::V w) noexcept {
  const typename L::V s = L::Mul(L::Load(b), L::template Lane<0>(w));
  const typename L::V t = L::Fma(L::Load(b + 8), L::template Lane<1>(w), s);
  return L::Fma(L::Load(b + 16), L::template Lane<2>(w), t);
}

// Σ A_ij x_j over a row (both halves of a pair row), for kN vectors at once, as RowSums in
// pcg_ssor.cc: a forward slot's block is A_ij's rows, a backward slot's the rows of A_ji, A_ij's
// columns. kSwap: the row reads a pair that holds its neighbour second (the pair rows beside the
// separator; only they pay for the test).
template <typename L, bool kBending, bool kBackward, bool kSwap, int kN>
FABRIC_INLINE void RowSumsOf(const View& v, const PairedSweeps::Row& r, const float* const (&x)[kN],
                             typename L::V (&sum)[kN]) noexcept {
  using V = typename L::V;
  constexpr int w = L::kWidth;
  const int* cols = L::Cols(v);
  const int* blocks = L::Blocks(v);
  const float* floats = L::BlockFloats(v);
  const std::uint8_t* swaps = L::Swaps(v);
  V c0[kN], c1[kN], c2[kN];
  for (int n = 0; n < kN; ++n) c0[n] = c1[n] = c2[n] = L::Zero();
  for (int s = r.slot_begin; s < r.slot_end; ++s) {
    const float* a = floats + 3 * w * blocks[s];
    const V a0 = L::Load(a), a1 = L::Load(a + w), a2 = L::Load(a + 2 * w);
    for (int n = 0; n < kN; ++n) {
      const V xj = L::Neighbour(x[n], cols[s], kSwap && swaps[s]);
      if constexpr (kBackward) {
        c0[n] = L::Fma(a0, L::template Lane<0>(xj), c0[n]);
        c1[n] = L::Fma(a1, L::template Lane<1>(xj), c1[n]);
        c2[n] = L::Fma(a2, L::template Lane<2>(xj), c2[n]);
      } else {
        c0[n] = L::Fma(a0, xj, c0[n]);
        c1[n] = L::Fma(a1, xj, c1[n]);
        c2[n] = L::Fma(a2, xj, c2[n]);
      }
    }
  }
  for (int n = 0; n < kN; ++n) {
    sum[n] = kBackward ? L::Add(L::Add(c0[n], c1[n]), c2[n]) : RowDots<L>(c0[n], c1[n], c2[n]);
  }
  if constexpr (kBending) {
    const int* bending_cols = L::BendingCols(v);
    const float* values = L::BendingValues(v);
    const std::uint8_t* bending_swaps = L::BendingSwaps(v);
    V bending[kN];
    for (int n = 0; n < kN; ++n) bending[n] = L::Zero();
    for (int s = r.bending_begin; s < r.bending_end; ++s) {
      const V value = L::BendingValue(values, s);
      for (int n = 0; n < kN; ++n) {
        bending[n] = L::Fma(value, L::Neighbour(x[n], bending_cols[s], kSwap && bending_swaps[s]), bending[n]);
      }
    }
    const V cb = L::Set(v.bending_coeff);
    for (int n = 0; n < kN; ++n) sum[n] = L::Fma(cb, bending[n], sum[n]);
  }
}
template <typename L, bool kBending, bool kBackward, int kN>
FABRIC_INLINE void RowSums(const View& v, const PairedSweeps::Row& r, const float* const (&x)[kN],
                           typename L::V (&sum)[kN]) noexcept {
  if (r.swaps) {
    RowSumsOf<L, kBending, kBackward, true, kN>(v, r, x, sum);
  } else {
    RowSumsOf<L, kBending, kBackward, false, kN>(v, r, x, sum);
  }
}

// The vectors of one pass (as SweepVectors in pcg_ssor.cc), in the paired layout
struct Vectors {
  float* p;
  const float* z;
  float beta;
  float* t;
  float* u;
  const float* src;   // kPair: u = E⁻¹ src and u2 = E⁻¹ src2
  const float* src2;
  float* u2;
};

// The rows of the sweeps, of a pair (by its first vertex: its vector at 8 lo, its P at 24 lo)
// or of a single vertex (L): the backward row t_i = P_i (p_i - Σ_later A_ij t_j), p_i = z_i +
// β p_i first (kUpdate), adding p_i ∘ t_i to dot; the forward row u_i = P_i (p_i - Σ_earlier
// A_ij u_j) - (2 - ω) t_i in an iteration, adding p_i ∘ u_i to dot, or (kPair) u = E⁻¹ src and
// u2 = E⁻¹ src2.
template <bool kBending>
struct Rows {
  const View& v;
  const Vectors& x;

  template <typename L, bool kUpdate>
  FABRIC_INLINE void Backward(int i, typename L::V& dot) const noexcept {
    using V = typename L::V;
    const int at = PairedSweeps::VertexOffset(i, v.nv);
    V pi = L::Load(x.p + at);
    if constexpr (kUpdate) {
      pi = L::Fma(L::Set(x.beta), pi, L::Load(x.z + at));
      L::Store(x.p + at, pi);
    }
    V sum[1];
    RowSums<L, kBending, true, 1>(v, v.backward[i], {x.t}, sum);
    const V ti = Times<L>(v.precond + BlockOffset(i, v.nv), L::Sub(pi, sum[0]));
    L::Store(x.t + at, ti);
    dot = L::Fma(pi, ti, dot);
  }
  template <typename L, bool kPair>
  FABRIC_INLINE void Forward(int i, typename L::V& dot) const noexcept {
    using V = typename L::V;
    const int at = PairedSweeps::VertexOffset(i, v.nv);
    const float* precond = v.precond + BlockOffset(i, v.nv);
    if constexpr (kPair) {
      V sum[2];
      RowSums<L, kBending, false, 2>(v, v.forward[i], {x.u, x.u2}, sum);
      L::Store(x.u + at, Times<L>(precond, L::Sub(L::Load(x.src + at), sum[0])));
      L::Store(x.u2 + at, Times<L>(precond, L::Sub(L::Load(x.src2 + at), sum[1])));
    } else {
      V sum[1];
      RowSums<L, kBending, false, 1>(v, v.forward[i], {x.u}, sum);
      const V pi = L::Load(x.p + at);
      const V ui = L::Fnma(L::Set(v.two_minus_omega), L::Load(x.t + at), Times<L>(precond, L::Sub(pi, sum[0])));
      L::Store(x.u + at, ui);
      dot = L::Fma(pi, ui, dot);
    }
  }
};

FABRIC_INLINE int RowOf(const PairedSweeps::Chain& c, int k) noexcept { return c.first + c.step * k; }
FABRIC_INLINE int ReverseRowOf(const PairedSweeps::Chain& c, int k) noexcept { return c.first + c.step * (c.n - 1 - k); }

// two chains, a row of each in turn (as RunInterleaved in pcg_ssor.cc)
template <typename Row0, typename Row1>
FABRIC_INLINE void Interleaved(int n0, Row0&& row0, int n1, Row1&& row1) noexcept {
  const int both = std::min(n0, n1);
  for (int k = 0; k < both; ++k) {
    row0(k);
    row1(k);
  }
  for (int k = both; k < n0; ++k) row0(k);
  for (int k = both; k < n1; ++k) row1(k);
}

double SumLanes(F8 a, F4 b) noexcept {
  alignas(32) float lanes[12];
  _mm256_store_ps(lanes, a);
  _mm_store_ps(lanes + 8, b);
  double sum = 0.0;
  for (float x : lanes) sum += x;
  return sum;
}

// The forward sweep's order: the first two pair chains, a row of each in turn; the bands' pair
// chain; the separator. The backward sweep visits the reverse. kIteration: backward then
// forward, as one PCG iteration (kUpdate: p = z + β p in the backward rows); else the kPair
// forward sweep.
template <bool kBending, bool kIteration, bool kUpdate>
double Sweeps(const Model& model, const View& view, const Vectors& x) noexcept {
  const PairedSweeps& p = model.paired;
  const Rows<kBending> rows{view, x};
  F8 pair_dot[2] = {_mm256_setzero_ps(), _mm256_setzero_ps()};
  F4 single_dot = _mm_setzero_ps();
  const PairedSweeps::Chain a = p.pair_chains[0], b = p.pair_chains[1], bands = p.pair_chains[2];
  const PairedSweeps::Chain separator = p.separator;
  if constexpr (kIteration) {
    for (int k = 0; k < separator.n; ++k) rows.template Backward<SingleLanes, kUpdate>(ReverseRowOf(separator, k), single_dot);
    for (int k = 0; k < bands.n; ++k) rows.template Backward<PairLanes, kUpdate>(ReverseRowOf(bands, k), pair_dot[0]);
    Interleaved(
        a.n, [&](int k) FABRIC_INLINE_LAMBDA { rows.template Backward<PairLanes, kUpdate>(ReverseRowOf(a, k), pair_dot[0]); },
        b.n, [&](int k) FABRIC_INLINE_LAMBDA { rows.template Backward<PairLanes, kUpdate>(ReverseRowOf(b, k), pair_dot[1]); });
  }
  constexpr bool kPair = !kIteration;
  Interleaved(
      a.n, [&](int k) FABRIC_INLINE_LAMBDA { rows.template Forward<PairLanes, kPair>(RowOf(a, k), pair_dot[0]); },
      b.n, [&](int k) FABRIC_INLINE_LAMBDA { rows.template Forward<PairLanes, kPair>(RowOf(b, k), pair_dot[1]); });
  for (int k = 0; k < bands.n; ++k) rows.template Forward<PairLanes, kPair>(RowOf(bands, k), pair_dot[0]);
  for (int k = 0; k < separator.n; ++k) rows.template Forward<SingleLanes, kPair>(RowOf(separator, k), single_dot);
  return SumLanes(_mm256_add_ps(pair_dot[0], pair_dot[1]), single_dot);
}

template <bool kIteration, bool kUpdate>
double SweepsFor(const Model& model, const State& state, const Vectors& x) noexcept {
  const View view = ViewOf(model, state);
  return model.components.bending ? Sweeps<true, kIteration, kUpdate>(model, view, x)
                                  : Sweeps<false, kIteration, kUpdate>(model, view, x);
}

// a double vector (packed, or three doubles a vertex) into the paired layout
template <typename LoadVertex>
void ToPairs(int nv, LoadVertex&& load, float* out) noexcept {
  for (int k = 0; 2 * k < nv; ++k) {
    const F4 first = _mm256_cvtpd_ps(load(k)), second = _mm256_cvtpd_ps(load(nv - 1 - k));
    _mm256_storeu_ps(out + 8 * k, _mm256_set_m128(second, first));
  }
}

// Σ x_i · (G_i x_i)
double GNorm2(int nv, const float* g, const float* x) noexcept {
  F8 sum = _mm256_setzero_ps();
  for (int k = 0; 2 * k < nv; ++k) {
    const F8 xk = _mm256_loadu_ps(x + 8 * k);
    sum = _mm256_fmadd_ps(xk, Times<PairLanes>(g + 24 * k, xk), sum);
  }
  return SumLanes(sum, _mm_setzero_ps());
}

// two packed 3x3 blocks (PackedBlock's columns) as one paired block of floats
FABRIC_INLINE void StorePair(const PackedBlock& first, const PackedBlock& second, float* out) noexcept {
  for (int c = 0; c < 3; ++c) {
    _mm256_storeu_ps(out + 8 * c, _mm256_set_m128(_mm256_cvtpd_ps(Load(second.data() + 4 * c)),
                                                  _mm256_cvtpd_ps(Load(first.data() + 4 * c))));
  }
}

// dv += y (paired floats), in doubles. y, the solve's change from its start, is small beside dv,
// so its float rounding (a few 1e-8 of y) stays far below the tolerance.
void AddChange(int nv, const float* y, Eigen::VectorXd& dv) noexcept {
  for (int m = 0; 2 * m < nv; ++m) {
    const F8 ym = _mm256_loadu_ps(y + 8 * m);
    double* first = dv.data() + 3 * m;
    double* second = dv.data() + 3 * (nv - 1 - m);
    Store3(first, Load3(first) + V4(_mm256_cvtps_pd(_mm256_castps256_ps128(ym))));
    Store3(second, Load3(second) + V4(_mm256_cvtps_pd(_mm256_extractf128_ps(ym, 1))));
  }
}

}  // namespace

void FillPairedBlocks(const Model& model, State& state) noexcept {
  const int nv = model.num_vertices;
  for (int k = 0; 2 * k < nv; ++k) {
    StorePair(state.ssor_precond[k], state.ssor_precond[nv - 1 - k], state.paired_precond.data() + 24 * k);
    StorePair(state.ssor_diag[k], state.ssor_diag[nv - 1 - k], state.paired_diag.data() + 24 * k);
  }
}

SolveStats PairedIterations(const Model& model, State& state, const std::vector<Packed3>& r,
                            const Eigen::VectorXd& b0, Eigen::VectorXd& dv, SolveStats stats,
                            int max_iterations) noexcept {
  const int nv = model.num_vertices;
  float* rt = state.paired_r.data();  // r̃
  float* p = state.paired_p.data();   // p̃
  float* t = state.paired_t.data();
  float* u = state.paired_u.data();
  float* y = state.paired_y.data();  // the solution's change, Σ α t
  const float* g = state.paired_diag.data();
  std::fill(state.paired_y.begin(), state.paired_y.end(), 0.0f);
  ToPairs(nv, [&](int i) FABRIC_INLINE_LAMBDA { return Load(r[i].data()); }, state.paired_src.data());
  ToPairs(nv, [&](int i) FABRIC_INLINE_LAMBDA { return Load3(b0.data() + 3 * i); }, state.paired_src2.data());
  // r̃ = E⁻¹ r, and r̃ of the zero guess into u: δ0 = b'' M⁻¹ b'
  SweepsFor<false, false>(model, state, Vectors{nullptr, nullptr, 0.0f, nullptr, rt, state.paired_src.data(),
                                                state.paired_src2.data(), u});
  const double delta0 = GNorm2(nv, g, u);
  // z̃ = G r̃, p̃ = z̃, δ = r̃' z̃
  F8 d = _mm256_setzero_ps();
  for (int k = 0; 2 * k < nv; ++k) {
    const F8 rk = _mm256_loadu_ps(rt + 8 * k), zk = Times<PairLanes>(g + 24 * k, rk);
    _mm256_storeu_ps(p + 8 * k, zk);
    d = _mm256_fmadd_ps(rk, zk, d);
  }
  double delta = SumLanes(d, _mm_setzero_ps());
  if (!StartedAt(stats, delta0, delta)) return stats;
  const double stop = StopThreshold(model, delta0);
  int k = 0;
  double beta = 0.0;
  while (delta > stop && k < max_iterations) {
    const Vectors x{p, u, static_cast<float>(beta), t, u, nullptr, nullptr, nullptr};
    const double pq = k > 0 ? SweepsFor<true, true>(model, state, x) : SweepsFor<true, false>(model, state, x);
    if (!(pq > 0.0)) {  // loss of positive definiteness (or NaN): dv keeps the last iterate
      AddChange(nv, y, dv);
      return EndedAt(stats, k, delta, stop, true);
    }
    const double alpha = delta / pq;
    const F8 a = _mm256_set1_ps(static_cast<float>(alpha));
    // y += α t;  r̃ -= α q̃;  z̃ = G r̃ (into u);  δ = r̃' z̃
    F8 dot = _mm256_setzero_ps();
    for (int m = 0; 2 * m < nv; ++m) {
      const F8 tm = _mm256_loadu_ps(t + 8 * m);
      _mm256_storeu_ps(y + 8 * m, _mm256_fmadd_ps(a, tm, _mm256_loadu_ps(y + 8 * m)));
      const F8 rm = _mm256_fnmadd_ps(a, _mm256_add_ps(_mm256_loadu_ps(u + 8 * m), tm), _mm256_loadu_ps(rt + 8 * m));
      const F8 zm = Times<PairLanes>(g + 24 * m, rm);
      _mm256_storeu_ps(rt + 8 * m, rm);
      _mm256_storeu_ps(u + 8 * m, zm);
      dot = _mm256_fmadd_ps(rm, zm, dot);
    }
    const double delta_new = SumLanes(dot, _mm_setzero_ps());
    beta = delta_new / delta;
    delta = delta_new;
    ++k;
  }
  if (k > 0) AddChange(nv, y, dv);
  return EndedAt(stats, k, delta, stop, false);
}

#else  // without AVX2 and FMA the paired sweeps are never enabled (WantsPairedSweeps)

void FillPairedBlocks(const Model&, State&) noexcept {}
SolveStats PairedIterations(const Model&, State&, const std::vector<Packed3>&, const Eigen::VectorXd&,
                            Eigen::VectorXd&, SolveStats stats, int) noexcept {
  return stats;
}

#endif

}  // namespace fabric::sim::internal
