// The energies the step's energy guard needs, evaluated over the preallocated state (private to
// sim). They are the terms of fabric::sim::ComputeEnergies (energy.h uses them), split so that
// the step pays only for what it does not know yet: the rotations the forces just computed are
// reused, and the polar rotations at the end of a step are kept for the next step's forces.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "fabric/sim/model.h"
#include "fabric/sim/state.h"

namespace fabric::sim::internal {

// The energy guard's budget (J): 1e-3 m |g| L, with |g| at least 1 m/s² and L the rest diagonal.
double GuardBudget(const Model& model) noexcept;

// ½ v' M v
double KineticEnergy(const Model& model, const Eigen::VectorXd& v) noexcept;
// -Σ m g·x
double GravitationalEnergy(const Model& model, const Eigen::VectorXd& x) noexcept;
// ½ x' (K_b ⊗ I3) x (0 without bending)
double BendingEnergy(const Model& model, const Eigen::VectorXd& x) noexcept;
// The part of the vertex rows [begin, end) in the three above (their sums over all rows)
double KineticEnergy(const Model& model, const Eigen::VectorXd& v, int begin, int end) noexcept;
double GravitationalEnergy(const Model& model, const Eigen::VectorXd& x, int begin, int end) noexcept;
double BendingEnergy(const Model& model, const Eigen::VectorXd& x, int begin, int end) noexcept;
// Membrane energy at x with the given rotations (one per triangle).
double MembraneEnergyWith(const Model& model, const std::vector<Eigen::Matrix<double, 3, 2>>& rotation,
                          const Eigen::VectorXd& x) noexcept;
// Membrane energy of the triangle batches [begin, end) of model.split.lanes at x with the polar
// rotations of x, which it stores in `rotation`, and the batches' stress there, which it stores
// in `stress` (kStressDoubles a batch, batch k at stress + k kStressDoubles); `fallback` is the
// rotation of a collapsed triangle, as in ComputeForces (state.rotation).
double MembraneEnergyPolar(const Model& model, const Eigen::VectorXd& x,
                           const std::vector<Eigen::Matrix<double, 3, 2>>& fallback,
                           std::vector<Eigen::Matrix<double, 3, 2>>& rotation, double* stress, int begin,
                           int end) noexcept;

// product = K_b x on the vertex rows [begin, end), and those rows' share of the bending energy,
// ½ Σ_i x_i · (K_b x)_i: the energy at x, and the product whose negative is the bending force
// there (the next step's, when x is the end of this one)
double BendingEnergyAndProduct(const Model& model, const Eigen::VectorXd& x, Eigen::VectorXd& product, int begin,
                               int end) noexcept;

// The state left by the last step had its rotations and K_b x computed by the guard
// (state.rotation and state.guard_bending at state.guard_x). After DetectContacts moved the
// contact vertices from guard_x to state.x: recomputes the rotations of the triangles around
// the contact vertices (so that state.rotation is what ComputeForces(kRecompute) would
// compute), brings guard_bending to K_b state.x, and returns the change of the membrane and
// bending energy from guard_x to state.x.
double RefreshAroundContacts(const Model& model, State& state) noexcept;

}  // namespace fabric::sim::internal
