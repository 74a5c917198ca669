#include "membrane_lanes.h"

#include "membrane_lanes8.h"

namespace fabric::sim::internal {
namespace {

#if FABRIC_LANES8
// asked before main (the step's loops then read a constant); __builtin_cpu_init first, as
// GCC asks of a check that may run before its own initialisation
const bool kLanes8 = [] {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") != 0;
}();
#endif

// the 3-vectors x[3 v[k]..] of the four lanes, coordinate by coordinate: four loads and a
// transpose, not twelve scalar loads put together lane by lane
Lanes3 Gather(const std::array<int, 4>& v, const double* x) noexcept {
  V4 a = Load3(x + 3 * v[0]), b = Load3(x + 3 * v[1]), c = Load3(x + 3 * v[2]), d = Load3(x + 3 * v[3]);
  Transpose(a, b, c, d);
  return {a, b, c};
}

Lanes3 Splat3(const Eigen::Vector3d& v) noexcept { return {Splat(v.x()), Splat(v.y()), Splat(v.z())}; }

}  // namespace

ElementLanes LoadElements(const TriangleLanes& b) noexcept {
  return {Load(b.g1x), Load(b.g1y), Load(b.g2x), Load(b.g2y), Load(b.p1x),
          Load(b.p1y), Load(b.p2x), Load(b.p2y), Load(b.area)};
}

ElementLanes OneElement(const MembraneElement& e) noexcept {
  return {Splat(e.dm_inv(0, 0)), Splat(e.dm_inv(0, 1)), Splat(e.dm_inv(1, 0)), Splat(e.dm_inv(1, 1)), Splat(e.p1.x()),
          Splat(e.p1.y()),       Splat(e.p2.x()),       Splat(e.p2.y()),       Splat(e.area)};
}

CornerLanes GatherCorners(const TriangleLanes& b, const double* x) noexcept {
  return {Gather(b.v[0], x), Gather(b.v[1], x), Gather(b.v[2], x)};
}

CornerLanes OneCorners(const Eigen::Vector3d& x0, const Eigen::Vector3d& x1, const Eigen::Vector3d& x2) noexcept {
  return {Splat3(x0), Splat3(x1), Splat3(x2)};
}

// A triangle's R is column-major, (a, b) in six consecutive doubles: its first four, (ax ay az
// bx), are one load and a transpose for the four lanes; (by bz) are a pair each.
RotationLanes GatherRotations(const TriangleLanes& b, const std::vector<Eigen::Matrix<double, 3, 2>>& rotation) noexcept {
  const double* r[4] = {rotation[b.t[0]].data(), rotation[b.t[1]].data(), rotation[b.t[2]].data(),
                        rotation[b.t[3]].data()};
  V4 ax = Load(r[0]), ay = Load(r[1]), az = Load(r[2]), bx = Load(r[3]);
  Transpose(ax, ay, az, bx);
#if defined(__AVX__)
  const __m256d yz02 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(r[0] + 4)), _mm_loadu_pd(r[2] + 4), 1);
  const __m256d yz13 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(r[1] + 4)), _mm_loadu_pd(r[3] + 4), 1);
  const V4 by = _mm256_unpacklo_pd(yz02, yz13), bz = _mm256_unpackhi_pd(yz02, yz13);  // (y0 y1 y2 y3), (z0 z1 z2 z3)
#else
  const V4 by{r[0][4], r[1][4], r[2][4], r[3][4]}, bz{r[0][5], r[1][5], r[2][5], r[3][5]};
#endif
  return {{ax, ay, az}, {bx, by, bz}};
}

RotationLanes OneRotation(const Eigen::Matrix<double, 3, 2>& r) noexcept {
  return {Splat3(r.col(0)), Splat3(r.col(1))};
}

Eigen::Matrix<double, 3, 2> Lane(const RotationLanes& r, int lane) noexcept {
  Eigen::Matrix<double, 3, 2> m;
  m << Lane(r.a, lane), Lane(r.b, lane);
  return m;
}

bool Lanes8Available() noexcept {
#if FABRIC_LANES8
  return kLanes8;
#else
  return false;
#endif
}

PolarLanes Polar(const ElementLanes& e, const CornerLanes& c) noexcept { return PolarOf(e, c); }

