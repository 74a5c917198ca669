// The membrane's per-triangle kernels, four triangles at once, one per lane of V4 (packed.h):
// the polar rotation, the co-rotated strain and stress, the energy, the force and the geometric
// stiffness. Square roots and divisions, the slow part of a triangle, then cost a quarter.
//
// The kernels are compiled once each (not inlined), and the scalar functions of membrane.h run
// them on one triangle: a triangle's rotation is then the same to the bit whichever caller
// computed it (the energy guard's rotations at the end of a step are the next step's, in place
// of those ComputeForces would compute). Private to sim.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "fabric/sim/model.h"
#include "packed.h"

namespace fabric::sim::internal {

// a 3-vector in each lane
struct Lanes3 {
  V4 x, y, z;
};
FABRIC_INLINE Lanes3 operator-(const Lanes3& a, const Lanes3& b) noexcept { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
FABRIC_INLINE Lanes3 operator+(const Lanes3& a, const Lanes3& b) noexcept { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
FABRIC_INLINE Lanes3 operator*(V4 s, const Lanes3& a) noexcept { return {s * a.x, s * a.y, s * a.z}; }
FABRIC_INLINE V4 Dot(const Lanes3& a, const Lanes3& b) noexcept { return a.x * b.x + a.y * b.y + a.z * b.z; }
FABRIC_INLINE Lanes3 Cross(const Lanes3& a, const Lanes3& b) noexcept {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
FABRIC_INLINE Eigen::Vector3d Lane(const Lanes3& a, int lane) noexcept {
  return Eigen::Vector3d(a.x[lane], a.y[lane], a.z[lane]);
}

// the rest data of the lanes' triangles (TriangleLanes)
struct ElementLanes {
  V4 g1x, g1y, g2x, g2y;  // the rows g1, g2 of D_m⁻¹
  V4 p1x, p1y, p2x, p2y;  // rest corners 1, 2 in the material frame
  V4 area;
};
ElementLanes LoadElements(const TriangleLanes& b) noexcept;
ElementLanes OneElement(const MembraneElement& e) noexcept;  // in every lane

// the corners' positions
struct CornerLanes {
  Lanes3 x0, x1, x2;
};
CornerLanes GatherCorners(const TriangleLanes& b, const double* x) noexcept;
CornerLanes OneCorners(const Eigen::Vector3d& x0, const Eigen::Vector3d& x1, const Eigen::Vector3d& x2) noexcept;

// R = [a b], 3x2 with orthonormal columns
struct RotationLanes {
  Lanes3 a, b;
};
RotationLanes GatherRotations(const TriangleLanes& b, const std::vector<Eigen::Matrix<double, 3, 2>>& rotation) noexcept;
RotationLanes OneRotation(const Eigen::Matrix<double, 3, 2>& r) noexcept;
Eigen::Matrix<double, 3, 2> Lane(const RotationLanes& r, int lane) noexcept;

// The rotation of the polar decomposition of each lane's deformation gradient, and what tells
// whether a lane has one (a collapsed triangle has not: see HasRotation)
struct PolarLanes {
  RotationLanes r;
  V4 normal_norm, l1_squared, r_squared, scale;
};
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

// The force on each corner and the geometric stiffness's scalars A g_a' σ⁺ g_b (zero unless
// `geometric`), lane by lane
struct ForceLanes {
  Lanes3 f[3];
  V4 g00, g01, g02, g11, g12, g22;
};
void Forces(const ElementLanes& e, const RotationLanes& r, const CornerLanes& c, const Eigen::Matrix3d& elasticity,
            bool geometric, ForceLanes& out) noexcept;
Eigen::Matrix3d GeometricOfLane(const ForceLanes& f, int lane) noexcept;

// A g_a' σ⁺ g_b from a co-rotated stress in Voigt form (σ11, σ22, σ12) in every lane
void GeometricFromStress(const ElementLanes& e, V4 s11, V4 s22, V4 s12, ForceLanes& out) noexcept;

}  // namespace fabric::sim::internal
