// Energies and momenta of a state, for reports and conservation tests (not for the step).
#pragma once

#include <Eigen/Core>

#include "fabric/sim/model.h"
#include "fabric/sim/state.h"

namespace fabric::sim {

struct Energies {
  double kinetic = 0.0;        // ½ v' M v, J
  double membrane = 0.0;       // ½ Σ A ε' C ε over triangles (co-rotated linear strain), J
  double bending = 0.0;        // ½ x' K_b x, J
  double gravitational = 0.0;  // -Σ m g·x (zero at z = 0 for gravity along -z), J
  double total() const { return kinetic + membrane + bending + gravitational; }
};

Energies ComputeEnergies(const Model& model, const State& state);
Eigen::Vector3d LinearMomentum(const Model& model, const State& state);
Eigen::Vector3d AngularMomentum(const Model& model, const State& state);

// Largest vertex speed, m/s.
double MaxSpeed(const State& state);

}  // namespace fabric::sim
