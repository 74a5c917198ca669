// The SSOR PCG starts from the point of the plane span{S dv_last, S dv_warm - S dv_last} that is
// closest to the solution in the energy norm (pcg_ssor.cc, BestInPlane): never further than the
// warm start itself, which lies in that plane, and closer where the fingertip's contacts change
// the motion. Each step's own system is replayed on copies of the state after it, with the
// start alone (no iteration) and the exact solution (a tolerance of 1e-12).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "fabric/sim/contact.h"
#include "system.h"
#include "test_scenes.h"

namespace fabric::sim {
namespace {

SceneSpec StrokeWithTolerance(double tolerance) {
  auto spec = testing::PinnedDampedCloth(0.1, 12);
  spec.solver.tolerance = tolerance;
  spec.solver.velocity_tolerance = 0.0;
  spec.solver.max_iterations = 5000;
  spec.fingers = {testing::SlowStrokingFinger()};
  return spec;
}

// (x - x*)' A (x - x*): both have the constraints' prescribed part, so the error is in range(S)
double EnergyError(const Model& m, const State& s, const Eigen::VectorXd& x, const Eigen::VectorXd& exact) {
  const Eigen::VectorXd e = x - exact;
  Eigen::VectorXd ae(e.size());
  internal::MultiplySystem(m, s, e, ae);
  return e.dot(ae);
}

TEST(PcgStart, IsNeverFurtherFromTheSolutionThanTheWarmStart) {
  const Model m = testing::CompileOrDie(StrokeWithTolerance(1e-3));
  const Model exact_model = testing::CompileOrDie(StrokeWithTolerance(1e-12));
  State s = MakeState(m);
  Eigen::VectorXd warm, v0;
  int compared = 0, closer = 0, contact_steps = 0;
  for (int k = 0; k < 160; ++k) {
    SetFingersFromPaths(m, s);
    PredictVelocityChange(m, s, warm);
    v0 = s.v;
    ASSERT_EQ(Step(m, s), StepStatus::kOk) << "step " << k;
    if (!s.contact_vertices.empty()) ++contact_steps;
    if (k < 2) continue;  // the warm start needs two steps behind it
    State start = s, exact = s;
    start.start_in_plane = true;  // Step takes the plane only after a hard step (below)
    start.dv = warm;
    start.v = v0;
    internal::SolvePcg(m, start, 0);  // the start alone
    exact.dv = warm;
    exact.v = v0;
    ASSERT_TRUE(internal::SolvePcg(exact_model, exact).converged) << "step " << k;
    // the warm start as the PCG would have taken it: S dv_warm + q
    Eigen::VectorXd w = warm, q(warm.size());
    internal::ApplyFilter(m, s, w);
    internal::PrescribedChange(m, s, q);
    w += q;
    const double e_start = EnergyError(m, s, start.dv, exact.dv), e_warm = EnergyError(m, s, w, exact.dv);
    EXPECT_LE(e_start, e_warm * (1.0 + 1e-9) + 1e-30) << "step " << k;
    ++compared;
    if (e_start < 0.5 * e_warm) ++closer;
  }
  std::printf("%d steps compared (%d in contact), the start at least twice closer in energy in %d\n", compared,
              contact_steps, closer);
  ASSERT_GT(contact_steps, 80) << "the fingertip must be in contact for most steps";
  EXPECT_GT(closer, 0);
}

TEST(PcgStart, ThePlaneIsTakenAfterAHardStepOrAPoorStartOnly) {
  // the plane costs a product with A over all rows: Step takes it after a step that needed
  // clearly more iterations than the running mean, or whose warm start was poor (the motion
  // changed)
  const Model m = testing::CompileOrDie(StrokeWithTolerance(1e-3));
  State s = MakeState(m);
  int taken = 0, skipped = 0;
  double before_taken = 0.0, before_skipped = 0.0;
  for (int k = 0; k < 160; ++k) {
    SetFingersFromPaths(m, s);
    const int before = s.last_solve.iterations;
    const bool poor = s.last_solve.poor_start;
    const double typical = s.typical_iterations;
    ASSERT_EQ(Step(m, s), StepStatus::kOk) << "step " << k;
    if (k < 20) continue;  // the running mean settles first
    if (s.start_in_plane) {
      ++taken;
      before_taken += before;
      EXPECT_TRUE(before > typical || poor) << "step " << k;
    } else {
      ++skipped;
      before_skipped += before;
    }
  }
  std::printf("plane taken in %d of %d steps, after %.1f iterations on average (skipped after %.1f)\n", taken,
              taken + skipped, before_taken / std::max(taken, 1), before_skipped / std::max(skipped, 1));
  ASSERT_GT(taken, 0);
  ASSERT_GT(skipped, 0) << "the extrapolation alone is taken too";
  EXPECT_GT(before_taken / taken, before_skipped / skipped);
}

TEST(PcgStart, APoorGuessIsFlaggedAndTheNextStepStartsFromThePlane) {
  // a warm start whose residual is longer than a tenth of the zero guess's is poor
  // (pcg_start.cc, PoorStart); the step after one starts from the plane, even after an easy step
  const Model m = testing::CompileOrDie(StrokeWithTolerance(1e-3));
  State s = MakeState(m);
  Eigen::VectorXd v0;
  for (int k = 0; k < 60; ++k) {
    SetFingersFromPaths(m, s);
    v0 = s.v;
    ASSERT_EQ(Step(m, s), StepStatus::kOk) << "step " << k;
  }
  ASSERT_GT(s.dv.norm(), 0.0);
  // the last step's system replayed on copies of the state after it (b is made from v0)
  State good = s, poor = s;
  good.v = poor.v = v0;
  good.start_in_plane = poor.start_in_plane = false;
  // the step's own solution as the guess: its residual is the solve's, far below a tenth
  const SolveStats from_good = internal::SolvePcg(m, good, 0);
  EXPECT_FALSE(from_good.poor_start);
  // the solution thirty times over
  poor.dv = 30.0 * s.dv;
  const SolveStats from_poor = internal::SolvePcg(m, poor, 0);
  EXPECT_TRUE(from_poor.poor_start);
  EXPECT_FALSE(from_poor.plane) << "the flag is for the next step";
  // the next step: the plane after a poor start, not after an easy, good one
  for (const bool was_poor : {false, true}) {
    State next = s;
    next.last_solve.iterations = 0;  // an easy step
    next.last_solve.poor_start = was_poor;
    SetFingersFromPaths(m, next);
    ASSERT_EQ(Step(m, next), StepStatus::kOk);
    EXPECT_EQ(next.start_in_plane, was_poor);
  }
}

TEST(PcgStart, WithoutTheWarmStartTheGuessIsTakenAsItIs) {
  // solver.warm_start off: no projection either, the PCG starts from S dv + q for whatever dv
  // the caller left (here half the last change, which the plane would move)
  auto spec = StrokeWithTolerance(1e-3);
  spec.solver.warm_start = false;
  const Model m = testing::CompileOrDie(spec);
  State s = MakeState(m);
  for (int k = 0; k < 60; ++k) {
    SetFingersFromPaths(m, s);
    ASSERT_EQ(Step(m, s), StepStatus::kOk) << "step " << k;
  }
  ASSERT_GT(s.dv_before.norm(), 0.0);
  State start = s;
  start.dv = 0.5 * s.dv;
  internal::SolvePcg(m, start, 0);
  Eigen::VectorXd expected = 0.5 * s.dv, q(s.dv.size());
  internal::ApplyFilter(m, s, expected);
  internal::PrescribedChange(m, s, q);
  expected += q;
  EXPECT_EQ((start.dv - expected).norm(), 0.0);
}

}  // namespace
}  // namespace fabric::sim
