// The paper's catenary check (section 5.1): a strip pinned at two opposite edges sags under
// its weight like Irvine's elastic catenary (Cable Structures, 1981).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "test_scenes.h"

namespace fabric::sim {
namespace {

struct Catenary {
  double horizontal_tension;  // H, N
  double sag;                 // d, m
};

// span L = L0 between supports at equal height, axial stiffness EA, weight per length w
Catenary Irvine(double l0, double ea, double w) {
  const double weight = w * l0;
  auto span = [&](double h) { return h * l0 / ea + 2.0 * h / w * std::asinh(weight / (2.0 * h)); };
  // span(H) grows from 0 to beyond L0 as H grows: bisection on log H
  double lo = 1e-12, hi = 1e6;
  for (int k = 0; k < 300; ++k) {
    const double mid = std::sqrt(lo * hi);
    (span(mid) < l0 ? lo : hi) = mid;
  }
  const double h = std::sqrt(lo * hi);
  const double r = weight / (2.0 * h);
  return {h, w * l0 * l0 / (8.0 * ea) + h / w * (std::sqrt(1.0 + r * r) - 1.0)};
}

struct StripResult {
  double sag;
  double horizontal_reaction;
  double vertical_reaction;
};

StripResult SagStrip(int nx, int ny) {
  const double length = 0.20, width = 0.05;
  Material mat;
  mat.density = 0.2;
  mat.stretch = {500.0, 400.0, 40.0, 0.0};  // Poisson 0: a 1-D cable across the width
  auto spec = testing::GridScene(length, width, nx, ny, mat);
  testing::PinEdges(spec, {GridEdge::kXMinus, GridEdge::kXPlus});
  spec.dt = 0.01;
  spec.solver.tolerance = 1e-10;
  spec.solver.velocity_tolerance = 0.0;
  spec.solver.max_iterations = 5000;
  const Model m = testing::CompileOrDie(spec);
  State s = MakeState(m);
  EXPECT_TRUE(testing::RunToRest(m, s, 1e-9, 20000));
  // sag at mid-span, averaged across the width (nx odd: a vertex column sits at the centre)
  double z = 0.0;
  for (int j = 0; j < ny; ++j) z += s.x[3 * ((nx - 1) / 2 + nx * j) + 2];
  double fx = 0.0, fz = 0.0;
  for (int v : GridEdgeVertices(spec.mesh, GridEdge::kXMinus)) {
    fx += s.reaction[3 * v];
    fz += s.reaction[3 * v + 2];
  }
  return {-z / ny, fx, fz};
}

TEST(Catenary, SagMatchesIrvinesElasticCatenaryAndConverges) {
  const double length = 0.20, width = 0.05;
  const Catenary exact = Irvine(length, 500.0 * width, 0.2 * 9.81 * width);
  double previous = 1.0;
  for (int nx : {11, 21, 41}) {
    const StripResult r = SagStrip(nx, 5);
    const double error = std::abs(r.sag - exact.sag) / exact.sag;
    std::printf("catenary nx=%d: sag %.5f mm, Irvine %.5f mm, error %.3f %%; H %.5f N (Irvine %.5f N)\n", nx,
                1e3 * r.sag, 1e3 * exact.sag, 100 * error, -r.horizontal_reaction, exact.horizontal_tension);
    EXPECT_LT(error, previous) << "no convergence at nx = " << nx;
    previous = error;
    if (nx >= 21) {
      EXPECT_LT(error, 0.01) << "nx = " << nx;
    }
    // the x- pins pull the strip outwards (-x) with H and hold up half its weight
    EXPECT_NEAR(-r.horizontal_reaction, exact.horizontal_tension, 0.02 * exact.horizontal_tension);
    EXPECT_NEAR(r.vertical_reaction, 0.5 * 0.2 * 9.81 * length * width, 1e-3 * 0.5 * 0.2 * 9.81 * length * width);
  }
}

}  // namespace
}  // namespace fabric::sim
