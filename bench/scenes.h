// The benchmark scenes, built in code so every figure states exactly what it ran.
#pragma once

#include "fabric/common/result.h"
#include "closed_forms.h"
#include "fabric/sim/model.h"
#include "fabric/sim/scene.h"

namespace fabric::bench {

// The paper's cloth (section 5): areal density 0.2 kg/m², stretch warp 500 / weft 400 /
// shear 40 N/m, Poisson 0.3, bending 1.5e-5 / 1.2e-5 N·m; small viscosity (stretch and bend
// 2 ms, as examples/figure8-press.json).
sim::Material PaperMaterial(bool bending, bool damping);

struct ClothOptions {
  int n = 32;              // n x n vertices on 20 x 20 cm
  bool bending = true;
  bool damping = true;
  bool finger = true;      // the figure-8 fingertip: presses from 0.0 to 0.5 s, strokes to 1.5 s, lifts by 2 s
  double dt = 1e-3;        // s
  double tolerance = 1e-3;  // PCG, relative (as examples/figure8-press.json)
  int max_iterations = 100;
};

// The figure-8/figure-9 scene of examples/figure8-press.json at any resolution: the paper's
// cloth pinned along two adjacent edges (x-, y-), gravity -z, optionally the fingertip (8 mm,
// friction 0.4/0.3) that presses 1 cm below the plane at (6, 6) cm by 0.5 s, strokes along the
// warp to (14, 6) cm by 1.5 s and lifts off by 2 s.
sim::SceneSpec PaperCloth(const ClothOptions& options);

// The peers' hang scene: 0.20 x 0.20 m, n x n, in the z = 0 plane with gravity along -y and
// the y+ edge pinned (the peers' vertical sheet with its top edge pinned), 0.2 kg/m², dt 1 ms.
// The paper's membrane and bending, no viscosity (the peers' springs carry a small damping).
sim::SceneSpec HangScene(int n, double tolerance);

// The catenary strip: 0.20 x 0.05 m, nx x ny, Poisson 0 (a 1-D cable), no bending, x- and x+
// edges pinned, gravity -z, stretch viscosity 10 ms so that it settles (viscosity does not
// change the equilibrium).
sim::SceneSpec CatenaryStrip(int nx, int ny, double dt, double tolerance);

// The heavy-elastica cantilever: a 41 x 10 mm strip, nx x 3, bending B (weft 0.8 B), clamped
// by its first two vertex columns, bend viscosity 50 ms so that it settles.
sim::SceneSpec Cantilever(int nx, double rigidity, double dt, double tolerance);

// A 20 x 20 cm cloth pinned on all four edges with a fingertip pressed `depth` below the
// plane over 0.1 s and then held (the contact accuracy case).
sim::SceneSpec PressedCloth(int n, double depth, double dt, double tolerance);

// Fails with the compiler's message. With SetDoubleSweeps(true) first, the scene's SSOR sweeps
// run in double precision (fabric-bench --double-sweeps: solver.single_precision_sweeps off).
Result<sim::Model> Build(const sim::SceneSpec& spec);
void SetDoubleSweeps(bool double_sweeps);


}  // namespace fabric::bench
