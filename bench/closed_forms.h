// Closed forms the solver is validated against, shared by fabric-bench and the sim tests
// (../shared/reference/README.md gives their sources).
#pragma once

namespace fabric::bench {

// Irvine's elastic catenary: sag (m) and horizontal tension (N) of a cable of unstretched
// length l0 between supports l0 apart, axial stiffness ea (N), weight per length w (N/m).
struct Catenary {
  double horizontal_tension;
  double sag;
};
Catenary Irvine(double l0, double ea, double w);

// The heavy elastica B θ'' = -w (l - s) cos θ, θ(0) = 0, θ'(l) = 0, by shooting with RK4:
// the tip position relative to the clamp (z < 0 droops), m.
struct Tip {
  double x, z;
};
Tip HeavyElastica(double rigidity, double weight_per_area, double length);

// Where the discrete clamp acts for a cantilever of nx vertices over `length` (the midpoint
// of the pinned segment), m.
double ClampPosition(double length, int nx);

}  // namespace fabric::bench
