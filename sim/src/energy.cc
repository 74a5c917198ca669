#include "fabric/sim/energy.h"

#include "energy_guard.h"
#include "fabric/sim/membrane.h"

namespace fabric::sim {

Energies ComputeEnergies(const Model& model, const State& state) {
  Energies e;
  e.kinetic = internal::KineticEnergy(model, state.v);
  e.gravitational = internal::GravitationalEnergy(model, state.x);
  e.bending = internal::BendingEnergy(model, state.x);
  for (int t = 0; t < model.num_triangles; ++t) {
    const MembraneElement& el = model.elements[t];
    Vector9d x;
    for (int k = 0; k < 3; ++k) x.segment<3>(3 * k) = state.x.segment<3>(3 * el.v[k]);
    const Matrix32d R =
        PolarRotation(el, x.segment<3>(0), x.segment<3>(3), x.segment<3>(6), state.rotation[t]);
    e.membrane += MembraneEnergy(el, R, x, model.elasticity);
  }
  return e;
}

Eigen::Vector3d LinearMomentum(const Model& model, const State& state) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int i = 0; i < model.num_vertices; ++i) p += model.mass[i] * state.v.segment<3>(3 * i);
  return p;
}

Eigen::Vector3d AngularMomentum(const Model& model, const State& state) {
  Eigen::Vector3d l = Eigen::Vector3d::Zero();
  for (int i = 0; i < model.num_vertices; ++i) {
    l += model.mass[i] * state.x.segment<3>(3 * i).cross(state.v.segment<3>(3 * i));
  }
  return l;
}

double MaxSpeed(const State& state) {
  double m2 = 0.0;
  for (Eigen::Index i = 0; i + 2 < state.v.size(); i += 3) m2 = std::max(m2, state.v.segment<3>(i).squaredNorm());
  return std::sqrt(m2);
}

}  // namespace fabric::sim
