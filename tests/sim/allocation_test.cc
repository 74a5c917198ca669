// The real-time contract: after MakeState, Step allocates nothing (MuJoCo's rule).

#include <gtest/gtest.h>

#include "allocation_counter.h"

#include "fabric/sim/contact.h"
#include "test_scenes.h"


namespace fabric::sim {
namespace {

TEST(Allocation, StepAllocatesNothingOverAThousandSteps) {
  auto spec = testing::GridScene(0.2, 0.2, 16, 16, testing::ClothMaterial(true));
  testing::PinEdges(spec, {GridEdge::kYPlus, GridEdge::kXMinus});
  spec.material.damping = {0.001, 0.001};
  // a fingertip pressing in and stroking, so the contact code runs too
  FingerSpec finger;
  finger.name = "index";
  finger.friction_static = finger.friction_kinetic = 0.4;
  finger.path = {{0.0, {0.1, 0.1, 0.01}}, {0.3, {0.1, 0.1, -0.01}}, {1.0, {0.15, 0.1, -0.01}}};
  spec.fingers = {finger};
  const Model m = testing::CompileOrDie(spec);
  State s = MakeState(m);
  fabric::testing::StartCountingAllocations();
  long contact_steps = 0;
  for (int k = 0; k < 1000; ++k) {
    SetFingersFromPaths(m, s);
    Step(m, s);
    contact_steps += s.fingers[0].contacts.empty() ? 0 : 1;
  }
  const long allocations = fabric::testing::StopCountingAllocations();
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(contact_steps, 100);
  EXPECT_TRUE(s.x.allFinite());
}

TEST(Allocation, TheCounterSeesAnAllocation) {
  // guards the test above against a hook that counts nothing
  fabric::testing::StartCountingAllocations();
  auto* p = new std::vector<int>(100);
  const long allocations = fabric::testing::StopCountingAllocations();
  delete p;
  EXPECT_GE(allocations, 1);
}

}  // namespace
}  // namespace fabric::sim
