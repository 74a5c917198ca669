// The two-thread step computes the same step as the single-thread one. Up to the size where two
// threads cut their parts again (ThreadSplit::chain_a_end; a 64² grid's, not a 32² one's) both
// sweep the SSOR in the same order (Model::split: one thread interleaves the two parts that two
// threads run at once), so with either preconditioner the two differ only in the order of the
// dot products' partial sums: a few ulps per iteration, which can end a solve one iteration
// sooner or later. Where the parts are cut, the two are different SSORs, equal to the PCG's
// tolerance.
// The split itself is checked: its parts share no block of A and its triangle groups write
// disjoint rows.
#include <gtest/gtest.h>

#include "fabric/sim/contact.h"
#include "test_scenes.h"

namespace fabric::sim {
namespace {

State PressAndRun(int threads, int steps, PreconditionerType preconditioner, int n = 24) {
  auto spec = testing::PinnedDampedCloth(0.2, n);
  spec.solver.threads = threads;
  spec.solver.preconditioner = preconditioner;
  spec.solver.tolerance = 1e-8;
  spec.solver.velocity_tolerance = 1e-9;
  spec.solver.max_iterations = 1000;
  FingerSpec f;
  f.name = "index";
  f.friction_static = f.friction_kinetic = 0.3;
  f.path = {{0.0, {0.15, 0.15, 0.01}}, {0.1, {0.15, 0.15, -0.02}}};
  spec.fingers = {f};
  const Model m = testing::CompileOrDie(spec);
  State s = MakeState(m);
  for (int k = 0; k < steps; ++k) {
    SetFingersFromPaths(m, s);
    EXPECT_FALSE(Rejected(Step(m, s)));
  }
  return s;
}

// position_tolerance: of the cloth size
void ExpectSameRun(PreconditionerType preconditioner, double position_tolerance, int n = 24,
                   double velocity_tolerance = 1e-7) {
  const State one = PressAndRun(1, 150, preconditioner, n), two = PressAndRun(2, 150, preconditioner, n);
  const double scale = one.x.cwiseAbs().maxCoeff();
  const double dx = (one.x - two.x).cwiseAbs().maxCoeff();
  const double dv = (one.v - two.v).cwiseAbs().maxCoeff();
  std::printf("%s, threads 1 vs 2 after 150 steps: max |dx| %.3g m, max |dv| %.3g m/s\n", ToString(preconditioner),
              dx, dv);
  EXPECT_LT(dx, position_tolerance * scale);
  EXPECT_LT(dv, velocity_tolerance);
  EXPECT_EQ(one.fingers[0].contacts.size(), two.fingers[0].contacts.size());
}

// stated tolerances: 1e-7 m/s in velocity and 1e-9 of the cloth size in position (round-off;
// measured with -march=native: block Jacobi 2.3e-11 m, SSOR 1.3e-15 m; the block-Jacobi figure
// moves with any change of round-off in the step: it was 1.2e-12 m at 1513df0)
TEST(Threads, TwoThreadsGiveTheSingleThreadStepWithBlockJacobi) {
  ExpectSameRun(PreconditionerType::kBlockJacobi, 1e-9);
}

TEST(Threads, TwoThreadsGiveTheSingleThreadStepWithSsor) { ExpectSameRun(PreconditionerType::kSsor, 1e-9); }

// At 64² two threads cut each part into two chains (ThreadSplit::chain_a_end), another SSOR:
// the two runs agree to the PCG's tolerance (1e-8), not to round-off. Stated tolerances: 1e-7
// of the cloth size, 1e-6 m/s (measured: 1.5e-9 m of 0.2 m, 9.1e-8 m/s)
TEST(Threads, TwoThreadsCuttingTheirPartsGiveTheSingleThreadStepToThePcgTolerance) {
  // the scene of the runs is cut on two threads (else this would compare one order with itself)
  auto spec = testing::PinnedDampedCloth(0.2, 64);
  spec.solver.threads = 2;
  const Model two = testing::CompileOrDie(spec);
  for (int p = 0; p < 2; ++p) {
    ASSERT_LT(two.split.chain_a_end[p], two.split.chain_b_begin[p]) << "part " << p << " is not cut";
  }
  ExpectSameRun(PreconditionerType::kSsor, 1e-7, 64, 1e-6);
}

TEST(Threads, SplitPartsShareNoBlockAndTheSeparatorIsNarrow) {
  auto spec = testing::GridScene(0.2, 0.2, 32, 32, testing::ClothMaterial(true));
  spec.solver.threads = 2;
  const Model m = testing::CompileOrDie(spec);
  const ThreadSplit& s = m.split;
  const int nv = m.num_vertices;
  // balanced, with a separator of a few grid rows (the bending stencil reaches two rows)
  EXPECT_GT(s.part0_end, 0);
  EXPECT_LE(s.part0_end, s.part1_begin);
  EXPECT_LT(s.part1_begin, nv);
  EXPECT_LE(s.part1_begin - s.part0_end, 4 * 32);
  EXPECT_LE(std::abs(s.part0_end - (nv - s.part1_begin)), 32);
  auto part = [&](int i) { return i < s.part0_end ? 0 : i >= s.part1_begin ? 1 : 2; };
  for (int i = 0; i < nv; ++i) {
    for (int k = m.pattern.row_start[i]; k < m.pattern.row_start[i + 1]; ++k) {
      EXPECT_EQ(part(i) + part(m.pattern.col[k]) == 1, false) << "membrane block " << i << ", " << m.pattern.col[k];
    }
    for (int k = m.bending.row_start[i]; k < m.bending.row_start[i + 1]; ++k) {
      EXPECT_EQ(part(i) + part(m.bending.col[k]) == 1, false) << "bending entry " << i << ", " << m.bending.col[k];
    }
  }
  // the force loop's groups: every triangle once; part 0's below vertex_half, part 1's above
  ASSERT_EQ(static_cast<int>(s.triangles.size()), m.num_triangles);
  std::vector<int> seen(m.num_triangles, 0);
  for (int k = 0; k < m.num_triangles; ++k) {
    const auto& tri = m.triangles[s.triangles[k]];
    ++seen[s.triangles[k]];
    for (int v : tri) {
      if (k < s.triangles_part0_end) {
        EXPECT_LT(v, s.vertex_half);
      } else if (k < s.triangles_part1_end) {
        EXPECT_GE(v, s.vertex_half);
      }
    }
  }
  for (int t = 0; t < m.num_triangles; ++t) EXPECT_EQ(seen[t], 1) << t;
  EXPECT_LT(m.num_triangles - s.triangles_part1_end, m.num_triangles / 8);  // few straddle
}

// below the size where two threads cut their parts
TEST(Threads, OneThreadSweepsInTheTwoThreadOrder) {
  auto spec = testing::GridScene(0.2, 0.2, 16, 16, testing::ClothMaterial(true));
  const Model one = testing::CompileOrDie(spec);
  spec.solver.threads = 2;
  const Model two = testing::CompileOrDie(spec);
  EXPECT_LT(one.split.part0_end, one.num_vertices);  // split, though one thread runs it
  EXPECT_EQ(one.split.part0_end, two.split.part0_end);
  EXPECT_EQ(one.split.part1_begin, two.split.part1_begin);
  EXPECT_TRUE(one.split.forward == two.split.forward);
  EXPECT_TRUE(one.split.backward == two.split.backward);
  EXPECT_EQ(one.split.triangles, two.split.triangles);
}

// The forward sweep's order as ThreadSplit documents it: each part's chain A ascending, its
// chain B descending and its band ascending (part 0, then part 1), then the separator; and each
// vertex's region in it: 0, 1, 2 the chain A, chain B and band of part 0, 3, 4, 5 those of part
// 1, 6 the separator
struct SweepOrder {
  std::vector<int> position, region;
};
SweepOrder ForwardOrder(const Model& m) {
  const ThreadSplit& split = m.split;
  const int n = m.num_vertices;
  SweepOrder o{std::vector<int>(n, -1), std::vector<int>(n, -1)};
  int next = 0;
  auto visit = [&](int v, int region) {
    o.position[v] = next++;
    o.region[v] = region;
  };
  for (int p = 0; p < 2; ++p) {
    const auto [begin, end] = split.Part(p, n);
    for (int v = begin; v < split.chain_a_end[p]; ++v) visit(v, 3 * p);
    for (int v = end - 1; v >= split.chain_b_begin[p]; --v) visit(v, 3 * p + 1);
    for (int v = split.chain_a_end[p]; v < split.chain_b_begin[p]; ++v) visit(v, 3 * p + 2);
  }
  for (int v = split.part0_end; v < split.part1_begin; ++v) visit(v, 6);
  return o;
}
// what no entry of A may couple: the two parts, and a part's two chains
bool Independent(int region_i, int region_j) {
  if (region_i == 6 || region_j == 6) return false;
  if (region_i / 3 != region_j / 3) return true;
  return region_i % 3 + region_j % 3 == 1;
}

// The sweeps' two streams (Model::split.forward, backward) together hold every off-diagonal
// entry of A's pattern once, in the row it belongs to: each membrane slot with its stored block
// and K_b's value there (a backward one through the forward slot of its mirror), each bending
// entry outside the membrane pattern with its value. The forward stream holds the columns the
// forward sweep visits before the row (ForwardOrder), the backward stream the others, no entry
// couples the parts or a part's two chains, and each stream lays its rows out in its sweep's
// order.
void ExpectStreamsHoldEveryEntryOnceInTheSweepsOrder(const Model& m) {
  const ThreadSplit& split = m.split;
  const int n = m.num_vertices;
  ASSERT_LT(split.part0_end, split.part1_begin);  // a separator
  const SweepOrder order = ForwardOrder(m);
  for (int v = 0; v < n; ++v) ASSERT_GE(order.position[v], 0) << "vertex " << v << " is in no region";
  const std::vector<int>& position = order.position;
  Eigen::MatrixXd bending = Eigen::MatrixXd::Zero(n, n), seen = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXi block = Eigen::MatrixXi::Constant(n, n, -1);
  for (int i = 0; i < n; ++i) {
    for (int s = m.bending.row_start[i]; s < m.bending.row_start[i + 1]; ++s) {
      if (m.bending.col[s] != i) bending(i, m.bending.col[s]) = m.bending.value[s];
    }
    for (int k = m.pattern.row_start[i]; k < m.pattern.row_start[i + 1]; ++k) {
      block(i, m.pattern.col[k]) = m.pattern.block[k];
    }
  }
  Eigen::MatrixXd streamed = Eigen::MatrixXd::Zero(n, n);
  int bending_outside = 0;
  for (const bool forward : {true, false}) {
    const SweepStream& st = forward ? split.forward : split.backward;
    std::vector<int> by_order(n);
    for (int v = 0; v < n; ++v) by_order[forward ? position[v] : n - 1 - position[v]] = v;
    int block_at = 0, bending_at = 0;
    for (int i : by_order) {
      const SweepRow& r = st.rows[i];
      EXPECT_EQ(r.block_begin, block_at) << "row " << i << " out of its sweep's order";
      EXPECT_EQ(r.bending_begin, bending_at) << "row " << i << " out of its sweep's order";
      block_at = r.block_end, bending_at = r.bending_end;
      auto check = [&](int j) {
        EXPECT_NE(j, i);
        EXPECT_FALSE(Independent(order.region[i], order.region[j]))
            << "(" << i << ", " << j << ") couples regions " << order.region[i] << " and " << order.region[j];
        EXPECT_EQ(position[j] < position[i], forward) << "(" << i << ", " << j << ") in the wrong sweep";
        EXPECT_EQ(seen(i, j), 0.0) << "(" << i << ", " << j << ") twice";
        seen(i, j) = 1.0;
      };
      for (int k = r.block_begin; k < r.block_end; ++k) {
        const int j = st.block_col[k] / 4;
        check(j);
        if (forward) {
          EXPECT_EQ(st.block_source[k], block(i, j));
          streamed(i, j) = st.block_bending[k];
          continue;
        }
        // the backward block of (i, j) is the forward one of (j, i)
        const int f = st.block_mirror[k];
        const SweepRow& fr = split.forward.rows[j];
        ASSERT_TRUE(f >= fr.block_begin && f < fr.block_end) << "(" << i << ", " << j << ")";
        EXPECT_EQ(split.forward.block_col[f], 4 * i);
        streamed(i, j) = split.forward.block_bending[f];
      }
      for (int k = r.bending_begin; k < r.bending_end; ++k) {
        const int j = st.bending_col[k] / 4;
        check(j);
        EXPECT_EQ(block(i, j), -1) << "(" << i << ", " << j << ") is inside the membrane pattern";
        streamed(i, j) = st.bending_value[k];
        ++bending_outside;
      }
    }
    EXPECT_EQ(block_at, static_cast<int>(st.block_col.size()));
    EXPECT_EQ(bending_at, static_cast<int>(st.bending_col.size()));
  }
  EXPECT_GT(bending_outside, 0);
  EXPECT_TRUE(split.forward.block_mirror.empty());
  EXPECT_TRUE(split.backward.block_source.empty() && split.backward.block_bending.empty());
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      const bool in_pattern = block(i, j) >= 0 || bending(i, j) != 0.0;
      EXPECT_EQ(seen(i, j), in_pattern ? 1.0 : 0.0) << "(" << i << ", " << j << ")";
    }
  }
  // a backward entry inside the membrane pattern has K_b(j, i): K_b = D' W D is symmetric up to
  // the round-off of its sums
  EXPECT_LT((bending - streamed).cwiseAbs().maxCoeff(), 1e-14 * bending.cwiseAbs().maxCoeff());
}

