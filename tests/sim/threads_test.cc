// The two-thread solve computes the same step as the single-thread one, up to the order of the
// dot products' partial sums: a few ulps per iteration, which can end a solve one iteration
// sooner or later, so the runs agree to the solver's tolerance rather than bit for bit.
#include <gtest/gtest.h>

#include "fabric/sim/contact.h"
#include "test_scenes.h"

namespace fabric::sim {
namespace {

State PressAndRun(int threads, int steps) {
  auto spec = testing::GridScene(0.2, 0.2, 24, 24, testing::ClothMaterial(true));
  testing::PinEdges(spec, {GridEdge::kXMinus, GridEdge::kYMinus});
  spec.material.damping = {0.002, 0.002};
  spec.solver.threads = threads;
  spec.solver.preconditioner = PreconditionerType::kBlockJacobi;  // the one both thread counts run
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

TEST(Threads, TwoThreadsGiveTheSingleThreadStepWithinRoundOff) {
  const State one = PressAndRun(1, 150), two = PressAndRun(2, 150);
  const double scale = one.x.cwiseAbs().maxCoeff();
  const double dx = (one.x - two.x).cwiseAbs().maxCoeff();
  const double dv = (one.v - two.v).cwiseAbs().maxCoeff();
  std::printf("threads 1 vs 2 after 150 steps: max |dx| %.3g m, max |dv| %.3g m/s\n", dx, dv);
  // stated tolerance: 1e-9 of the cloth size in position, 1e-7 m/s in velocity
  EXPECT_LT(dx, 1e-9 * scale);
  EXPECT_LT(dv, 1e-7);
  EXPECT_EQ(one.fingers[0].contacts.size(), two.fingers[0].contacts.size());
}

}  // namespace
}  // namespace fabric::sim
