// Model: compiled once from a SceneSpec, immutable while a session runs. It holds the rest
// shape, per-triangle rest data, lumped masses, the block sparsity pattern with each
// triangle's scatter slots, and only the force terms the scene uses.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Dense>  // cross products and small inverses are used throughout sim

#include "fabric/sim/material.h"
#include "fabric/common/result.h"
#include "fabric/sim/scene.h"

namespace fabric::sim {

// Rest data of one co-rotational membrane triangle (Etzmuss et al. 2003).
struct MembraneElement {
  std::array<int, 3> v{};       // vertex indices
  Eigen::Vector2d p1, p2;       // rest coordinates of vertices 1, 2 in the material frame
                                // (vertex 0 at the origin, x along the projected warp), m
  Eigen::Matrix2d dm_inv;       // inverse of D_m = [p1, p2]
  double area = 0.0;            // rest area, m²
  std::array<int, 9> slot;      // stored block of vertex pair (a, b) at index 3 a + b (the
                                // block (v[a], v[b]) itself if v[a] <= v[b], else its transpose)
};

// CSR pattern of 3x3 blocks. Row i lists its columns in increasing order (its slots); the
// matrix is symmetric, so only the upper triangle (j >= i) is stored, in row order, and a slot
// left of its row's diagonal (j < i) reads its stored block transposed: half the memory a
// product streams.
struct BlockPattern {
  std::vector<int> row_start;  // (nv + 1)
  std::vector<int> col;        // (nslots)
  std::vector<int> diag;       // slot of block (i, i)   (nv)
  std::vector<int> block;      // stored block of each slot   (nslots)
  int num_stored = 0;          // stored (upper) blocks
};

// A scalar sparse symmetric matrix in CSR form, applied to each coordinate alike (K ⊗ I3).
struct ScalarCsr {
  std::vector<int> row_start;  // (n + 1)
  std::vector<int> col;        // (nnz)
  std::vector<double> value;   // (nnz)
  std::vector<double> diag;    // (n)
};

// One row of an SSOR sweep in its SweepStream: the membrane slots [block_begin, block_end) and
// the bending entries outside the membrane pattern [bending_begin, bending_end).
struct SweepRow {
  int block_begin = 0, block_end = 0;
  int bending_begin = 0, bending_end = 0;
  bool operator==(const SweepRow&) const = default;
};

// What one direction of the SSOR sweeps sums over: for the forward sweep, the columns of each
// row that it visits before the row; for the backward sweep, those it visits after it. The
// entries are laid out in the order that sweep visits the rows, so it reads them front to back.
// Each off-diagonal block is stored once (State::sweep_blocks), as its rows, at its slot in the
// forward stream; the backward stream reads the block of (i, j) as the columns of the forward
// one of (j, i), A_ij = A_jiᵀ.
struct SweepStream {
  std::vector<SweepRow> rows;          // (nv), by vertex
  std::vector<int> block_col;          // 4 x the slot's column: its offset in a packed vector
  // forward stream only: the slot's stored membrane block (BlockPattern::block), and K_b(i, j),
  // added to its block's diagonal
  std::vector<int> block_source;
  std::vector<double> block_bending;
  std::vector<int> block_mirror;       // backward stream only: the forward slot of (j, i)
  std::vector<int> bending_col;        // 4 x the column of each bending entry
  std::vector<double> bending_value;   // K_b(i, j)
  bool operator==(const SweepStream&) const = default;
};

// Four triangles of the force loop, one per lane of the solver's 4-wide registers, with the
// element data their kernels read laid out lane by lane. A batch of fewer than four triangles
// repeats its first one in the unused lanes, whose results are dropped.
struct TriangleLanes {
  int count = 0;                          // lanes in use
  std::array<int, 4> t{};                 // the triangle of each lane
  std::array<std::array<int, 4>, 3> v{};  // v[k]: corner k's vertex, lane by lane
  // the rows g1, g2 of D_m⁻¹, the rest corners p1, p2 and the rest area, lane by lane
  alignas(32) double g1x[4], g1y[4], g2x[4], g2y[4];
  alignas(32) double p1x[4], p1y[4], p2x[4], p2y[4];
  alignas(32) double area[4];
  // The stiffness blocks' scatter, lane by lane: for each corner pair (a, b) with a <= b in the
  // order (0,0), (0,1), (0,2), (1,1), (1,2), (2,2), the 2x2 block of K whose R k R' lands in the
  // stored block (K_ab, or K_ba where v[a] > v[b] and the stored block is the transpose),
  // column-major, and that stored block's index: one contiguous read per triangle (the element
  // keeps no K: ElementStiffness in membrane.h). Bit p of `first` says that pair p is the first to reach its stored
  // block in the order the step adds the triangles (the batches in turn, lane by lane), so it
  // stores instead of adding, and no pass has to clear the blocks first.
  struct Scatter {
    alignas(32) double k[6][4];
    int slot[6];
    unsigned first = 0;
  };
  Scatter scatter[4];
};

// How a step splits its work over two threads (solver.threads == 2); one thread sweeps the
// SSOR in the same order. A mesh without a narrow separator (or a tiny one) has everything in
// part 0 and the other ranges empty.
struct ThreadSplit {
  // Vertex index ranges: part 0 [0, part0_end), the separator [part0_end, part1_begin), part 1
  // [part1_begin, nv). No block of A (membrane or bending) couples part 0 with part 1, so the
  // SSOR sweeps visit both parts at once, part 0 ascending and part 1 descending (on two
  // threads, or interleaved row by row on one), and then the separator (a few grid rows).
  int part0_end = 0;
  int part1_begin = 0;
  // On two threads (solver.threads = 2) a part is cut again by a band of its own where that
  // band is narrow (a part of a 64² grid, not of a 32² one), so that each thread, too, has two
  // independent sweep chains to overlap: part p's rows [its begin, chain_a_end[p]) ascending and
  // [chain_b_begin[p], its end) descending, a row of each in turn, then its band [chain_a_end[p],
  // chain_b_begin[p]) ascending. (With one chain a thread, each core waited on its recurrence.)
  // Uncut, part 0 is one ascending chain (both equal part0_end) and part 1 one descending chain
  // (both equal part1_begin): the order one thread sweeps. A cut makes another sweep order, so
  // the two-thread solve of such a cloth is another SSOR than one thread's, agreeing with it to
  // the PCG tolerance.
  int chain_a_end[2] = {0, 0};
  int chain_b_begin[2] = {0, 0};
  // the direction the forward sweep takes through part p's band: 1 ascending, or -1 descending
  // (part 1's under the paired sweeps, whose band pairs with part 0's turned half a turn)
  int band_step[2] = {1, 1};
  // part p's vertex range: [0, part0_end) or [part1_begin, num_vertices)
  struct Range {
    int begin, end;
  };
  Range Part(int p, int num_vertices) const noexcept {
    return p == 0 ? Range{0, part0_end} : Range{part1_begin, num_vertices};
  }
  // The forward sweep's and the backward sweep's rows. Earlier than a row of part 0 are its
  // columns below it, of part 1 those above it, of a separator row its columns in the two parts
  // and in the separator below it.
  SweepStream forward, backward;
  // The force loop: the triangles with every vertex below vertex_half (part 0), those with
  // every vertex at or above it (part 1), then those that straddle it (after both, on one
  // thread). Part 0 and part 1 write disjoint force rows and stiffness blocks.
  int vertex_half = 0;
  std::vector<int> triangles;  // (nt) in that order
  int triangles_part0_end = 0;
  int triangles_part1_end = 0;
  // the same triangles four at a time, each range of the three cut into its own batches:
  // part 0's batches [0, lanes_part0_end), part 1's up to lanes_part1_end, then the straddling
  std::vector<TriangleLanes> lanes;
  int lanes_part0_end = 0;
  int lanes_part1_end = 0;
};

// The SSOR sweeps in single precision, two rows in the eight lanes of one AVX register (where
// SolverOptions::single_precision_sweeps applies: one thread, an SSOR tolerance of at least
// kSinglePrecisionTolerance, and a mesh whose vertex i and vertex nv - 1 - i, its partner, have
// the same neighbours turned half a turn, as a grid numbered row by row has). Vertex i < nv / 2
// and its partner share pair i: their packed vectors are pair i's eight floats, i's first. The
// sweeps run in the order of ThreadSplit (one thread, each part cut by its band): part 0's chain
// A with part 1's chain B as one chain of pairs, part 0's chain B with part 1's chain A as
// another (the partners of one chain's rows are the other's, row by row), the two run a row of
// each in turn; then the two bands as a third; then the separator, a vertex a row.
struct PairedSweeps {
  bool enabled = false;
  struct Chain {
    int first = 0, step = 1, n = 0;  // forward order: first + step k, k < n
  };
  // of the pairs' first vertices (each below nv / 2): the two chains, a row of each in turn,
  // then the bands (part 0's, ascending, with part 1's, descending)
  Chain pair_chains[3];
  Chain separator;  // its rows one vertex at a time
  struct Row {
    int slot_begin = 0, slot_end = 0, bending_begin = 0, bending_end = 0;
    bool swaps = false;  // a pair row with a slot whose pair holds the neighbour second
  };
  // A row's slots in the forward and in the backward sweep: of a pair by its first vertex, of a
  // single row by its vertex (nv each)
  std::vector<Row> forward, backward;
  // pair rows' slots: the float offset of the neighbour's pair (8 x its index), whether that
  // pair holds the neighbour second (its halves then swap), and the pair block (both rows' 3x3
  // blocks as three rows of eight floats: row r of the first vertex's, then of its partner's)
  std::vector<int> pair_col, pair_block;
  std::vector<std::uint8_t> pair_swap;
  std::vector<int> pair_bending_col;
  std::vector<std::uint8_t> pair_bending_swap;
  std::vector<float> pair_bending_value;  // K_b(i, j), then the partner's: 2 an entry
  // single rows' slots: the float offset of the neighbour's four floats (VertexOffset) and the
  // single block (the block's rows, four floats each)
  std::vector<int> single_col, single_block;
  std::vector<int> single_bending_col;
  std::vector<float> single_bending_value;  // K_b(i, j): 1 an entry
  // The float blocks (State::paired_blocks): the pair blocks, 24 floats each (rows 8 floats
  // apart), then the single blocks, 12 each (rows 4 apart). BuildSsor writes each forward slot k
  // of ThreadSplit::forward (a sweep block) also as floats, at float_dest[d] for d in
  // [float_dest_start[k], float_dest_start[k + 1]) (a pair block's half, or a single block).
  int num_pair_blocks = 0, num_single_blocks = 0;
  std::vector<int> float_dest_start, float_dest;
  // vertex v's four floats in a paired vector: in pair v (first) or pair nv - 1 - v (second)
  static int VertexOffset(int v, int nv) noexcept { return 2 * v < nv ? 8 * v : 8 * (nv - 1 - v) + 4; }
};

// Which force terms and features a model was built with: a scene pays only for these.
struct Components {
  bool membrane = true;
  bool bending = false;
  bool membrane_damping = false;
  bool bending_damping = false;
  bool gravity = false;
  bool pins = false;
  bool fingers = false;
  std::vector<std::string> Names() const;
};

struct Model {
  int num_vertices = 0;
  int num_triangles = 0;
  double dt = 0.0;                  // s
  Eigen::Vector3d gravity;          // m/s²
  SolverOptions solver;
  Material material;
  Eigen::Matrix3d elasticity;  // the material's plane-stress tensor C, N/m (Voigt)
  Components components;

