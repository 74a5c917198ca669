// Small scene builders shared by the sim tests.
#pragma once

#include <gtest/gtest.h>

#include "fabric/sim/model.h"
#include "fabric/sim/energy.h"
#include "fabric/sim/state.h"
#include "fabric/sim/step.h"

namespace fabric::sim::testing {

inline Material ClothMaterial(bool bending = true) {
  Material m;
  m.density = 0.2;
  m.stretch = {500.0, 400.0, 40.0, 0.3};
  if (bending) m.bend = BendingRigidity{1.5e-5, 1.2e-5};
  return m;
}

inline SceneSpec GridScene(double sx, double sy, int nx, int ny, const Material& material) {
  SceneSpec spec;
  auto grid = MakeGrid(sx, sy, nx, ny);
  EXPECT_TRUE(grid.ok()) << grid.error();
  spec.mesh = grid.value();
  spec.material = material;
  return spec;
}

// An n x n cloth of side `size` with bending, edges x- and y- pinned (the paper's figure-8
// set-up) and 2 ms of viscosity in stretch and bending
inline SceneSpec PinnedDampedCloth(double size, int n) {
  SceneSpec spec = GridScene(size, size, n, n, ClothMaterial(true));
  PinGridEdges(spec, {GridEdge::kXMinus, GridEdge::kYMinus});
  spec.material.damping = {0.002, 0.002};
  return spec;
}

// The index fingertip (8 mm, friction 0.4 / 0.3) pressing into the middle of a 10 cm
// PinnedDampedCloth and stroking along x over 0.16 s: pins (S = 0), sliding contacts (S = I - n n')
// and stuck ones (S = 0 with a prescribed z). It is slow (0.18 m/s): a fast one is caught ahead of
// the cloth (contact.cc), a yes/no decision on a threshold that round-off can flip, after which two
// solvers follow different, equally valid paths.
inline FingerSpec SlowStrokingFinger() {
  FingerSpec f;
  f.name = "index";
  f.radius = 0.008;
  f.friction_static = 0.4;
  f.friction_kinetic = 0.3;
  f.path = {{0.0, {0.06, 0.06, 0.0085}}, {0.16, {0.064, 0.06, -0.02}}};
  return f;
}

inline Model CompileOrDie(const SceneSpec& spec) {
  auto model = Compile(spec);
  EXPECT_TRUE(model.ok()) << model.error();
  return std::move(model.value());
}

}  // namespace fabric::sim::testing

namespace fabric::sim::testing {

// Steps until every vertex is slower than `speed` for 20 consecutive steps.
inline bool RunToRest(const Model& m, State& s, double speed, long max_steps) {
  int calm = 0;
  for (long k = 0; k < max_steps; ++k) {
    if (Rejected(Step(m, s))) return false;
    calm = MaxSpeed(s) < speed ? calm + 1 : 0;
    if (calm >= 20) return true;
  }
  return false;
}

}  // namespace fabric::sim::testing
