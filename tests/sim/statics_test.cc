// Static scenes: the forces the pins exert on the cloth balance its weight.
#include <cstdio>

#include <gtest/gtest.h>

#include "test_scenes.h"

namespace fabric::sim {
namespace {

class PinBalance : public ::testing::TestWithParam<bool> {};

TEST_P(PinBalance, ReactionsOfAHangingClothBalanceItsWeight) {
  auto spec = testing::GridScene(0.2, 0.2, 16, 16, testing::ClothMaterial(true));
  PinGridEdges(spec, {GridEdge::kYPlus});
  spec.dt = 0.01;
  spec.solver.tolerance = 1e-9;
  spec.solver.velocity_tolerance = 0.0;
  spec.solver.max_iterations = 3000;
  spec.solver.linear_solver = GetParam() ? LinearSolverType::kCholmod : LinearSolverType::kPcg;
  spec.material.damping.stretch = 0.01;
  const Model m = testing::CompileOrDie(spec);
  State s = MakeState(m);
  ASSERT_TRUE(testing::RunToRest(m, s, 1e-7, 20000));
  Eigen::Vector3d pins = Eigen::Vector3d::Zero();
  for (int i : m.pinned) pins += s.reaction.segment<3>(3 * i);
  const Eigen::Vector3d weight = m.total_mass() * m.gravity;
  const double error = (pins + weight).norm() / weight.norm();
  std::printf("hanging cloth (%s): pins (%.6g, %.6g, %.6g) N, weight %.6g N, balance error %.2e\n",
              ToString(m.solver.linear_solver), pins.x(), pins.y(), pins.z(), weight.z(), error);
  EXPECT_LT(error, 1e-3);
  // the cloth hangs: its free edge is about one side length below the pins
  EXPECT_LT(s.x[2], -0.19);
}

INSTANTIATE_TEST_SUITE_P(PcgAndCholmod, PinBalance, ::testing::Bool());

}  // namespace
}  // namespace fabric::sim
