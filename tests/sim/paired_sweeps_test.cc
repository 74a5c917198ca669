// The paired single-precision SSOR sweeps (PairedSweeps in fabric/sim/model.h): built where
// they apply and only there, and solving the step as the double sweeps of the same order do.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "fabric/sim/contact.h"
#include "test_scenes.h"

namespace fabric::sim {
namespace {

// The paper's figure-8 set-up at n², the fingertip pressing and stroking, at the real-time
// tolerance of examples/figure8-press.json
SceneSpec FigureEight(int n) {
  SceneSpec spec = testing::PinnedDampedCloth(0.2, n);
  spec.solver.tolerance = 1e-3;
  FingerSpec f = testing::SlowStrokingFinger();
  f.path = {{0.0, {0.06, 0.06, 0.0085}}, {0.3, {0.06, 0.06, -0.01}}, {0.6, {0.14, 0.06, -0.01}}};
  spec.fingers = {f};
  return spec;
}

TEST(PairedSweeps, PairTheRowsOfAGridNumberedRowByRow) {
  const Model m = testing::CompileOrDie(FigureEight(32));
  ASSERT_TRUE(m.paired.enabled);
  const ThreadSplit& s = m.split;
  const int nv = m.num_vertices;
  // each part cut by its band, part 1's the half turn of part 0's, swept the other way
  EXPECT_LT(s.chain_a_end[0], s.chain_b_begin[0]);
  EXPECT_EQ(s.chain_a_end[1], nv - s.chain_b_begin[0]);
  EXPECT_EQ(s.chain_b_begin[1], nv - s.chain_a_end[0]);
  EXPECT_EQ(s.band_step[1], -1);
  // every vertex once: a pair row's first vertex (below nv / 2), its partner, or the separator's
  std::vector<int> seen(nv, 0);
  for (const PairedSweeps::Chain& c : m.paired.pair_chains) {
    for (int k = 0; k < c.n; ++k) {
      const int lo = c.first + c.step * k;
      EXPECT_LT(2 * lo, nv);
      ++seen[lo];
      ++seen[nv - 1 - lo];
    }
  }
  for (int k = 0; k < m.paired.separator.n; ++k) ++seen[m.paired.separator.first + k];
  EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int n) { return n == 1; }));
  EXPECT_EQ(m.paired.float_dest_start.size(), s.forward.block_col.size() + 1);
  // above 64² the parts stay whole (one chain of pairs and the separator)
  const Model big = testing::CompileOrDie(FigureEight(66));
  ASSERT_TRUE(big.paired.enabled);
  EXPECT_EQ(big.split.chain_a_end[0], big.split.part0_end);
  EXPECT_EQ(big.paired.pair_chains[0].n, big.split.part0_end);
  EXPECT_EQ(big.paired.pair_chains[1].n + big.paired.pair_chains[2].n, 0);
}

TEST(PairedSweeps, ApplyOnlyWhereTheyAreAsAccurateAndTheMeshPairsUp) {
  auto expect_double = [](SceneSpec spec, const char* why) {
    const Model m = testing::CompileOrDie(spec);
    EXPECT_FALSE(m.paired.enabled) << why;
    // and one thread keeps its uncut order
    if (spec.solver.threads == 1) {
      EXPECT_EQ(m.split.chain_a_end[0], m.split.part0_end) << why;
      EXPECT_EQ(m.split.band_step[1], 1) << why;
    }
  };
  SceneSpec tight = FigureEight(32);
  tight.solver.tolerance = 0.5 * kSinglePrecisionTolerance;
  expect_double(tight, "a tolerance tighter than a float's recurrences keep");
  SceneSpec two = FigureEight(32);
  two.solver.threads = 2;
  expect_double(two, "two threads");
  SceneSpec off = FigureEight(32);
  off.solver.single_precision_sweeps = false;
  expect_double(off, "switched off");
  SceneSpec jacobi = FigureEight(32);
  jacobi.solver.preconditioner = PreconditionerType::kBlockJacobi;
  expect_double(jacobi, "block Jacobi");
  expect_double(FigureEight(31), "an odd vertex count (31²)");
  // the same grid numbered at random: no vertex's partner mirrors it
  SceneSpec shuffled = FigureEight(32);
  const int nv = static_cast<int>(shuffled.mesh.positions.size());
  std::vector<int> to(nv);
  std::iota(to.begin(), to.end(), 0);
  std::shuffle(to.begin(), to.end(), std::mt19937(7));
  std::vector<Eigen::Vector3d> positions(nv);
  for (int i = 0; i < nv; ++i) positions[to[i]] = shuffled.mesh.positions[i];
  shuffled.mesh.positions = positions;
  for (auto& t : shuffled.mesh.triangles) {
    for (int& v : t) v = to[v];
  }
  for (int& v : shuffled.pinned) v = to[v];
  std::sort(shuffled.pinned.begin(), shuffled.pinned.end());
  shuffled.mesh.grid_nx = shuffled.mesh.grid_ny = 0;
  expect_double(shuffled, "a mesh numbered at random");
}

