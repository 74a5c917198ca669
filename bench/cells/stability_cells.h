// The cells of fabric-bench's stability matrix (mode_stability.cc runs them, the sim tests
// reproduce the ones that were unstable): a 16² cloth on 20 x 20 cm with its material, pins and
// fingertips; the matrix picks the parameters.
#pragma once

#include "fabric/sim/scene.h"

namespace fabric::bench {

inline constexpr int kCellN = 16;  // kCellN² vertices

// warp k, weft 0.8 k, shear 0.08 k, Poisson 0.3; bending B, weft 0.8 B; viscosity 2 ms / 10 ms
sim::Material StabilityMaterial(double k, double b, double rho);

// the figure-8 layout: pinned x- and y-, a fingertip (friction 0.4/0.3) rising from below into
// vertex (7, 7) until its top is 5 mm above the plane (0.2 s)
sim::SceneSpec BaseCell(double k, double b, double rho, double dt, double tol);

// all four edges pinned, a fingertip (friction 0.5) pressed 5 mm from above at x = 6 cm, then
// swept along the vertex row j = 7 at `speed`, back and forth between x = 6 and 14 cm until
// `duration` (s)
sim::SceneSpec SweepCell(double k, double speed, double dt, double duration, double tol);

// all four edges pinned, vertex (7, 7) pinched between index (above) and thumb (below) with
// `grip` N, friction 0.5, the pinch then pulled 3 cm along x at `speed`
sim::SceneSpec PinchCell(double grip, double speed, double dt, double tol);

// the base cell (k 500 N/m, dt 1 ms) with column 7 moved to `gap` m from column 8 (slivers of
// width `gap`), and with `row_too` row 7 as well (near-zero-area, well-shaped cells where they
// cross), as a mesh file from a designer would be: written as OBJ text and read back with
// sim::ParseObj. The mesh is not validated: a rejected mesh is a result of the matrix.
sim::SceneSpec BadMeshCell(double gap, bool row_too, double tol, int max_iterations);

}  // namespace fabric::bench
