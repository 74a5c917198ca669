// The step timer's per-step record of the fingertip's contact events (fabric-bench scaling
// --per-step): what it counts as caught and released must add up to the contact set it saw,
// and the solver's own record (solves, start residual) must be that of a converging PCG.
#include "timed_run.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "fabric/sim/state.h"
#include "scenes.h"

namespace fabric::bench {
namespace {

// The paper's cloth at 16², timed from before the fingertip reaches it through its stroke (it
// presses from 0 to 0.5 s): 100 untimed steps, then 1200
StepTimes TimeStroke() {
  ClothOptions o;
  o.n = 16;
  auto model = sim::Compile(PaperCloth(o));
  EXPECT_TRUE(model.ok()) << model.error();
  if (!model.ok()) return {};
  sim::State state = sim::MakeState(*model);
  return TimeSteps(*model, state, 100, 1200, nullptr);
}

TEST(TimeSteps, CaughtMinusReleasedIsTheChangeOfTheContactSet) {
  const StepTimes t = TimeStroke();
  ASSERT_EQ(t.caught.size(), 1200u);
  ASSERT_EQ(t.released.size(), 1200u);
  double caught = 0, released = 0;
  for (size_t k = 1; k < t.caught.size(); ++k) {
    caught += t.caught[k], released += t.released[k];
    // each step's change of the contact set is what came in less what left
    EXPECT_DOUBLE_EQ(t.contacts[k] - t.contacts[k - 1], t.caught[k] - t.released[k]) << "step " << k;
  }
  EXPECT_GT(caught, 0.0) << "the stroking fingertip catches vertices";
  EXPECT_GT(released, 0.0) << "and lets go of them behind it";
}

TEST(TimeSteps, EachStepSolvesAtLeastOnceFromAStartNoWorseThanTheZeroGuessAfterAQuietStep) {
  const StepTimes t = TimeStroke();
  ASSERT_EQ(t.solves.size(), 1200u);
  ASSERT_EQ(t.start_ratio.size(), 1200u);
  ASSERT_EQ(t.plane.size(), 1200u);
  double planes = 0.0;
  double quiet_ratio = 0.0;
  int quiet = 0;
  for (size_t k = 0; k < t.solves.size(); ++k) {
    EXPECT_GE(t.solves[k], 1.0) << "step " << k;
    EXPECT_GE(t.start_ratio[k], 0.0) << "step " << k;
    planes += t.plane[k];
    if (k > 0 && t.caught[k] + t.released[k] + t.caught[k - 1] + t.released[k - 1] == 0.0) {
      quiet_ratio += t.start_ratio[k];
      ++quiet;
    }
  }
  ASSERT_GT(quiet, 100);
  // away from the contact events the extrapolation is far better than no guess at all
  EXPECT_LT(quiet_ratio / quiet, 0.2);
  EXPECT_GT(planes, 0.0);
  EXPECT_LT(planes, 600.0) << "the plane is for the steps after a hard step or a poor start";
}

// The tolerance's reference is the residual of the zero guess, S (b - A q): a caught vertex's
// prescribed velocity, felt by its neighbours, makes it larger than in the quiet steps
TEST(TimeSteps, ACatchRaisesTheZeroGuessResidualTheToleranceIsRelativeTo) {
  const StepTimes t = TimeStroke();
  ASSERT_EQ(t.zero_guess_residual.size(), 1200u);
  std::vector<double> quiet;
  double catches = 0.0;
  int caught_steps = 0;
  for (size_t k = 0; k < t.zero_guess_residual.size(); ++k) {
    EXPECT_GT(t.zero_guess_residual[k], 0.0) << "step " << k;
    if (t.caught[k] > 0.0 && t.released[k] == 0.0) {
      catches += t.zero_guess_residual[k];
      ++caught_steps;
    } else if (t.caught[k] + t.released[k] == 0.0) {
      quiet.push_back(t.zero_guess_residual[k]);
    }
  }
  ASSERT_GT(caught_steps, 0);
  ASSERT_GT(quiet.size(), 100u);
  std::nth_element(quiet.begin(), quiet.begin() + quiet.size() / 2, quiet.end());
  EXPECT_GT(catches / caught_steps, 2.0 * quiet[quiet.size() / 2]);
}

// Steps as the line fit reads them: each one's iterations, solves and time
struct Steps {
  std::vector<double> iterations, solves, us;
  // n steps of k PCG iterations in `solves` solves that took `time` µs
  void Add(int k, double time, int n, int solve_count = 1) {
    for (int j = 0; j < n; ++j) {
      iterations.push_back(k);
      solves.push_back(solve_count);
      us.push_back(time);
    }
  }
  IterationLine Fit() const { return FitIterationLine(iterations, solves, us); }
};

// single-solve steps on the line fixed + k * per_iteration µs at k = 5..20, per_count at each
Steps OnALine(double fixed, double per_iteration, int per_count) {
  Steps s;
  for (int k = 5; k <= 20; ++k) s.Add(k, fixed + k * per_iteration, per_count);
  return s;
}

TEST(FitIterationLine, RecoversTheLineThroughTheStepsThatSolvedOnce) {
  Steps s = OnALine(180.0, 60.0, 5);
  // a step the machine delayed tenfold at each count, and steps that solved twice (their time
  // holds two builds and two starts) far off the line: neither may move it
  for (int k = 5; k <= 20; ++k) {
    s.Add(k, 10 * (180.0 + k * 60.0), 1);
    s.Add(k, 5000.0, 1, 2);
  }
  const IterationLine line = s.Fit();
  ASSERT_TRUE(line.valid);
  EXPECT_NEAR(line.fixed_us, 180.0, 1e-9);
  EXPECT_NEAR(line.iteration_us, 60.0, 1e-9);
  EXPECT_EQ(line.steps, 16 * 6) << "every single-solve step, the delayed ones included";
  ASSERT_EQ(line.counts.size(), 16u);
  EXPECT_EQ(line.counts.front(), 5.0);
  EXPECT_EQ(line.medians.front(), 180.0 + 5 * 60.0);
}

TEST(FitIterationLine, WeightsEachCountByItsSteps) {
  // 30 steps of 6 iterations, 3 of 20 on a line with them, 3 of 12 well above that line: the
  // fit keeps closer to the crowded count than to the sparse one off the line
  Steps s;
  s.Add(6, 500.0, 30);
  s.Add(20, 1200.0, 3);
  s.Add(12, 1100.0, 3);
  const IterationLine line = s.Fit();
  ASSERT_TRUE(line.valid);
  EXPECT_LT(std::abs(line.fixed_us + 6 * line.iteration_us - 500.0),
            std::abs(line.fixed_us + 12 * line.iteration_us - 1100.0));
}

TEST(FitIterationLine, NeedsTwoIterationCountsOfThreeStepsEach) {
  Steps s;
  s.Add(8, 400.0, 50);
  s.Add(16, 900.0, 2);  // too few steps to give this count's median
  EXPECT_FALSE(s.Fit().valid);
  EXPECT_FALSE(Steps{}.Fit().valid);
  s.Add(16, 900.0, 1);
  const IterationLine line = s.Fit();
  ASSERT_TRUE(line.valid);
  EXPECT_NEAR(line.iteration_us, 500.0 / 8, 1e-9);
}

// the real step: the 16² stroke's steps run different counts, and each one more costs time
TEST(FitIterationLine, FitsTheTimedStroke) {
  const StepTimes t = TimeStroke();
  const IterationLine line = FitIterationLine(t.iterations, t.solves, t.step_us);
  ASSERT_TRUE(line.valid) << "the stroke's steps ran too few distinct iteration counts";
  EXPECT_GE(line.counts.size(), 3u);
  EXPECT_GT(line.steps, 600);
}

}  // namespace
}  // namespace fabric::bench