// The same step from the same state with the paired sweeps and with the double sweeps of the
// same order (the model's copy with them off): the same iterations and the same velocities to a
// float's rounding, far inside the PCG's tolerance; and both as close to a tight solve.
TEST(PairedSweeps, SolveTheStepAsTheDoubleSweepsOfTheSameOrderDo) {
  const Model paired = testing::CompileOrDie(FigureEight(32));
  ASSERT_TRUE(paired.paired.enabled);
  Model plain = paired;
  plain.paired.enabled = false;
  SceneSpec tight_spec = FigureEight(32);
  tight_spec.solver.tolerance = 1e-10;
  tight_spec.solver.velocity_tolerance = 1e-12;
  tight_spec.solver.max_iterations = 2000;
  const Model tight = testing::CompileOrDie(tight_spec);

  State s = MakeState(paired);  // (it has the paired operands too; the double sweeps ignore them)
  int compared = 0, in_contact = 0;
  double worst_difference = 0.0, worst_paired = 0.0, worst_plain = 0.0;
  for (int k = 0; k < 500; ++k) {
    SetFingersFromPaths(plain, s);
    if (k % 25 == 24) {  // every 25th step from the same state three ways
      State a = s, b = s, c = s;
      ASSERT_FALSE(Rejected(Step(paired, a)));
      ASSERT_FALSE(Rejected(Step(plain, b)));
      ASSERT_FALSE(Rejected(Step(tight, c)));
      EXPECT_LE(std::abs(a.last_solve.iterations - b.last_solve.iterations), 1) << "step " << k;
      const double scale = (c.v - s.v).cwiseAbs().maxCoeff();  // the step's change of velocity
      worst_difference = std::max(worst_difference, (a.v - b.v).cwiseAbs().maxCoeff() / scale);
      worst_paired = std::max(worst_paired, (a.v - c.v).cwiseAbs().maxCoeff() / scale);
      worst_plain = std::max(worst_plain, (b.v - c.v).cwiseAbs().maxCoeff() / scale);
      ++compared;
      in_contact += s.contact_vertices.empty() ? 0 : 1;
    }
    ASSERT_FALSE(Rejected(Step(plain, s)));
  }
  std::printf("paired against double sweeps: %.3g of the step's velocity change; against a tight solve %.3g "
              "(double %.3g)\n",
              worst_difference, worst_paired, worst_plain);
  EXPECT_EQ(compared, 20);
  EXPECT_GT(in_contact, 10);
  EXPECT_LT(worst_difference, 1e-4);
  EXPECT_LT(worst_paired, worst_plain + 1e-4);
}

// One thread (the paired single-precision sweeps, each part cut) and two (double sweeps, the
// parts whole) are two SSORs, so after 300 steps of the press and stroke they agree to the PCG
// tolerance's effect (1e-3 of the fingertip's 1 cm press; measured 1.65e-5 m), all of it the
// sweep order's: the same order in double sweeps (the model's copy with them off) agrees with
// the paired run to a float's rounding (measured 5e-9 m).
TEST(PairedSweeps, OneThreadAgreesWithTwoToThePcgTolerance) {
  auto run = [](int threads, bool paired_off = false) {
    SceneSpec spec = FigureEight(32);
    spec.solver.threads = threads;
    Model m = testing::CompileOrDie(spec);
    EXPECT_EQ(m.paired.enabled, threads == 1);
    if (paired_off) m.paired.enabled = false;
    State s = MakeState(m);
    for (int k = 0; k < 300; ++k) {
      SetFingersFromPaths(m, s);
      EXPECT_FALSE(Rejected(Step(m, s)));
    }
    return s;
  };
  const State one = run(1), one_double = run(1, true), two = run(2);
  const double order = (one_double.x - two.x).cwiseAbs().maxCoeff();
  const double precision = (one.x - one_double.x).cwiseAbs().maxCoeff();
  std::printf("after 300 steps: one thread (paired) against two %.3g m; paired against the same order in "
              "double sweeps %.3g m\n",
              (one.x - two.x).cwiseAbs().maxCoeff(), precision);
  EXPECT_LT((one.x - two.x).cwiseAbs().maxCoeff(), 5e-5);  // m: 5 x 1e-3 of 1 cm
  EXPECT_LT(precision, 1e-7);                              // m
  EXPECT_GT(order, 10 * precision);  // the difference is the order's, not the precision's
  EXPECT_EQ(one.contact_vertices.size(), two.contact_vertices.size());
}

}  // namespace
}  // namespace fabric::sim
