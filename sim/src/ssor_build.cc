// The SSOR preconditioner's blocks for the PCG of pcg_ssor.cc (whose header derives them): each
// step, the sweep blocks A_ij of the forward stream, and for every vertex P_i = ω D̂_i⁻¹ S_i and
// G_i = ((2 - ω) / ω) D̂_i with D̂_i = S_i A_ii S_i + (I - S_i).

#include <cmath>

#include "packed.h"
#include "paired_sweeps.h"
#include "parallel.h"
#include "system.h"

namespace fabric::sim::internal {
namespace {

// The inverse of the symmetric 3x3 matrix m = [[m00, m01, m02], [., m11, m12], [., ., m22]] by
// cofactors, its six entries in the same order; false unless m is positive definite
// (Sylvester: the leading minors are positive) and the inverse finite
struct Symmetric3 {
  double m00, m01, m02, m11, m12, m22;
};
FABRIC_INLINE bool InvertSpd(const Symmetric3& m, Symmetric3& inverse) noexcept {
  const double c00 = m.m11 * m.m22 - m.m12 * m.m12, c01 = m.m02 * m.m12 - m.m01 * m.m22;
  const double c02 = m.m01 * m.m12 - m.m02 * m.m11;
  const double det = m.m00 * c00 + m.m01 * c01 + m.m02 * c02, minor2 = m.m00 * m.m11 - m.m01 * m.m01;
  if (!(m.m00 > 0.0) || !(minor2 > 0.0) || !(det > 0.0) || !std::isfinite(det)) return false;
  const double r = 1.0 / det;
  inverse = {r * c00, r * c01, r * c02, r * (m.m00 * m.m22 - m.m02 * m.m02), r * (m.m02 * m.m01 - m.m00 * m.m12),
             r * minor2};
  // an overflowed entry makes the sum infinite or NaN
  return std::isfinite(inverse.m00 + inverse.m01 + inverse.m02 + inverse.m11 + inverse.m12 + inverse.m22);
}
bool InvertSpd(const Eigen::Matrix3d& m, Eigen::Matrix3d& inverse) noexcept {
  Symmetric3 i;
  if (!InvertSpd(Symmetric3{m(0, 0), m(0, 1), m(0, 2), m(1, 1), m(1, 2), m(2, 2)}, i)) return false;
  inverse << i.m00, i.m01, i.m02, i.m01, i.m11, i.m12, i.m02, i.m12, i.m22;
  return true;
}

// packed columns of a symmetric 3x3 matrix times s
void StoreScaled(const Symmetric3& m, double s, PackedBlock& out) noexcept {
  double* d = out.data();
  Store(d, V4{s * m.m00, s * m.m01, s * m.m02, 0.0});
  Store(d + 4, V4{s * m.m01, s * m.m11, s * m.m12, 0.0});
  Store(d + 8, V4{s * m.m02, s * m.m12, s * m.m22, 0.0});
}

// P_i = ω A_ii⁻¹ and G_i = ((2 - ω) / ω) A_ii of a free vertex (S = I, most of them), with
// A_ii = c_m K_ii + diagonal_add I, straight from the packed block into the packed results,
// without 3x3 temporaries; false (and zeros) unless A_ii is positive definite
FABRIC_INLINE bool BuildFreeRow(const PackedBlock& k, double cm, double diagonal_add, double omega, double g_scale,
                                PackedBlock& precond, PackedBlock& g) noexcept {
  const double* d = k.data();  // column c, row r at d[4 c + r]; K_ii is symmetric
  const Symmetric3 a{cm * d[0] + diagonal_add, cm * d[4], cm * d[8], cm * d[5] + diagonal_add, cm * d[9],
                     cm * d[10] + diagonal_add};
  Symmetric3 inverse;
  if (!InvertSpd(a, inverse)) {
    precond.setZero();
    g.setZero();
    return false;
  }
  StoreScaled(inverse, omega, precond);
  StoreScaled(a, g_scale, g);
  return true;
}

// BuildFreeRow for four free vertices at once, one per lane: the same formulas on the same
// entries (the upper triangle of c_m K_ii + diagonal_add I), with one division for the four and
// the blocks moved in and out of the lanes by transposes (one vertex at a time, the scalar
// inverse was about 5 % of the 32² step). The compiler may fuse a multiply and an add where it
// did not in the scalar code, so an entry can differ from BuildFreeRow's in its last bit. False,
// with nothing written, unless all four A_ii are positive definite: the caller then builds them
// one by one.
FABRIC_INLINE bool BuildFreeRows4(const PackedBlock* const (&k)[4], V4 diagonal_add, double cm, double omega,
                                  double g_scale, PackedBlock* const (&precond)[4],
                                  PackedBlock* const (&g)[4]) noexcept {
#if !defined(__AVX__)
  return false;  // (the one-by-one path; the lanes' comparisons below are AVX's)
#else
  // lane m of entry (r, c): K_ii of vertex m at column c, row r (d[4 c + r]); its upper triangle
  auto entry = [&](int at) FABRIC_INLINE_LAMBDA {
    return V4{k[0]->data()[at], k[1]->data()[at], k[2]->data()[at], k[3]->data()[at]};
  };
  const V4 m00 = cm * entry(0) + diagonal_add, m01 = cm * entry(4), m02 = cm * entry(8);
  const V4 m11 = cm * entry(5) + diagonal_add, m12 = cm * entry(9), m22 = cm * entry(10) + diagonal_add;
  const V4 c00 = m11 * m22 - m12 * m12, c01 = m02 * m12 - m01 * m22, c02 = m01 * m12 - m02 * m11;
  const V4 det = m00 * c00 + m01 * c01 + m02 * c02, minor2 = m00 * m11 - m01 * m01;
  const V4 zero = {};
  // Sylvester's test and a finite determinant (each comparison is false for NaN)
  auto positive = [&](V4 x) FABRIC_INLINE_LAMBDA { return _mm256_cmp_pd(x, zero, _CMP_GT_OQ); };
  const __m256d finite_det = _mm256_cmp_pd(det, Splat(HUGE_VAL), _CMP_LT_OQ);
  const __m256d definite = _mm256_and_pd(_mm256_and_pd(positive(m00), positive(minor2)),
                                         _mm256_and_pd(positive(det), finite_det));
  if (_mm256_movemask_pd(definite) != 0xF) return false;
  const V4 r = Splat(1.0) / det;
  V4 i00 = r * c00, i01 = r * c01, i02 = r * c02;
  V4 i11 = r * (m00 * m22 - m02 * m02), i12 = r * (m02 * m01 - m00 * m12), i22 = r * minor2;
  // an overflowed entry makes the sum infinite or NaN
  const V4 sum = i00 + i01 + i02 + i11 + i12 + i22;
  if (_mm256_movemask_pd(_mm256_cmp_pd(sum * 0.0, zero, _CMP_EQ_OQ)) != 0xF) return false;
  // out of the lanes: the columns (x0, x1, x2) of each vertex's symmetric block, times s
  auto store = [&](V4 x00, V4 x01, V4 x02, V4 x11, V4 x12, V4 x22, double scale,
                   PackedBlock* const (&out)[4]) FABRIC_INLINE_LAMBDA {
    V4 col[3][4] = {{scale * x00, scale * x01, scale * x02, zero},
                    {scale * x01, scale * x11, scale * x12, zero},
                    {scale * x02, scale * x12, scale * x22, zero}};
    for (int c = 0; c < 3; ++c) {
      Transpose(col[c][0], col[c][1], col[c][2], col[c][3]);
      for (int m = 0; m < 4; ++m) Store(out[m]->data() + 4 * c, col[c][m]);
    }
  };
  store(i00, i01, i02, i11, i12, i22, omega, precond);
  store(m00, m01, m02, m11, m12, m22, g_scale, g);
  return true;
#endif
}

// The blocks of row i of the forward stream: A_ij = c_m K_ij + c_b K_b,ij I, row r at
// data() + 4 r. The stored block of (i, j) holds the columns of K_ij where i < j, so its rows are
// the transpose; where i > j it holds those of K_ji, and the columns of K_ji are the rows of
// A_ij = K_jiᵀ. With the paired sweeps also as floats, where PairedSweeps::float_dest says.
// Where the float copies go (PairedSweeps::float_dest, as raw pointers: reached through the
// model they were reloaded at every slot); floats is null without the paired sweeps
struct FloatCopies {
  const int* start;
  const int* dest;
  int singles;  // the single blocks' first float (their rows 4 floats apart, a pair block's 8)
  float* floats;
};

void FillSweepBlocks(const SweepStream& forward, int i, const State& state, double cm, bool bending,
                     const FloatCopies& copies, std::vector<PackedBlock>& out) noexcept {
  const SweepRow r = forward.rows[i];
  for (int k = r.block_begin; k < r.block_end; ++k) {
    const double* d = state.stiffness_blocks[forward.block_source[k]].data();
    const double kb = bending ? state.bending_coeff * forward.block_bending[k] : 0.0;
    V4 rows[3];
    if (4 * i < forward.block_col[k]) {
      rows[0] = cm * V4{d[0], d[4], d[8], 0.0} + V4{kb, 0.0, 0.0, 0.0};
      rows[1] = cm * V4{d[1], d[5], d[9], 0.0} + V4{0.0, kb, 0.0, 0.0};
      rows[2] = cm * V4{d[2], d[6], d[10], 0.0} + V4{0.0, 0.0, kb, 0.0};
    } else {
      rows[0] = cm * Load(d) + V4{kb, 0.0, 0.0, 0.0};
      rows[1] = cm * Load(d + 4) + V4{0.0, kb, 0.0, 0.0};
      rows[2] = cm * Load(d + 8) + V4{0.0, 0.0, kb, 0.0};
    }
    double* a = out[k].data();
    for (int row = 0; row < 3; ++row) Store(a + 4 * row, rows[row]);
    if (!copies.floats) continue;
    for (int at = copies.start[k]; at < copies.start[k + 1]; ++at) {
      float* f = copies.floats + copies.dest[at];
      const int stride = copies.dest[at] < copies.singles ? 8 : 4;
      for (int row = 0; row < 3; ++row) StoreFloats(f + stride * row, rows[row]);
    }
  }
}

}  // namespace

bool BuildSsor(const Model& model, State& state) noexcept {
  const double omega = model.solver.ssor_omega;
  const double g_scale = (2.0 - omega) / omega;
  const double cm = state.membrane_coeff;
  const bool bending = model.components.bending;
  bool ok[2] = {true, true};
  const PairedSweeps& paired = model.paired;
  const FloatCopies copies{paired.float_dest_start.data(), paired.float_dest.data(), 24 * paired.num_pair_blocks,
                           paired.enabled ? state.paired_blocks.data() : nullptr};
  ParallelFor(state, model.num_vertices, [&](int begin, int end, int part) {
    // the sweep blocks of these rows, A_ij = c_m K_ij + c_b K_b,ij I as its rows
    for (int i = begin; i < end; ++i) {
      FillSweepBlocks(model.split.forward, i, state, cm, bending, copies, state.sweep_blocks);
    }
    // the free rows four at a time (BuildFreeRows4), whatever lies between them
    int lanes[4], queued = 0;
    auto free_row = [&](int i) {
      if (!BuildFreeRow(state.stiffness_blocks[model.pattern.block[model.pattern.diag[i]]], cm,
                        DiagonalAdd(model, state, i), omega, g_scale, state.ssor_precond[i], state.ssor_diag[i])) {
        ok[part] = false;
      }
    };
    auto free_rows = [&]() {
      const PackedBlock* k[4];
      PackedBlock *precond[4], *g[4];
      V4 add;
      for (int m = 0; m < 4; ++m) {
        const int i = lanes[m];
        k[m] = &state.stiffness_blocks[model.pattern.block[model.pattern.diag[i]]];
        precond[m] = &state.ssor_precond[i];
        g[m] = &state.ssor_diag[i];
        add[m] = DiagonalAdd(model, state, i);
      }
      if (!BuildFreeRows4(k, add, cm, omega, g_scale, precond, g)) {
        for (int m = 0; m < 4; ++m) free_row(lanes[m]);
      }
    };
    for (int i = begin; i < end; ++i) {
      const FilterKind filter = state.filter[i];
      if (filter == FilterKind::kFree) {
        lanes[queued++] = i;
        if (queued == 4) free_rows(), queued = 0;
        continue;
      }
      Eigen::Matrix3d a = cm * MembraneDiagonal(model, state, i);
      a.diagonal().array() += DiagonalAdd(model, state, i);
      if (filter == FilterKind::kFixed) {
        // S = 0: P_i = 0 and G_i = 0, and the test below passes unless A_ii is not finite
        state.ssor_precond[i].setZero();
        state.ssor_diag[i].setZero();
        if (!AllFinite(a)) ok[part] = false;
        continue;
      }
      // a vertex constrained along one or two axes: S A S + (I - S) and its inverse
      const Eigen::Matrix3d s = FilterMatrix(state, i);
      const Eigen::Matrix3d sas = s * a * s;
      Eigen::Matrix3d inverse;
      if (!InvertSpd(Eigen::Matrix3d(sas + (Eigen::Matrix3d::Identity() - s)), inverse)) {
        ok[part] = false;
        state.ssor_precond[i].setZero();
        state.ssor_diag[i].setZero();
        continue;
      }
      state.ssor_precond[i] = Pack(Eigen::Matrix3d(omega * inverse * s));
      state.ssor_diag[i] = Pack(Eigen::Matrix3d(g_scale * sas));
    }
    for (int m = 0; m < queued; ++m) free_row(lanes[m]);
  });
  if (model.paired.enabled) FillPairedBlocks(model, state);
  return ok[0] && ok[1];
}

}  // namespace fabric::sim::internal
