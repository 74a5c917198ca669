// The two-thread step computes the same step as the single-thread one. Both sweep the SSOR in
// the same order (Model::split: one thread interleaves the two parts that two threads run at
// once), so with either preconditioner the two differ only in the order of the dot products'
// partial sums: a few ulps per iteration, which can end a solve one iteration sooner or later.
// The split itself is checked: its parts share no block of A and its triangle groups write
// disjoint rows.
#include <gtest/gtest.h>

#include "fabric/sim/contact.h"
#include "test_scenes.h"

namespace fabric::sim {
namespace {

State PressAndRun(int threads, int steps, PreconditionerType preconditioner) {
  auto spec = testing::PinnedDampedCloth(0.2, 24);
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
void ExpectSameRun(PreconditionerType preconditioner, double position_tolerance) {
  const State one = PressAndRun(1, 150, preconditioner), two = PressAndRun(2, 150, preconditioner);
  const double scale = one.x.cwiseAbs().maxCoeff();
  const double dx = (one.x - two.x).cwiseAbs().maxCoeff();
  const double dv = (one.v - two.v).cwiseAbs().maxCoeff();
  std::printf("%s, threads 1 vs 2 after 150 steps: max |dx| %.3g m, max |dv| %.3g m/s\n", ToString(preconditioner),
              dx, dv);
  EXPECT_LT(dx, position_tolerance * scale);
  EXPECT_LT(dv, 1e-7);
  EXPECT_EQ(one.fingers[0].contacts.size(), two.fingers[0].contacts.size());
}

// stated tolerances: 1e-7 m/s in velocity and 1e-9 of the cloth size in position (round-off;
// measured with -march=native: block Jacobi 2.3e-11 m, SSOR 1.3e-15 m; the block-Jacobi figure
// moves with any change of round-off in the step: it was 1.2e-12 m at 1513df0)
TEST(Threads, TwoThreadsGiveTheSingleThreadStepWithBlockJacobi) {
  ExpectSameRun(PreconditionerType::kBlockJacobi, 1e-9);
}

TEST(Threads, TwoThreadsGiveTheSingleThreadStepWithSsor) { ExpectSameRun(PreconditionerType::kSsor, 1e-9); }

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

TEST(Threads, OneThreadSweepsInTheTwoThreadOrder) {
  auto spec = testing::GridScene(0.2, 0.2, 16, 16, testing::ClothMaterial(true));
  const Model one = testing::CompileOrDie(spec);
  spec.solver.threads = 2;
  const Model two = testing::CompileOrDie(spec);
  EXPECT_LT(one.split.part0_end, one.num_vertices);  // split, though one thread runs it
  EXPECT_EQ(one.split.part0_end, two.split.part0_end);
  EXPECT_EQ(one.split.part1_begin, two.split.part1_begin);
  EXPECT_TRUE(one.split.earlier == two.split.earlier);
  EXPECT_TRUE(one.split.later == two.split.later);
  EXPECT_EQ(one.split.triangles, two.split.triangles);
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
