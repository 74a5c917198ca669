#include "fabric/sim/step.h"

#include <chrono>
#include <random>

#include <gtest/gtest.h>

#include "fabric/sim/energy.h"
#include "test_scenes.h"

namespace fabric::sim {
namespace {

TEST(Step, PinnedVerticesStayWhereTheyArePinned) {
  auto spec = testing::GridScene(0.1, 0.1, 8, 8, testing::ClothMaterial());
  PinGridEdges(spec, {GridEdge::kYPlus});
  const Model m = testing::CompileOrDie(spec);
  State s = MakeState(m);
  for (int k = 0; k < 200; ++k) ASSERT_NE(Step(m, s), StepStatus::kNonFinite);
  for (int i : m.pinned) EXPECT_EQ(s.x.segment<3>(3 * i), m.rest_positions[i]);
  // the free edge has fallen
  EXPECT_LT(s.x[3 * 0 + 2], -0.01);
}

TEST(Step, TimesItsPhasesOnlyWhenAskedAndWithinTheStep) {
  auto spec = testing::GridScene(0.1, 0.1, 12, 12, testing::ClothMaterial());
  PinGridEdges(spec, {GridEdge::kYPlus});
  const Model m = testing::CompileOrDie(spec);
  State quiet = MakeState(m), timed = MakeState(m);
  timed.time_phases = true;
  for (int k = 0; k < 50; ++k) {
    ASSERT_EQ(Step(m, quiet), StepStatus::kOk);
    const auto before = std::chrono::steady_clock::now();
    ASSERT_EQ(Step(m, timed), StepStatus::kOk);
    const double outside = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - before).count();
    const StepPhases& p = timed.phases;
    EXPECT_GT(p.update_us, 0.0) << "step " << k;
    EXPECT_GT(p.pcg_us, 0.0) << "step " << k;
    EXPECT_GE(p.rest_us, 0.0) << "step " << k;
    // the phases lie within the step as the caller's clock saw it
    EXPECT_LE(p.update_us + p.pcg_us + p.rest_us, outside) << "step " << k;
  }
  EXPECT_EQ(quiet.phases.update_us + quiet.phases.pcg_us + quiet.phases.rest_us, 0.0);
  // reading the clock changes nothing of the step
  EXPECT_EQ(quiet.x, timed.x);
}

TEST(Step, SameSceneTwiceGivesBitIdenticalResults) {
  auto spec = testing::GridScene(0.1, 0.1, 10, 10, testing::ClothMaterial());
  PinGridEdges(spec, {GridEdge::kXMinus});
  spec.material.damping = {0.001, 0.001};
  const Model m = testing::CompileOrDie(spec);
  State a = MakeState(m), b = MakeState(m);
  for (int k = 0; k < 100; ++k) {
    Step(m, a);
    Step(m, b);
  }
  EXPECT_EQ(0, std::memcmp(a.x.data(), b.x.data(), sizeof(double) * a.x.size()));
  EXPECT_EQ(0, std::memcmp(a.v.data(), b.v.data(), sizeof(double) * a.v.size()));
}

TEST(Step, RejectsANonFiniteStateAndLeavesItUnchanged) {
  auto spec = testing::GridScene(0.1, 0.1, 6, 6, testing::ClothMaterial());
  const Model m = testing::CompileOrDie(spec);
  State s = MakeState(m);
  s.v[4] = std::numeric_limits<double>::quiet_NaN();
  const Eigen::VectorXd x_before = s.x;
  EXPECT_EQ(Step(m, s), StepStatus::kNonFinite);
  EXPECT_EQ(s.rejected_steps, 1);
  EXPECT_TRUE(s.x == x_before);
  EXPECT_TRUE(s.dv.allFinite());
}

TEST(Step, RejectsADivergedSolveAndLeavesTheStateUnchanged) {
  auto spec = testing::GridScene(0.1, 0.1, 6, 6, testing::ClothMaterial());
  const Model m = testing::CompileOrDie(spec);
  State s = MakeState(m);
  s.v[7] = 5e6;  // finite but absurd: the next velocity change is beyond any cloth
  s.x[3 * 10] += 0.05;
  const Eigen::VectorXd x_before = s.x, v_before = s.v;
  EXPECT_EQ(Step(m, s), StepStatus::kDiverged);
  EXPECT_TRUE(s.x == x_before && s.v == v_before);
  EXPECT_TRUE(Rejected(s.last_status));
}

TEST(Step, FlagsASolveThatHitsTheIterationCap) {
  auto spec = testing::GridScene(0.2, 0.2, 16, 16, testing::ClothMaterial());
  PinGridEdges(spec, {GridEdge::kYPlus});
  spec.solver.max_iterations = 2;
  spec.solver.tolerance = 1e-12;  // out of reach in two iterations, whatever the preconditioner
  spec.solver.velocity_tolerance = 0.0;
  const Model m = testing::CompileOrDie(spec);
  State s = MakeState(m);
  Step(m, s);
  Step(m, s);
  EXPECT_EQ(s.last_status, StepStatus::kNotConverged);
  EXPECT_EQ(s.last_solve.iterations, 2);
  EXPECT_FALSE(s.last_solve.converged);
  EXPECT_TRUE(s.x.allFinite());
}

TEST(Step, WarmStartNeedsFewerIterationsThanAColdStart) {
  long iterations[2] = {0, 0};
  for (bool warm : {false, true}) {
    auto spec = testing::GridScene(0.2, 0.2, 16, 16, testing::ClothMaterial());
    PinGridEdges(spec, {GridEdge::kYPlus});
    spec.solver.warm_start = warm;
    const Model m = testing::CompileOrDie(spec);
    State s = MakeState(m);
    for (int k = 0; k < 300; ++k) {
      Step(m, s);
      iterations[warm] += s.last_solve.iterations;
    }
  }
  EXPECT_LT(iterations[1], iterations[0]);
}

}  // namespace
}  // namespace fabric::sim
