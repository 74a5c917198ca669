// The CHOLMOD reference and the PCG solve the same filtered system.
#include <gtest/gtest.h>

#include "test_scenes.h"

namespace fabric::sim {
namespace {

TEST(Cholmod, AgreesWithATightPcgOnEveryStep) {
  auto make = [](LinearSolverType type) {
    auto spec = testing::GridScene(0.1, 0.1, 10, 10, testing::ClothMaterial(true));
    PinGridEdges(spec, {GridEdge::kYPlus});
    spec.material.damping = {0.002, 0.001};
    spec.solver.linear_solver = type;
    spec.solver.tolerance = 1e-12;
    spec.solver.velocity_tolerance = 0.0;
    spec.solver.max_iterations = 5000;
    return testing::CompileOrDie(spec);
  };
  const Model pcg = make(LinearSolverType::kPcg), chol = make(LinearSolverType::kCholmod);
  State a = MakeState(pcg), b = MakeState(chol);
  for (int k = 0; k < 50; ++k) {
    ASSERT_EQ(Step(pcg, a), StepStatus::kOk);
    ASSERT_EQ(Step(chol, b), StepStatus::kOk);
  }
  EXPECT_LT((a.x - b.x).norm(), 1e-9 * b.x.norm());
  EXPECT_LT((a.v - b.v).norm(), 1e-6 * b.v.norm());
  EXPECT_LT((a.reaction - b.reaction).norm(), 1e-6 * b.reaction.norm());
}

TEST(Cholmod, ReportsALooseTolerancesErrorAgainstTheReference) {
  // the error of a loose PCG is measurable against the reference and shrinks with tolerance
  double errors[2];
  int index = 0;
  for (double tol : {1e-2, 1e-6}) {
    auto spec = testing::GridScene(0.1, 0.1, 10, 10, testing::ClothMaterial(true));
    PinGridEdges(spec, {GridEdge::kYPlus});
    spec.solver.tolerance = tol;
    const Model m = testing::CompileOrDie(spec);
    spec.solver.linear_solver = LinearSolverType::kCholmod;
    const Model r = testing::CompileOrDie(spec);
    State a = MakeState(m), b = MakeState(r);
    for (int k = 0; k < 30; ++k) {
      Step(m, a);
      Step(r, b);
    }
    errors[index++] = (a.x - b.x).norm();
  }
  EXPECT_LT(errors[1], errors[0]);
}

}  // namespace
}  // namespace fabric::sim
