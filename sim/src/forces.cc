#include "fabric/sim/forces.h"

#include "fabric/sim/membrane.h"
#include "packed.h"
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
  // stiffness blocks R K_ab R' (+ the geometric stiffness) into their preallocated slots, the
  // upper triangle only: the block of vertices (v_a, v_b) with v_a > v_b is stored as its
  // transpose, R K_ba R' (K is symmetric). Packed column by column: column c of R K R' is
  // (R K) (row c of R)' = (R K)_0 R(c, 0) + (R K)_1 R(c, 1).
  using internal::V4;
  const V4 r0 = {R(0, 0), R(1, 0), R(2, 0), 0.0}, r1 = {R(0, 1), R(1, 1), R(2, 1), 0.0};
  static constexpr V4 kUnit[3] = {{1.0, 0.0, 0.0, 0.0}, {0.0, 1.0, 0.0, 0.0}, {0.0, 0.0, 1.0, 0.0}};
  for (int a = 0; a < 3; ++a) {
    for (int b = a; b < 3; ++b) {
      const bool transposed = e.v[a] > e.v[b];
      const auto k = e.stiffness.block<2, 2>(2 * (transposed ? b : a), 2 * (transposed ? a : b));
      const V4 rk0 = r0 * k(0, 0) + r1 * k(1, 0), rk1 = r0 * k(0, 1) + r1 * k(1, 1);
      const double g = geometric(a, b);
      double* stored = state.stiffness_blocks[e.slot[3 * a + b]].data();
      for (int c = 0; c < 3; ++c) {
        const V4 column = rk0 * R(c, 0) + rk1 * R(c, 1) + g * kUnit[c];
        internal::Store(stored + 4 * c, internal::Load(stored + 4 * c) + column);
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
