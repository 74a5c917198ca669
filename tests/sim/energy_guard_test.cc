// The step's energy guard (kEnergyGrowth) and the contact bounds, on the fabric-bench stability
// cells that were unstable and not flagged (bench/cells), and on ordinary scenes where neither
// may change anything.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "energy_growth.h"
#include "energy_guard.h"
#include "fabric/sim/contact.h"
#include "stability_cells.h"
#include "test_scenes.h"

namespace fabric::sim {
namespace {

// fabric-bench stability: energy growth beyond this (2 % m g L) is unstable
constexpr double kBenchLimit = bench::CellLimits{}.energy_growth;
constexpr double kTolerance = 1e-3;  // fabric-bench's PCG tolerance

struct CellRun {
  double max_growth = 0.0;  // max over steps of (E - E0 - W_fingers) / (m |g| L)
  double max_finger_force = 0.0;  // N
  std::array<long, 6> statuses{};  // by StepStatus
  bool finite = true;
};

// Steps a cell as the stability harness does (fingers from their paths, the energy growth by the
// harness's measure).
CellRun RunSpec(SceneSpec spec, long steps, bool guard, State* out = nullptr) {
  spec.solver.energy_guard = guard;
  const Model m = testing::CompileOrDie(spec);
  State s = MakeState(m);
  bench::EnergyGrowth energy(m, s);
  CellRun r;
  for (long k = 0; k < steps; ++k) {
    SetFingersFromPaths(m, s);
    const StepStatus status = Step(m, s);
    ++r.statuses[static_cast<size_t>(status)];
    for (const FingerState& f : s.fingers) r.max_finger_force = std::max(r.max_finger_force, f.force.norm());
    r.finite = r.finite && s.x.allFinite() && s.v.allFinite();
    const double growth = energy.AfterStep(s, Rejected(status));
    r.max_growth = std::max(r.max_growth, std::isfinite(growth) ? growth : 1e300);
  }
  if (out) *out = s;
  return r;
}

long Corrected(const CellRun& r) { return r.statuses[static_cast<size_t>(StepStatus::kEnergyGrowth)]; }

// the figure-8 layout on 16²: pinned x- and y-, gravity, a fingertip pressing 1 cm below the
// plane by 0.5 s, stroking along the warp to 1.5 s, lifting off by 2 s
SceneSpec PressAndStroke() {
  SceneSpec spec = testing::PinnedDampedCloth(0.2, 16);
  spec.solver.tolerance = 1e-4;
  FingerSpec f;
  f.name = "index";
  f.radius = 0.008;
  f.friction_static = 0.4;
  f.friction_kinetic = 0.3;
  f.path = {{0.0, {0.06, 0.06, 0.02}}, {0.5, {0.06, 0.06, -0.01}}, {1.5, {0.14, 0.06, -0.01}}, {2.0, {0.14, 0.06, 0.02}}};
  spec.fingers = {f};
  return spec;
}

// cell (c): fabric-bench's stiff sweep (k 1e5 N/m, 2 m/s), back and forth for the 120 steps
// run here
SceneSpec StiffSweep() { return bench::SweepCell(1e5, 2.0, 1e-3, 120 * 1e-3, kTolerance); }

TEST(EnergyGuard, StatusIsTakenNotRejected) {
  EXPECT_STREQ(ToString(StepStatus::kEnergyGrowth), "energy_growth");
  EXPECT_FALSE(Rejected(StepStatus::kEnergyGrowth));
}

TEST(EnergyGuard, NeverFiresOnAnOrdinaryPressAndStrokeOrAHangingCloth) {
  State s;
  const CellRun press = RunSpec(PressAndStroke(), 2000, true, &s);
  EXPECT_EQ(s.guard.fired, 0);
  EXPECT_EQ(Corrected(press), 0);
  EXPECT_EQ(s.guard.released_contacts, 0);  // nor does an ordinary press pull hard enough to be let go
  EXPECT_LE(press.max_growth, 0.0);
  EXPECT_GT(press.max_finger_force, 0.01);

  SceneSpec hang = testing::GridScene(0.2, 0.2, 16, 16, testing::ClothMaterial(true));
  PinGridEdges(hang, {GridEdge::kYPlus});
  hang.gravity = Eigen::Vector3d(0.0, -9.81, 0.0);
  hang.solver.tolerance = 1e-4;
  const CellRun hanging = RunSpec(hang, 1000, true, &s);
  EXPECT_EQ(s.guard.fired, 0);
  EXPECT_EQ(Corrected(hanging), 0);
  EXPECT_LE(hanging.max_growth, 0.0);
}

TEST(EnergyGuard, IsTransparentWhileItDoesNotFire) {
  // the guard's polar rotations are reused by the next step's forces: bit for bit what the
  // step computes without it
  State on, off;
  RunSpec(PressAndStroke(), 1200, true, &on);
  RunSpec(PressAndStroke(), 1200, false, &off);
  ASSERT_EQ(on.guard.fired, 0);
  EXPECT_TRUE(on.x == off.x);
  EXPECT_TRUE(on.v == off.v);
  EXPECT_TRUE(on.reaction == off.reaction);
}

TEST(EnergyGuard, ItsEnergiesAreThoseOfComputeEnergies) {
  const Model m = testing::CompileOrDie(PressAndStroke());
  State s = MakeState(m);
  for (int k = 0; k < 700; ++k) {
    SetFingersFromPaths(m, s);
    Step(m, s);
  }
  ASSERT_FALSE(s.fingers[0].contacts.empty());
  const Energies e = ComputeEnergies(m, s);
  EXPECT_NEAR(s.guard_elastic, e.membrane + e.bending, 1e-9 * (e.membrane + e.bending));
  EXPECT_NEAR(internal::KineticEnergy(m, s.v), e.kinetic, 1e-12 * e.kinetic);
  EXPECT_NEAR(internal::GravitationalEnergy(m, s.x), e.gravitational, 1e-12 * std::abs(e.gravitational));
  EXPECT_NEAR(internal::BendingEnergy(m, s.x), e.bending, 1e-9 * e.bending);
}

TEST(EnergyGuard, RescuesASliverMeshAtThePcgCap) {
  // cell (a): slivers 1e-5 m wide (the thinnest ValidateMesh accepts) at a 20-iteration cap (at
  // 40 the PCG's start in the plane of the last two steps keeps it stable, at 30 it grows by 0.7 %):
  // the residual of each capped solve works on the cloth and the energy runs away
  const SceneSpec spec = bench::BadMeshCell(1e-5, false, kTolerance, 20);
  // The reproduction, in double sweeps; the single-precision ones (the default at this
  // tolerance) leave the capped solves another residual, and the energy runs away less far:
  // 1.2 m g L against 2.1 in the release build, 0.89 in the debug one (21-12-2026)
  SceneSpec double_sweeps = spec;
  double_sweeps.solver.single_precision_sweeps = false;
  EXPECT_GT(RunSpec(double_sweeps, 150, false).max_growth, 1.0) << "the reproduction no longer blows up";
  EXPECT_GT(RunSpec(spec, 150, false).max_growth, 10 * kBenchLimit) << "nor in single-precision sweeps";
  State s;
  const CellRun guarded = RunSpec(spec, 150, true, &s);
  EXPECT_GT(Corrected(guarded), 0);
  EXPECT_GT(s.guard.rescued, 0);
  EXPECT_TRUE(guarded.finite);
  EXPECT_LT(guarded.max_growth, kBenchLimit);
  EXPECT_LE(std::abs(s.guard.ledger), s.guard.budget * (1 + 1e-9));
}

TEST(EnergyGuard, DampsTheLinearisationOfAStiffLightCloth) {
  // cell (b): k = 1e6 N/m, 0.05 kg/m², B = 1e-8 N·m, dt = 5 ms: converged steps gain energy
  // (the linearised step moves the falling cloth along straight lines: stretch)
  const SceneSpec spec = bench::BaseCell(1e6, 1e-8, 0.05, 5e-3, kTolerance);
  const CellRun unguarded = RunSpec(spec, 60, false);
  EXPECT_GT(unguarded.max_growth, 0.1) << "the reproduction no longer gains energy";
  State s;
  const CellRun guarded = RunSpec(spec, 60, true, &s);
  EXPECT_GT(Corrected(guarded), 0);
  EXPECT_GT(s.guard.damped, 0);
  EXPECT_TRUE(guarded.finite);
  EXPECT_LT(guarded.max_growth, kBenchLimit);
  EXPECT_EQ(s.guard.unresolved, 0.0);
}

TEST(EnergyGuard, BoundsTheStiffSweepEvenWhenContactsMayDrag) {
  // cell (c) as it was: k = 1e5 N/m, the finger turns from pressing to a 2 m/s sweep and a
  // stuck vertex behind it is dragged along; with the contacts left to drag, the guard alone
  // keeps the energy within bounds
  SceneSpec spec = StiffSweep();
  spec.solver.release_pulling_contacts = false;
  const CellRun unguarded = RunSpec(spec, 120, false);
  EXPECT_GT(unguarded.max_growth, 100.0) << "the reproduction no longer jumps";
  State s;
  const CellRun guarded = RunSpec(spec, 120, true, &s);
  EXPECT_GT(Corrected(guarded), 0);
  EXPECT_TRUE(guarded.finite);
  EXPECT_LT(guarded.max_growth, kBenchLimit);
}

TEST(ContactBound, AStuckVertexBehindASweepingFingerIsLetGoInsteadOfDragged) {
  // cell (c) with the contact bounds: the dragging contact is let go within the step, the
  // vertices ahead are caught as the finger reaches them; bounded force, no energy jump
  State s;
  const CellRun r = RunSpec(StiffSweep(), 120, true, &s);
  EXPECT_GT(s.guard.released_contacts, 0);
  EXPECT_LT(r.max_finger_force, 10.0) << "was 357 N";
  EXPECT_LT(r.max_growth, kBenchLimit);
  EXPECT_TRUE(r.finite);
}

TEST(ContactBound, AVertexAFastFingerReachesIsCaughtOnTheSphereItWillBeOn) {
  const Model m = testing::CompileOrDie(StiffSweep());
  State s = MakeState(m);
  int caught = 0;
  for (int k = 0; k < 120; ++k) {
    SetFingersFromPaths(m, s);
    const Eigen::Vector3d end = s.fingers[0].center + m.dt * s.fingers[0].velocity;
    Step(m, s);
    for (int i : s.contact_vertices) {
      const VertexContact& c = s.contact[i];
      if (!c.ahead) continue;
      ++caught;
      // pushed, not pulled, onto the sphere where it is at the end of the step (to first order)
      EXPECT_GE(c.normal[0].dot(s.reaction.segment<3>(3 * i)), 0.0) << "step " << k;
      EXPECT_NEAR((s.x.segment<3>(3 * i) - end).norm(), m.fingers[0].radius, 0.05 * m.fingers[0].radius) << "step " << k;
    }
  }
  EXPECT_GT(caught, 0);
}

TEST(ContactBound, ASlowPressIsUntouched) {
  // the contact bounds only act where a contact drags or a fast finger would jump a vertex:
  // an ordinary press is the same with the release switched off
  SceneSpec spec = PressAndStroke();
  State on, off;
  RunSpec(spec, 1200, true, &on);
  spec.solver.release_pulling_contacts = false;
  RunSpec(spec, 1200, true, &off);
  EXPECT_TRUE(on.x == off.x);
  EXPECT_TRUE(on.reaction == off.reaction);
}

}  // namespace
}  // namespace fabric::sim