  std::vector<Eigen::Vector3d> rest_positions;  // (nv)
  std::vector<std::array<int, 3>> triangles;    // (nt)
  std::vector<double> mass;                     // lumped (mixed Voronoi) mass, kg   (nv)
  std::vector<double> vertex_area;              // rest area lumped on the vertex, m² (nv)
  std::vector<MembraneElement> elements;        // (nt)
  BlockPattern pattern;

  // Bending: the constant Hessian K_b of the quadratic bending energy ½ x' (K_b ⊗ I3) x,
  // in N/m. Empty (no rows) when the scene has no bending.
  ScalarCsr bending;
  ThreadSplit split;
  PairedSweeps paired;

  std::vector<FingerSpec> fingers;     // fingertip spheres (empty: no contact code runs)

  // the triangles around each vertex (CSR: those of vertex i are
  // vertex_triangles[vertex_triangle_start[i] .. vertex_triangle_start[i + 1]))
  std::vector<int> vertex_triangle_start;  // (nv + 1)
  std::vector<int> vertex_triangles;       // (3 nt)
  std::vector<double> vertex_spacing;      // shortest rest edge at each vertex, m (nv)

  std::vector<int> pinned;             // sorted vertex indices
  std::vector<std::uint8_t> is_pinned;  // (nv)

  // Grid dimensions when the mesh was a grid (0 otherwise), for naming edges in outputs.
  int grid_nx = 0;
  int grid_ny = 0;

  double mass_sum = 0.0;  // total mass, kg
  double total_mass() const { return mass_sum; }
};

// Builds the model. Fails with a message on an invalid scene or mesh.
Result<Model> Compile(const SceneSpec& spec);

}  // namespace fabric::sim
