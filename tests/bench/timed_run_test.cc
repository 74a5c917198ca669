// The step timer's per-step record of the fingertip's contact events (fabric-bench scaling
// --per-step): what it counts as caught and released must add up to the contact set it saw.
#include "timed_run.h"

#include <gtest/gtest.h>

#include "fabric/sim/state.h"
#include "scenes.h"

namespace fabric::bench {
namespace {

TEST(TimeSteps, CaughtMinusReleasedIsTheChangeOfTheContactSet) {
  ClothOptions o;
  o.n = 16;
  auto model = sim::Compile(PaperCloth(o));
  ASSERT_TRUE(model.ok()) << model.error();
  sim::State state = sim::MakeState(*model);
  // from before the fingertip reaches the cloth through its stroke (it presses from 0 to 0.5 s)
  const StepTimes t = TimeSteps(*model, state, 100, 1200, nullptr);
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

}  // namespace
}  // namespace fabric::bench
