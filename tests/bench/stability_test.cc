#include "stability.h"

#include <functional>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "fabric/sim/state.h"
#include "scenes.h"

namespace fabric::bench {
namespace {

sim::Model SmallCloth(bool finger) {
  ClothOptions o;
  o.n = 9;
  o.finger = finger;
  auto model = Build(PaperCloth(o));
  EXPECT_TRUE(model.ok()) << model.error();
  return std::move(model.value());
}

TEST(Stability, OrdinaryClothIsStable) {
  const sim::Model m = SmallCloth(true);
  sim::State s = sim::MakeState(m);
  const CellResult r = RunCell(m, s, 100, CellLimits{});
  EXPECT_EQ(r.verdict, Verdict::kStable) << ToString(r.verdict) << " growth " << r.max_energy_growth;
  EXPECT_TRUE(r.finite);
  EXPECT_EQ(r.rejected, 0);
  EXPECT_LE(r.max_energy_growth, CellLimits{}.energy_growth);
  EXPECT_GT(r.max_speed, 0.0);  // the cloth did fall
}

TEST(Stability, InjectedNanVelocityIsFlaggedAndNeverStable) {
  const sim::Model m = SmallCloth(false);
  sim::State s = sim::MakeState(m);
  const CellResult r = RunCell(m, s, 50, CellLimits{}, [](long k, sim::State& st) {
    if (k == 10) st.v[7] = std::numeric_limits<double>::quiet_NaN();
  });
  EXPECT_FALSE(r.stable());
  EXPECT_FALSE(r.finite);
  EXPECT_GT(r.nonfinite, 0) << "the step must report kNonFinite for a NaN velocity";
  EXPECT_GT(r.rejected, 0);
  EXPECT_EQ(r.verdict, Verdict::kNonFiniteFlagged) << ToString(r.verdict);
}

TEST(Stability, NonFiniteNumbersAreNeverReportedStable) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const sim::Model m = SmallCloth(true);
  // break positions and velocities (of the free centre vertex 40 and a pinned one, 0) at the
  // start and in the middle of a run (finger forces are recomputed by every step, so a value
  // injected before a step says nothing)
  const std::vector<std::function<void(sim::State&)>> breakers = {
      [&](sim::State& st) { st.x[3 * 40 + 2] = nan; }, [&](sim::State& st) { st.x[3 * 40] = inf; },
      [&](sim::State& st) { st.v[3 * 40 + 1] = -inf; }, [&](sim::State& st) { st.x[0] = nan; },
  };
  for (size_t b = 0; b < breakers.size(); ++b) {
    for (long at : {0L, 20L}) {
      sim::State s = sim::MakeState(m);
      const CellResult r = RunCell(m, s, 40, CellLimits{}, [&](long k, sim::State& st) {
        if (k >= at) breakers[b](st);  // keep it broken: the harness must not miss the last step
      });
      EXPECT_FALSE(r.stable()) << "breaker " << b << " at " << at << ": " << ToString(r.verdict);
      EXPECT_FALSE(r.finite) << "breaker " << b << " at " << at;
    }
  }
}

TEST(Stability, EnergyPumpedInWithoutTheSolverKnowingIsUnstableNotFlagged) {
  const sim::Model m = SmallCloth(false);
  sim::State s = sim::MakeState(m);
  // double every velocity each step: finite, but energy grows without bound
  const CellResult r = RunCell(m, s, 60, CellLimits{}, [](long k, sim::State& st) {
    if (k > 5) st.v *= 2.0;
  });
  EXPECT_EQ(r.verdict, Verdict::kUnstableUnflagged) << ToString(r.verdict);
  EXPECT_GT(r.max_energy_growth, CellLimits{}.energy_growth);
}

}  // namespace
}  // namespace fabric::bench
