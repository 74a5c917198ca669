#include "fabric/sim/forces.h"

#include "fabric/sim/membrane.h"
#include "system.h"

namespace fabric::sim {

void ComputeForces(const Model& model, State& state, RotationUpdate rotations, Tangent tangent) noexcept {
  state.force.setZero();
  for (auto& block : state.stiffness_blocks) block.setZero();
  for (int t = 0; t < model.num_triangles; ++t) {
    const MembraneElement& e = model.elements[t];
    // gather
    Vector9d x;
    for (int k = 0; k < 3; ++k) x.segment<3>(3 * k) = state.x.segment<3>(3 * e.v[k]);
    // rotation of the polar decomposition (kept from the last step if the triangle collapsed)
    if (rotations == RotationUpdate::kRecompute) {
      state.rotation[t] = PolarRotation(e, x.segment<3>(0), x.segment<3>(3), x.segment<3>(6), state.rotation[t]);
    }
    const Matrix32d& R = state.rotation[t];
    // f = -R K (R'x - p), scattered, and the geometric stiffness from the same stress
    Vector9d f;
    Eigen::Matrix3d geometric = Eigen::Matrix3d::Zero();
    MembraneForceAndGeometric(e, R, x, model.elasticity, f,
                              tangent == Tangent::kWithGeometric ? &geometric : nullptr);
    for (int k = 0; k < 3; ++k) state.force.segment<3>(3 * e.v[k]) += f.segment<3>(3 * k);
    // stiffness blocks R K_ab R' (+ the geometric stiffness) into their preallocated slots
    // the upper triangle only: block (b, a) is the transpose of block (a, b)
    for (int a = 0; a < 3; ++a) {
      for (int b = a; b < 3; ++b) {
        Eigen::Matrix3d k = R * e.stiffness.block<2, 2>(2 * a, 2 * b) * R.transpose();
        k.diagonal().array() += geometric(a, b);
        Eigen::Matrix3d& stored = state.stiffness_blocks[e.slot[3 * a + b]];
        if (e.v[a] <= e.v[b]) {
          stored += k;
        } else {
          stored += k.transpose();
        }
      }
    }
  }
  if (model.components.bending) internal::AddBendingProduct(model, -1.0, state.x, state.force);
  if (model.components.gravity) {
    for (int i = 0; i < model.num_vertices; ++i) state.force.segment<3>(3 * i) += model.mass[i] * model.gravity;
  }
}

}  // namespace fabric::sim