// GatherRotations backwards: each lane's (ax ay az bx) from a transpose, (by bz) from a pair
void StoreRotations(const TriangleLanes& b, const PolarLanes& p,
                    const std::vector<Eigen::Matrix<double, 3, 2>>& fallback,
                    std::vector<Eigen::Matrix<double, 3, 2>>& rotation) noexcept {
  V4 first[4] = {p.r.a.x, p.r.a.y, p.r.a.z, p.r.b.x};
  Transpose(first[0], first[1], first[2], first[3]);
  double last[4][2];
  for (int lane = 0; lane < 4; ++lane) last[lane][0] = p.r.b.y[lane], last[lane][1] = p.r.b.z[lane];
  for (int lane = 0; lane < b.count; ++lane) {
    const int t = b.t[lane];
    if (HasRotation(p, lane)) {
      double* r = rotation[t].data();
      Store(r, first[lane]);
      r[4] = last[lane][0], r[5] = last[lane][1];
    } else if (&fallback != &rotation) {
      rotation[t] = fallback[t];
    }
  }
}

V4 Energies(const ElementLanes& e, const RotationLanes& r, const CornerLanes& c, const Eigen::Matrix3d& elasticity) noexcept {
  return EnergiesOf(e, r, c, elasticity);
}

V4 EnergiesAndStress(const ElementLanes& e, const RotationLanes& r, const CornerLanes& c,
                     const Elasticity& elasticity, double* stress) noexcept {
  StressLanes s;
  const V4 energy = EnergiesAndStressOf(e, r, c, elasticity, s);
  StoreStress(s, stress);
  return energy;
}

void ForcesFromStress(const ElementLanes& e, const RotationLanes& r, const double* stress, bool geometric,
                      ForceLanes& out) noexcept {
  ForcesFromStressOf(e, r, LoadStress(stress), geometric, out);
}

void GeometricFromStress(const ElementLanes& e, V4 s11, V4 s22, V4 s12, ForceLanes& out) noexcept {
  GeometricFromStressOf(e, s11, s22, s12, out);
}

void Forces(const ElementLanes& e, const RotationLanes& r, const CornerLanes& c, const Eigen::Matrix3d& elasticity,
            bool geometric, ForceLanes& out) noexcept {
  ForcesOf(e, r, c, elasticity, geometric, out);
}

Eigen::Matrix3d GeometricOfLane(const ForceLanes& f, int lane) noexcept {
  Eigen::Matrix3d m;
  m << f.g00[lane], f.g01[lane], f.g02[lane], f.g01[lane], f.g11[lane], f.g12[lane], f.g02[lane], f.g12[lane],
      f.g22[lane];
  return m;
}

void PolarPair(const ElementLanes (&e)[2], const CornerLanes (&c)[2], PolarLanes (&out)[2]) noexcept {
  if constexpr (kBuiltLanes8) {
    if (Lanes8Available()) return PolarPair8(e, c, out);
  }
  for (int m = 0; m < 2; ++m) out[m] = PolarOf(e[m], c[m]);
}

void ForcesPair(const ElementLanes (&e)[2], const RotationLanes (&r)[2], const CornerLanes (&c)[2],
                const Elasticity& elasticity, bool geometric, ForceLanes (&out)[2]) noexcept {
  if constexpr (kBuiltLanes8) {
    if (Lanes8Available()) return ForcesPair8(e, r, c, elasticity, geometric, out);
  }
  for (int m = 0; m < 2; ++m) ForcesOf(e[m], r[m], c[m], elasticity, geometric, out[m]);
}

void EnergiesAndStressPair(const ElementLanes (&e)[2], const RotationLanes (&r)[2], const CornerLanes (&c)[2],
                           const Elasticity& elasticity, V4 (&out)[2], double* const (&stress)[2]) noexcept {
  if constexpr (kBuiltLanes8) {
    if (Lanes8Available()) return EnergiesAndStressPair8(e, r, c, elasticity, out, stress);
  }
  for (int m = 0; m < 2; ++m) out[m] = EnergiesAndStress(e[m], r[m], c[m], elasticity, stress[m]);
}

void ForcesFromStressPair(const ElementLanes (&e)[2], const RotationLanes (&r)[2], const double* const (&stress)[2],
                          bool geometric, ForceLanes (&out)[2]) noexcept {
  if constexpr (kBuiltLanes8) {
    if (Lanes8Available()) return ForcesFromStressPair8(e, r, stress, geometric, out);
  }
  for (int m = 0; m < 2; ++m) ForcesFromStress(e[m], r[m], stress[m], geometric, out[m]);
}

}  // namespace fabric::sim::internal
