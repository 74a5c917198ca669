// One backward-Euler step, linearised once (Baraff & Witkin 1998):
//   (M - h ∂f/∂v - h² ∂f/∂x) Δv = h (f0 + h ∂f/∂x v0),  v += Δv,  x += h v,
// solved by the filtered PCG (or CHOLMOD for reference), then the constraint reactions.
#pragma once

#include "fabric/sim/model.h"
#include "fabric/sim/state.h"

namespace fabric::sim {

// Advances the state by model.dt. Allocates nothing on the PCG path, throws nothing, does no
// I/O. On kIndefinite, kNonFinite or kDiverged the state's positions and velocities are left
// as they were and the warm start is cleared, so the caller can carry on or stop.
StepStatus Step(const Model& model, State& state) noexcept;

// Resets the constraint filter to the model's pins (the start of every step).
void ResetFilterToPins(const Model& model, State& state) noexcept;

}  // namespace fabric::sim
