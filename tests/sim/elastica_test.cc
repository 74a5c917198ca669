// Bending rigidity against an independent closed form: a clamped strip drooping under its own
// weight follows the heavy elastica B θ''(s) = -w (l - s) cos θ(s), θ(0) = 0, θ'(l) = 0.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "test_scenes.h"

namespace fabric::sim {
namespace {

struct Tip {
  double x, z;  // tip position relative to the clamp, m (z < 0 droops)
};

// RK4 of (θ, θ') from s = 0 with θ'(0) = m; returns θ'(l) and the tip
Tip Integrate(double b, double w, double l, double m, double* end_slope) {
  const int n = 4000;
  const double ds = l / n;
  double th = 0.0, om = m, x = 0.0, z = 0.0;
  auto f = [&](double s, double t, double o, double* dt, double* dom) {
    *dt = o;
    *dom = -w / b * (l - s) * std::cos(t);
  };
  for (int k = 0; k < n; ++k) {
    const double s = k * ds;
    double k1t, k1o, k2t, k2o, k3t, k3o, k4t, k4o;
    f(s, th, om, &k1t, &k1o);
    f(s + ds / 2, th + ds / 2 * k1t, om + ds / 2 * k1o, &k2t, &k2o);
    f(s + ds / 2, th + ds / 2 * k2t, om + ds / 2 * k2o, &k3t, &k3o);
    f(s + ds, th + ds * k3t, om + ds * k3o, &k4t, &k4o);
    const double th_next = th + ds / 6 * (k1t + 2 * k2t + 2 * k3t + k4t);
    // position by the trapezoid rule on cos θ, sin θ
    x += ds / 2 * (std::cos(th) + std::cos(th_next));
    z -= ds / 2 * (std::sin(th) + std::sin(th_next));
    om += ds / 6 * (k1o + 2 * k2o + 2 * k3o + k4o);
    th = th_next;
  }
  *end_slope = om;
  return {x, z};
}

Tip HeavyElastica(double b, double w, double l) {
  // θ'(l) grows with θ'(0): bisection between 0 and the small-deflection root moment
  double lo = 0.0, hi = w * l * l / (2.0 * b);
  for (int k = 0; k < 80; ++k) {
    const double mid = 0.5 * (lo + hi);
    double end;
    Integrate(b, w, l, mid, &end);
    (end < 0.0 ? lo : hi) = mid;
  }
  double end;
  return Integrate(b, w, l, 0.5 * (lo + hi), &end);
}

// Pinning the first two columns holds the slope of the segment between them at zero: the
// discrete clamp acts at that segment's midpoint. (A clamp at the second column instead shows
// as a first-order error that is exactly the extra half segment: 2h/l in the tip deflection.)
double ClampPosition(double length, int nx) { return 0.5 * length / (nx - 1); }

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
