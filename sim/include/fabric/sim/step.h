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

// The PCG's initial guess for the next step (the warm start): with solver.warm_start, the last
// two velocity changes extrapolated linearly, 2 dv - dv_before (at 1 kHz the motion is smooth,
// and this cut the figure-8 scene's iterations from 18 to 11 a step); else zero. `guess` may be
// state.dv_before. The SSOR PCG then starts from the best point, in the energy norm, of the
// plane of the guess and the last change (pcg_ssor.cc, BestInPlane).
void PredictVelocityChange(const Model& model, const State& state, Eigen::VectorXd& guess) noexcept;

// Resets the constraint filter to the model's pins (the start of every step).
void ResetFilterToPins(const Model& model, State& state) noexcept;

}  // namespace fabric::sim
