// The real-time contract: after MakeState, Step allocates nothing (MuJoCo's rule).

#include <gtest/gtest.h>

#include <new>

#include "allocation_counter.h"

#include "fabric/sim/contact.h"
#include "stability_cells.h"
#include "test_scenes.h"


namespace fabric::sim {
namespace {

// paired: at the real-time tolerance 1e-3 on one thread, which runs the paired single-precision
// sweeps (PairedSweeps in model.h)
void ExpectNoAllocationOverAThousandSteps(int threads, bool paired = false) {
  auto spec = testing::GridScene(0.2, 0.2, 16, 16, testing::ClothMaterial(true));
  spec.solver.threads = threads;
  if (paired) spec.solver.tolerance = 1e-3;
  PinGridEdges(spec, {GridEdge::kYPlus, GridEdge::kXMinus});
  spec.material.damping = {0.001, 0.001};
  // a fingertip pressing in and stroking, so the contact code runs too
  FingerSpec finger;
  finger.name = "index";
  finger.friction_static = finger.friction_kinetic = 0.4;
  finger.path = {{0.0, {0.1, 0.1, 0.01}}, {0.3, {0.1, 0.1, -0.01}}, {1.0, {0.15, 0.1, -0.01}}};
  spec.fingers = {finger};
  const Model m = testing::CompileOrDie(spec);
  EXPECT_EQ(m.paired.enabled, paired);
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

TEST(Allocation, StepAllocatesNothingOverAThousandSteps) { ExpectNoAllocationOverAThousandSteps(1); }
TEST(Allocation, StepWithThePairedSweepsAllocatesNothingOverAThousandSteps) {
  ExpectNoAllocationOverAThousandSteps(1, true);
}

// the second thread's work (the counter sees every thread's allocations) and its hand-offs
TEST(Allocation, TwoThreadStepAllocatesNothingOverAThousandSteps) { ExpectNoAllocationOverAThousandSteps(2); }

TEST(Allocation, TheEnergyGuardAndTheContactBoundsAllocateNothing) {
  // each of their paths: the rescue (slivers at a low PCG cap), the damping (a stiff, light
  // cloth at 5 ms), the contact let go within the step and the vertex caught ahead of a fast
  // finger (the stiff sweep)
  struct Case {
    SceneSpec spec;
    long steps;
  };
  constexpr double tol = 1e-3;  // fabric-bench's PCG tolerance
  const Case cases[] = {{bench::BadMeshCell(1e-5, false, tol, 20), 120},
                        {bench::BaseCell(1e6, 1e-8, 0.05, 5e-3, tol), 30},
                        {bench::SweepCell(1e5, 2.0, 1e-3, 60 * 1e-3, tol), 60}};
  EnergyGuardStats total;
  long ahead = 0;
  for (const Case& c : cases) {
    const Model m = testing::CompileOrDie(c.spec);
    State s = MakeState(m);
    fabric::testing::StartCountingAllocations();
    for (long k = 0; k < c.steps; ++k) {
      SetFingersFromPaths(m, s);
      Step(m, s);
      for (int i : s.contact_vertices) ahead += s.contact[i].ahead ? 1 : 0;
    }
    const long allocations = fabric::testing::StopCountingAllocations();
    EXPECT_EQ(allocations, 0);
    total.rescued += s.guard.rescued;
    total.damped += s.guard.damped;
    total.released_contacts += s.guard.released_contacts;
  }
  EXPECT_GT(total.rescued, 0);
  EXPECT_GT(total.damped, 0);
  EXPECT_GT(total.released_contacts, 0);
  EXPECT_GT(ahead, 0);
}

TEST(Allocation, TheCounterSeesAnAllocation) {
  // guards the test above against a hook that counts nothing
  fabric::testing::StartCountingAllocations();
  auto* p = new std::vector<int>(100);
  const long allocations = fabric::testing::StopCountingAllocations();
  delete p;
  EXPECT_GE(allocations, 1);
}

// every form of new, the nothrow and aligned ones too: libstdc++'s nothrow new calls the plain
// one the counter replaces, but a runtime with its own (ASan's, in the debug preset) did not, so
// its allocations went unseen and into the counter's free
TEST(Allocation, TheCounterSeesEveryFormOfNew) {
  struct alignas(64) Wide {
    double x[8];
  };
  // the compiler may leave out a new whose result nothing uses
  auto keep = [](void* p) { asm volatile("" : : "g"(p) : "memory"); };
  fabric::testing::StartCountingAllocations();
  int* a = new int(1);
  int* b = new int[3];
  int* c = new (std::nothrow) int(2);
  int* d = new (std::nothrow) int[3];
  Wide* e = new Wide;
  Wide* f = new (std::nothrow) Wide;
  const long allocations = fabric::testing::StopCountingAllocations();
  for (void* p : {static_cast<void*>(a), static_cast<void*>(b), static_cast<void*>(c), static_cast<void*>(d),
                  static_cast<void*>(e), static_cast<void*>(f)}) {
    keep(p);
  }
  delete a;
  delete[] b;
  delete c;
  delete[] d;
  delete e;
  delete f;
  EXPECT_EQ(allocations, 6);
}

}  // namespace
}  // namespace fabric::sim
