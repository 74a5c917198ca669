// The paper's catenary check (section 5.1): a strip pinned at two opposite edges sags under
// its weight like Irvine's elastic catenary (Cable Structures, 1981).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "closed_forms.h"
#include "test_scenes.h"

namespace fabric::sim {
namespace {

using bench::Catenary;
using bench::Irvine;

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
  PinGridEdges(spec, {GridEdge::kXMinus, GridEdge::kXPlus});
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
