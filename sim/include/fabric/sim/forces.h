// The forces of a state and their Jacobian, as the step evaluates them: co-rotational membrane,
// quadratic bending and gravity (viscous forces depend on velocity: they enter the step's right-hand side).
#pragma once

#include "fabric/sim/model.h"
#include "fabric/sim/state.h"

namespace fabric::sim {

enum class RotationUpdate { kRecompute, kFrozen };
enum class Tangent {
  kWithGeometric,  // K_m + K_g: what the step solves with
  kCorotational,   // K_m only, the exact derivative with the rotation frozen (for tests)
};

// Fills state.force (N) with the elastic, bending and gravitational forces at state.x and
// state.stiffness_blocks with the membrane blocks R K R' (+ K_g), so that the step's tangent
// is ∂f/∂x ≈ -(K_m + K_g + K_b ⊗ I3). kRecompute takes each triangle's rotation from the
// polar decomposition at state.x and stores it; kFrozen keeps state.rotation. bending_product,
// if given, is (K_b ⊗ I3) state.x, already at hand (the energy guard's), and the bending force
// is its negative. guard_stress (with kFrozen): the membrane stress of each triangle batch is
// state.guard_stress, the energy guard's at these positions and rotations, except in the batches
// with a triangle this step's contacts moved (state.triangle_stamp == state.guard_stamp), whose
// stress is computed again; the forces are the same to the bit.
void ComputeForces(const Model& model, State& state, RotationUpdate rotations,
                   Tangent tangent = Tangent::kWithGeometric,
                   const Eigen::VectorXd* bending_product = nullptr, bool guard_stress = false) noexcept;

}  // namespace fabric::sim
