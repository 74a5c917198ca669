// How a stability cell is judged: the bounds a stable cell stays within, and the energy it is
// measured by. The step is dissipative: the total energy may grow only by the work the fingers
// do on the cloth, so E(t) - E(0) - W_fingers(t) is what the step itself added; it is taken in
// units of m |g| L (L: the rest diagonal) so that one bound serves every cell.
#pragma once

#include "fabric/sim/model.h"
#include "fabric/sim/state.h"

namespace fabric::bench {

struct CellLimits {
  // stable only while E(t) - E(0) - W_fingers(t) <= energy_growth * m |g| L (L: rest diagonal)
  double energy_growth = 0.02;
  double max_speed = 50.0;  // m/s: faster than this is a blow-up, whatever the energy says
};

class EnergyGrowth {
 public:
  // `start`: the state before the first step, whose energy is E(0)
  EnergyGrowth(const sim::Model& model, const sim::State& start);

  // After each step: adds the fingers' work over the step (none for a rejected step, which did
  // not advance) and returns (E - E(0) - W_fingers) / (m |g| L).
  double AfterStep(const sim::State& state, bool rejected);

 private:
  const sim::Model& model_;
  double scale_;          // m |g| L, J
  double e0_;             // J
  double work_in_ = 0.0;  // work done on the cloth by the fingers, J
};

}  // namespace fabric::bench
