#include "fabric/sim/forces.h"

#include "fabric/sim/membrane.h"
#include "parallel.h"
#include "system.h"

namespace fabric::sim {
namespace {

// Triangle t's membrane force and stiffness blocks, added into state.force and
// state.stiffness_blocks.
void AddTriangle(const Model& model, State& state, int t, RotationUpdate rotations, Tangent tangent) noexcept {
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
  MembraneForceAndGeometric(e, R, x, model.elasticity, f, tangent == Tangent::kWithGeometric ? &geometric : nullptr);
  for (int k = 0; k < 3; ++k) state.force.segment<3>(3 * e.v[k]) += f.segment<3>(3 * k);
  // stiffness blocks R K_ab R' (+ the geometric stiffness) into their preallocated slots
  // the upper triangle only: block (b, a) is the transpose of block (a, b)
  for (int a = 0; a < 3; ++a) {
    for (int b = a; b < 3; ++b) {
      Eigen::Matrix3d k = R * e.stiffness.block<2, 2>(2 * a, 2 * b) * R.transpose();
      k.diagonal().array() += geometric(a, b);
      auto stored = state.stiffness_blocks[e.slot[3 * a + b]].topRows<3>();
      if (e.v[a] <= e.v[b]) {
        stored += k;
      } else {
        stored += k.transpose();
      }
    }
  }
}

}  // namespace

void ComputeForces(const Model& model, State& state, RotationUpdate rotations, Tangent tangent) noexcept {
  const ThreadSplit& split = model.split;
  const int nv = model.num_vertices;
  // each part clears its own rows and blocks and adds its own triangles; the triangles that
  // straddle the parts follow on this thread
  internal::RunParts(state, [&](int part) {
    const int v_begin = part == 0 ? 0 : split.vertex_half, v_end = part == 0 ? split.vertex_half : nv;
    state.force.segment(3 * v_begin, 3 * (v_end - v_begin)).setZero();
    const int b_begin = part == 0 ? 0 : split.blocks_part0_end;
    const int b_end = part == 0 ? split.blocks_part0_end : model.pattern.num_stored;
    for (int b = b_begin; b < b_end; ++b) state.stiffness_blocks[b].setZero();
    const int t_begin = part == 0 ? 0 : split.triangles_part0_end;
    const int t_end = part == 0 ? split.triangles_part0_end : split.triangles_part1_end;
    for (int k = t_begin; k < t_end; ++k) AddTriangle(model, state, split.triangles[k], rotations, tangent);
  });
  for (int k = split.triangles_part1_end; k < model.num_triangles; ++k) {
    AddTriangle(model, state, split.triangles[k], rotations, tangent);
  }
  if (!model.components.bending && !model.components.gravity) return;
  internal::ParallelFor(state, nv, [&](int begin, int end, int) {
    if (model.components.bending) internal::AddBendingProduct(model, -1.0, state.x, state.force, begin, end);
    if (model.components.gravity) {
      for (int i = begin; i < end; ++i) state.force.segment<3>(3 * i) += model.mass[i] * model.gravity;
    }
  });
}

}  // namespace fabric::sim
