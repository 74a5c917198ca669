// The SSOR preconditioner (Eisenstat's trick on the filtered system) and block Jacobi solve the
// same filtered system: both agree with the CHOLMOD reference step by step, through pins,
// one-axis contact filters and stuck (fixed) contact vertices, and SSOR does it in fewer
// iterations.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fabric/sim/contact.h"
#include "test_scenes.h"

namespace fabric::sim {
namespace {

// a pinned cloth with a fingertip pressing into it while it strokes (SlowStrokingFinger)
SceneSpec PressAndStroke(LinearSolverType solver, PreconditionerType pc, double omega) {
  auto spec = testing::PinnedDampedCloth(0.1, 12);
  spec.solver.linear_solver = solver;
  spec.solver.preconditioner = pc;
  spec.solver.ssor_omega = omega;
  spec.solver.tolerance = 1e-12;
  spec.solver.velocity_tolerance = 0.0;
  spec.solver.max_iterations = 5000;
  spec.fingers = {testing::SlowStrokingFinger()};
  return spec;
}

struct Outcome {
  State state;
  long iterations = 0;
  long contact_steps = 0;
};

Outcome RunSteps(const SceneSpec& spec, int steps) {
  const Model m = testing::CompileOrDie(spec);
  Outcome run{MakeState(m)};
  for (int k = 0; k < steps; ++k) {
    SetFingersFromPaths(m, run.state);
    EXPECT_EQ(Step(m, run.state), StepStatus::kOk) << "step " << k;
    run.iterations += run.state.last_solve.iterations;
    if (!run.state.contact_vertices.empty()) ++run.contact_steps;
  }
  return run;
}

class Preconditioner : public ::testing::TestWithParam<double> {};

TEST_P(Preconditioner, SsorAndBlockJacobiAgreeWithCholmodThroughContact) {
  const double omega = GetParam();
  constexpr int kSteps = 160;
  const Outcome ref = RunSteps(PressAndStroke(LinearSolverType::kCholmod, PreconditionerType::kSsor, omega), kSteps);
  const Outcome ssor = RunSteps(PressAndStroke(LinearSolverType::kPcg, PreconditionerType::kSsor, omega), kSteps);
  const Outcome jacobi = RunSteps(PressAndStroke(LinearSolverType::kPcg, PreconditionerType::kBlockJacobi, omega), kSteps);
  ASSERT_GT(ref.contact_steps, kSteps / 2) << "the fingertip must be in contact for most steps";
  std::printf("%ld of %d steps in contact\n", ref.contact_steps, kSteps);
  for (const Outcome* run : {&ssor, &jacobi}) {
    EXPECT_LT((run->state.x - ref.state.x).norm(), 1e-9 * ref.state.x.norm());
    EXPECT_LT((run->state.v - ref.state.v).norm(), 1e-6 * ref.state.v.norm());
    EXPECT_LT((run->state.reaction - ref.state.reaction).norm(), 1e-6 * ref.state.reaction.norm());
  }
  std::printf("omega %.2f: PCG iterations over %d steps: ssor %ld, block jacobi %ld\n", omega, kSteps,
              ssor.iterations, jacobi.iterations);
  EXPECT_LT(ssor.iterations, jacobi.iterations);
}

INSTANTIATE_TEST_SUITE_P(Omegas, Preconditioner, ::testing::Values(0.7, 1.0, 1.5));

TEST(PreconditionerOptions, RelaxationOutsideTheOpenIntervalIsRefused) {
  SolverOptions o;
  std::string error;
  for (double omega : {2.0, -1.0, -1e-300, 1.0 / 0.0, 0.0 / 0.0}) {
    o.ssor_omega = omega;
    EXPECT_FALSE(o.IsValid(&error)) << omega;
    EXPECT_NE(error.find("ssor_omega"), std::string::npos);
  }
  for (double omega : {0.0, 1e-3, 1.5, 1.999}) {  // 0: by the mesh's size
    o.ssor_omega = omega;
    EXPECT_TRUE(o.IsValid(&error)) << omega;
  }
}

TEST(PreconditionerOptions, DefaultRelaxationFollowsTheMeasuredOptimumWithTheMeshSize) {
  // the measured points (scene.h), the interpolation between them, the ends kept outside
  EXPECT_DOUBLE_EQ(DefaultSsorOmega(16 * 16), 1.2);
  EXPECT_DOUBLE_EQ(DefaultSsorOmega(32 * 32), 1.3);
  EXPECT_DOUBLE_EQ(DefaultSsorOmega(64 * 64), 1.6);
  EXPECT_DOUBLE_EQ(DefaultSsorOmega(128 * 128), 1.8);
  EXPECT_NEAR(DefaultSsorOmega(45 * 45), 1.3 + 0.3 * std::log2(45.0 / 32.0), 1e-12);
  EXPECT_DOUBLE_EQ(DefaultSsorOmega(3 * 3), 1.2);
  EXPECT_DOUBLE_EQ(DefaultSsorOmega(0), 1.2);
  EXPECT_DOUBLE_EQ(DefaultSsorOmega(1000 * 1000), 1.8);
  double last = 0.0;
  for (int side = 2; side <= 300; ++side) {
    const double omega = DefaultSsorOmega(side * side);
    EXPECT_GE(omega, last) << side;
    EXPECT_TRUE(omega > 0.0 && omega < 2.0) << side;
    last = omega;
  }
}

TEST(PreconditionerOptions, CompileResolvesTheDefaultRelaxationAndKeepsAGivenOne) {
  auto spec = testing::PinnedDampedCloth(0.1, 12);
  spec.solver.ssor_omega = 0.0;
  auto by_size = Compile(spec);
  ASSERT_TRUE(by_size.ok()) << by_size.error();
  EXPECT_DOUBLE_EQ(by_size.value().solver.ssor_omega, DefaultSsorOmega(by_size.value().num_vertices));
  spec.solver.ssor_omega = 1.05;
  auto given = Compile(spec);
  ASSERT_TRUE(given.ok()) << given.error();
  EXPECT_DOUBLE_EQ(given.value().solver.ssor_omega, 1.05);
}

}  // namespace
}  // namespace fabric::sim
