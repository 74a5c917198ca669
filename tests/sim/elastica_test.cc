// Bending rigidity against an independent closed form: a clamped strip drooping under its own
// weight follows the heavy elastica B θ''(s) = -w (l - s) cos θ(s), θ(0) = 0, θ'(l) = 0.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "closed_forms.h"
#include "test_scenes.h"

namespace fabric::sim {
namespace {

using bench::ClampPosition;
using bench::HeavyElastica;
using bench::Tip;

// Pinning the first two columns holds the slope of the segment between them at zero: the
// discrete clamp acts at that segment's midpoint (ClampPosition). Taking the clamp at the
// second column instead shows as a first-order error of exactly 2h/l in the tip deflection.

Tip Cantilever(double length, int nx, double rigidity) {
  Material mat;
  mat.density = 0.2;
  mat.stretch = {500.0, 400.0, 40.0, 0.0};
  mat.bend = BendingRigidity{rigidity, 0.8 * rigidity};
  auto spec = testing::GridScene(length, 0.01, nx, 3, mat);
  // clamp: the x- edge and the next column of vertices
  for (int j = 0; j < 3; ++j) {
    spec.pinned.push_back(nx * j);
    spec.pinned.push_back(1 + nx * j);
  }
  std::sort(spec.pinned.begin(), spec.pinned.end());
  spec.dt = 0.02;
  spec.solver.tolerance = 1e-10;
  spec.solver.velocity_tolerance = 0.0;
  spec.solver.max_iterations = 5000;
  const Model m = testing::CompileOrDie(spec);
  State s = MakeState(m);
  EXPECT_TRUE(testing::RunToRest(m, s, 1e-7, 50000));
  const int tip = nx - 1 + nx * 1;  // middle of the free edge
  return {s.x[3 * tip] - ClampPosition(length, nx), s.x[3 * tip + 2]};
}

TEST(HeavyElastica, ClampedStripDroopsAsTheClosedFormForItsRigidity) {
  const double length = 0.041, b = 1.5e-5, w = 0.2 * 9.81;
  double previous = 1.0;
  for (int nx : {11, 21, 41}) {
    const double l = length - ClampPosition(length, nx);  // free length beyond the clamp
    const Tip exact = HeavyElastica(b, w, l);
    const Tip sim = Cantilever(length, nx, b);
    const double error = std::hypot(sim.x - exact.x, sim.z - exact.z) / l;
    std::printf("elastica nx=%d: tip (%.3f, %.3f) mm, closed form (%.3f, %.3f) mm, error %.2f %% of length\n", nx,
                1e3 * sim.x, 1e3 * sim.z, 1e3 * exact.x, 1e3 * exact.z, 100 * error);
    EXPECT_LT(error, previous);
    previous = error;
  }
  EXPECT_LT(previous, 0.002);
}

TEST(HeavyElastica, DroopReflectsTheRigidityItWasGiven) {
  // twice the rigidity must droop as the closed form says, not just less
  const double length = 0.041, w = 0.2 * 9.81;
  for (double b : {1e-5, 4e-5}) {
    const double l = length - ClampPosition(length, 41);
    const Tip exact = HeavyElastica(b, w, l);
    const Tip sim = Cantilever(length, 41, b);
    EXPECT_NEAR(sim.z, exact.z, 0.02 * std::abs(exact.z)) << "B = " << b;
  }
}

}  // namespace
}  // namespace fabric::sim
