// The membrane's per-triangle kernels, four triangles at once, one per lane of V4 (packed.h):
// the polar rotation, the co-rotated strain and stress, the energy, the force and the geometric
// stiffness. Square roots and divisions, the slow part of a triangle, then cost a quarter.
//
// The arithmetic is lane_kernels.h's, compiled here once each for four lanes (not inlined),
// and the scalar functions of membrane.h run it on one triangle: a triangle's rotation is then
// the same to the bit whichever caller computed it (the energy guard's rotations at the end of
// a step are the next step's, in place of those ComputeForces would compute), and so it is in
// the eight-lane kernels (membrane_lanes8.h). Private to sim.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "fabric/sim/model.h"
#include "lane_kernels.h"
#include "packed.h"

namespace fabric::sim::internal {

using Lanes3 = Lanes3Of<V4>;
using ElementLanes = ElementLanesOf<V4>;
using CornerLanes = CornerLanesOf<V4>;
using RotationLanes = RotationLanesOf<V4>;
using PolarLanes = PolarLanesOf<V4>;
using ForceLanes = ForceLanesOf<V4>;

FABRIC_INLINE Eigen::Vector3d Lane(const Lanes3& a, int lane) noexcept {
  return Eigen::Vector3d(a.x[lane], a.y[lane], a.z[lane]);
}

// the rest data of the lanes' triangles
ElementLanes LoadElements(const TriangleLanes& b) noexcept;
ElementLanes OneElement(const MembraneElement& e) noexcept;  // in every lane

// the corners' positions
CornerLanes GatherCorners(const TriangleLanes& b, const double* x) noexcept;
CornerLanes OneCorners(const Eigen::Vector3d& x0, const Eigen::Vector3d& x1, const Eigen::Vector3d& x2) noexcept;

// the triangles' rotations R = [a b]
RotationLanes GatherRotations(const TriangleLanes& b, const std::vector<Eigen::Matrix<double, 3, 2>>& rotation) noexcept;
RotationLanes OneRotation(const Eigen::Matrix<double, 3, 2>& r) noexcept;
Eigen::Matrix<double, 3, 2> Lane(const RotationLanes& r, int lane) noexcept;

// The rotation of the polar decomposition of each lane's deformation gradient (PolarOf), and
// whether a lane has one (a collapsed triangle has not)
PolarLanes Polar(const ElementLanes& e, const CornerLanes& c) noexcept;
inline bool HasRotation(const PolarLanes& p, int lane) noexcept {
  return p.normal_norm[lane] > 1e-300 && p.l1_squared[lane] > 0.0 && p.r_squared[lane] > 0.0 &&
         std::isfinite(p.scale[lane]);
}

// true when each of the first `count` lanes has a rotation: then what StoreRotations stores is p.r
inline bool AllHaveRotation(const PolarLanes& p, int count) noexcept {
  for (int lane = 0; lane < count; ++lane) {
    if (!HasRotation(p, lane)) return false;
  }
  return true;
}

// rotation[t] of each used lane's triangle t: the lane's rotation, or fallback[t] for a collapsed
// triangle (fallback may be rotation itself: the last rotation is kept)
void StoreRotations(const TriangleLanes& b, const PolarLanes& p,
                    const std::vector<Eigen::Matrix<double, 3, 2>>& fallback,
                    std::vector<Eigen::Matrix<double, 3, 2>>& rotation) noexcept;

// ½ A ε'σ, the membrane energy of each lane under the rotation r
V4 Energies(const ElementLanes& e, const RotationLanes& r, const CornerLanes& c, const Eigen::Matrix3d& elasticity) noexcept;

// The lanes' co-rotated stress (σ11, σ22, σ12) as kept between steps: twelve doubles a batch,
// σ11 of the four lanes, then σ22, then σ12 (State::guard_stress)
constexpr int kStressDoubles = 12;
using StressLanes = StressLanesOf<V4>;
FABRIC_INLINE void StoreStress(const StressLanes& s, double* out) noexcept {
  Store(out, s.s11), Store(out + 4, s.s22), Store(out + 8, s.s12);
}
FABRIC_INLINE StressLanes LoadStress(const double* in) noexcept { return {Load(in), Load(in + 4), Load(in + 8)}; }

// Energies, with the lanes' stress into `stress` (kStressDoubles)
V4 EnergiesAndStress(const ElementLanes& e, const RotationLanes& r, const CornerLanes& c,
                     const Elasticity& elasticity, double* stress) noexcept;

// The force on each corner and the geometric stiffness's scalars A g_a' σ⁺ g_b (zero unless
// `geometric`), lane by lane
void Forces(const ElementLanes& e, const RotationLanes& r, const CornerLanes& c, const Eigen::Matrix3d& elasticity,
            bool geometric, ForceLanes& out) noexcept;
Eigen::Matrix3d GeometricOfLane(const ForceLanes& f, int lane) noexcept;

// Forces from the lanes' stress as EnergiesAndStress stored it, the same to the bit as Forces
// at the positions and rotations it had
void ForcesFromStress(const ElementLanes& e, const RotationLanes& r, const double* stress, bool geometric,
                      ForceLanes& out) noexcept;

// The kernels on two batches at once, as the step's loops take them: in AVX-512's eight lanes
// where the target and the processor have it (membrane_lanes8.h), else the four-lane kernels
// on each batch; the same bits either way
void PolarPair(const ElementLanes (&e)[2], const CornerLanes (&c)[2], PolarLanes (&out)[2]) noexcept;
void ForcesPair(const ElementLanes (&e)[2], const RotationLanes (&r)[2], const CornerLanes (&c)[2],
                const Elasticity& elasticity, bool geometric, ForceLanes (&out)[2]) noexcept;
// stress[m]: batch m's stress (kStressDoubles), as EnergiesAndStress keeps it
void EnergiesAndStressPair(const ElementLanes (&e)[2], const RotationLanes (&r)[2], const CornerLanes (&c)[2],
                           const Elasticity& elasticity, V4 (&out)[2], double* const (&stress)[2]) noexcept;
void ForcesFromStressPair(const ElementLanes (&e)[2], const RotationLanes (&r)[2], const double* const (&stress)[2],
                          bool geometric, ForceLanes (&out)[2]) noexcept;

// A g_a' σ⁺ g_b from a co-rotated stress in Voigt form (σ11, σ22, σ12) in every lane
void GeometricFromStress(const ElementLanes& e, V4 s11, V4 s22, V4 s12, ForceLanes& out) noexcept;

}  // namespace fabric::sim::internal