TEST(SweepStreams, HoldEveryOffDiagonalEntryOnceInTheSweepsOrder) {
  ExpectStreamsHoldEveryEntryOnceInTheSweepsOrder(
      testing::CompileOrDie(testing::GridScene(0.2, 0.2, 25, 24, testing::ClothMaterial(true))));
}

// On two threads the parts of a long grid (16 x 80: parts of 40 rows) are cut again, each by a
// band of a few grid rows into two chains of about equal size; the streams follow that order
TEST(SweepStreams, TwoThreadsCutEachPartOfALargeGridIntoTwoChains) {
  auto spec = testing::GridScene(0.1, 0.5, 16, 80, testing::ClothMaterial(true));
  spec.solver.threads = 2;
  const Model m = testing::CompileOrDie(spec);
  const ThreadSplit& s = m.split;
  for (int p = 0; p < 2; ++p) {
    const auto [begin, end] = s.Part(p, m.num_vertices);
    EXPECT_LT(begin, s.chain_a_end[p]);
    EXPECT_LT(s.chain_a_end[p], s.chain_b_begin[p]);
    EXPECT_LT(s.chain_b_begin[p], end);
    EXPECT_LE(s.chain_b_begin[p] - s.chain_a_end[p], 4 * 16) << "part " << p << "'s band";
    EXPECT_LE(std::abs((s.chain_a_end[p] - begin) - (end - s.chain_b_begin[p])), 16) << "part " << p;
  }
  ExpectStreamsHoldEveryEntryOnceInTheSweepsOrder(m);
}

TEST(Threads, ATinyMeshKeepsEverythingInPartZero) {
  auto spec = testing::GridScene(0.2, 0.2, 3, 3, testing::ClothMaterial(true));
  spec.solver.threads = 2;
  const Model m = testing::CompileOrDie(spec);
  EXPECT_EQ(m.split.part0_end, m.num_vertices);
  EXPECT_EQ(m.split.part1_begin, m.num_vertices);
  EXPECT_EQ(m.split.triangles_part0_end, m.num_triangles);
}

}  // namespace
}  // namespace fabric::sim
