#include "fabric/sim/forces.h"

#include "fabric/sim/membrane.h"
#include "membrane_lanes.h"
#include "packed.h"
#include "parallel.h"
#include "system.h"

namespace fabric::sim {
namespace {

using internal::MultiplyAdd;
using internal::Splat;
using internal::V4;

// Triangle t's force (lane `lane` of the batch's kernel results) into state.force, and its
// stiffness blocks R K_ab R' (+ the geometric stiffness) into their preallocated slots, the
// upper triangle only: the block of vertices (v_a, v_b) with v_a > v_b is stored as its
// transpose, R K_ba R' (K is symmetric). Packed column by column: column c of R K R' is
// (R K) (row c of R)' = (R K)_0 R(c, 0) + (R K)_1 R(c, 1). The multiply-adds are fused by hand:
// where the eight-lane kernels are built, this file is compiled without the compiler's fusing
// (sim/CMakeLists.txt), which only those kernels need; fused, the 32² update took about 4 µs
// less (the phase probe's median over four alternated rounds).
FABRIC_INLINE void ScatterTriangle(State& state, const TriangleLanes& b, const internal::ForceLanes& lanes, int lane) noexcept {
  for (int k = 0; k < 3; ++k) state.force.segment<3>(3 * b.v[k][lane]) += internal::Lane(lanes.f[k], lane);
  const Matrix32d& R = state.rotation[b.t[lane]];
  const double geometric[6] = {lanes.g00[lane], lanes.g01[lane], lanes.g02[lane],
                               lanes.g11[lane], lanes.g12[lane], lanes.g22[lane]};
  // R's columns, stored one after the other (Matrix32d is column-major); the first with the
  // second's first entry loaded and cleared (a masked load is slower), and neither assembled from
  // scalars (GCC then emits a register vmovq that valgrind cannot run: bench/run_all.sh's callgrind)
  const V4 r0 = internal::ZeroLast(internal::Load(R.data())), r1 = internal::Load3(R.data() + 3);
  const V4 rc0[3] = {internal::Splat(R(0, 0)), internal::Splat(R(1, 0)), internal::Splat(R(2, 0))};
  const V4 rc1[3] = {internal::Splat(R(0, 1)), internal::Splat(R(1, 1)), internal::Splat(R(2, 1))};
  static constexpr V4 kUnit[3] = {{1.0, 0.0, 0.0, 0.0}, {0.0, 1.0, 0.0, 0.0}, {0.0, 0.0, 1.0, 0.0}};
  const TriangleLanes::Scatter& s = b.scatter[lane];
  for (int pair = 0; pair < 6; ++pair) {
    const double* k = s.k[pair];
    const V4 rk0 = MultiplyAdd(r1, Splat(k[1]), r0 * k[0]), rk1 = MultiplyAdd(r1, Splat(k[3]), r0 * k[2]);
    const V4 g = Splat(geometric[pair]);
    double* stored = state.stiffness_blocks[s.slot[pair]].data();
    const bool first = (s.first >> pair) & 1u;
    for (int c = 0; c < 3; ++c) {
      const V4 diagonal = g * kUnit[c];
      const V4 base = first ? diagonal : internal::Load(stored + 4 * c) + diagonal;
      internal::Store(stored + 4 * c, MultiplyAdd(rk1, rc1[c], MultiplyAdd(rk0, rc0[c], base)));
    }
  }
}

// The stress of batch k to take from the energy guard (ComputeForces' guard_stress), or null
// where a contact moved one of its triangles this step
const double* GuardStress(const State& state, const TriangleLanes& b, int k, bool guard_stress) noexcept {
  if (!guard_stress) return nullptr;
  for (int lane = 0; lane < b.count; ++lane) {
    if (state.triangle_stamp[b.t[lane]] == state.guard_stamp) return nullptr;
  }
  return state.guard_stress.data() + k * internal::kStressDoubles;
}

// The membrane of batches [begin, end), two at a time (the kernels' pair functions, eight lanes
// where the processor has AVX-512; an odd last batch pairs with itself and its copy is
// dropped): their rotations (kRecompute; a collapsed triangle keeps the last one), forces and
// geometric stiffness (from the energy guard's stress where given, else from the corners'
// positions), then each triangle's scatter, batch by batch
void AddBatches(const Model& model, State& state, int begin, int end, RotationUpdate rotations, Tangent tangent,
                bool guard_stress) noexcept {
  const std::vector<TriangleLanes>& lanes = model.split.lanes;
  const bool geometric = tangent == Tangent::kWithGeometric;
  const internal::Elasticity elasticity = internal::ElasticityOf(model.elasticity);
  for (int k = begin; k < end; k += 2) {
    const int k1 = k + 1 < end ? k + 1 : k;
    const TriangleLanes* b[2] = {&lanes[k], &lanes[k1]};
    const internal::ElementLanes e[2] = {internal::LoadElements(*b[0]), internal::LoadElements(*b[1])};
    const double* const stress[2] = {GuardStress(state, *b[0], k, guard_stress),
                                     GuardStress(state, *b[1], k1, guard_stress)};
    internal::ForceLanes out[2];
    if (stress[0] && stress[1]) {
      const internal::RotationLanes r[2] = {internal::GatherRotations(*b[0], state.rotation),
                                            internal::GatherRotations(*b[1], state.rotation)};
      internal::ForcesFromStressPair(e, r, stress, geometric, out);
    } else {
      const internal::CornerLanes c[2] = {internal::GatherCorners(*b[0], state.x.data()),
                                          internal::GatherCorners(*b[1], state.x.data())};
      if (rotations == RotationUpdate::kRecompute) {
        internal::PolarLanes p[2];
        internal::PolarPair(e, c, p);
        for (int m = 0; m < 2; ++m) internal::StoreRotations(*b[m], p[m], state.rotation, state.rotation);
      }
      const internal::RotationLanes r[2] = {internal::GatherRotations(*b[0], state.rotation),
                                            internal::GatherRotations(*b[1], state.rotation)};
      internal::ForcesPair(e, r, c, elasticity, geometric, out);
    }
    for (int m = 0; m < (k1 > k ? 2 : 1); ++m) {
      for (int lane = 0; lane < b[m]->count; ++lane) ScatterTriangle(state, *b[m], out[m], lane);
    }
  }
}

}  // namespace

void ComputeForces(const Model& model, State& state, RotationUpdate rotations, Tangent tangent,
                   const Eigen::VectorXd* bending_product, bool guard_stress) noexcept {
  // the guard's stress belongs to the rotations it left (kFrozen)
  guard_stress = guard_stress && rotations == RotationUpdate::kFrozen;
  const ThreadSplit& split = model.split;
  const int nv = model.num_vertices;
  // each part clears its own rows and adds its own triangles (whose first write to a block
  // stores it: TriangleLanes::Scatter::first); the triangles that straddle the parts follow on
  // this thread
  internal::RunParts(state, [&](int part) {
    const int v_begin = part == 0 ? 0 : split.vertex_half, v_end = part == 0 ? split.vertex_half : nv;
    state.force.segment(3 * v_begin, 3 * (v_end - v_begin)).setZero();
    const int l_begin = part == 0 ? 0 : split.lanes_part0_end;
    const int l_end = part == 0 ? split.lanes_part0_end : split.lanes_part1_end;
    AddBatches(model, state, l_begin, l_end, rotations, tangent, guard_stress);
  });
  AddBatches(model, state, split.lanes_part1_end, static_cast<int>(split.lanes.size()), rotations, tangent,
             guard_stress);
  if (!model.components.bending && !model.components.gravity) return;
  internal::ParallelFor(state, nv, [&](int begin, int end, int) {
    if (model.components.bending && bending_product) {
      const auto rows = Eigen::seqN(3 * begin, 3 * (end - begin));
      state.force(rows) -= (*bending_product)(rows);
    } else if (model.components.bending) {
      internal::AddBendingProduct(model, -1.0, state.x, state.force, begin, end);
    }
    if (model.components.gravity) {
      for (int i = begin; i < end; ++i) state.force.segment<3>(3 * i) += model.mass[i] * model.gravity;
    }
  });
}

}  // namespace fabric::sim
