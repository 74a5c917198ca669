// Built with AVX-512 (sim/CMakeLists.txt). Nothing here calls Eigen or the standard library:
// an inline function of theirs compiled in this file could be the one the linker keeps for the
// whole program, and it would then hold AVX-512 instructions.
#include "membrane_lanes8.h"

#if FABRIC_LANES8

#include <immintrin.h>

namespace fabric::sim::internal {
namespace {

typedef double V8 __attribute__((vector_size(64)));

// (GCC's vector shuffles, not the intrinsics: GCC 12's insert and extract, like its unmasked
// arithmetic, start from an undefined register, which it then warns about)
FABRIC_INLINE V8 Join(V4 low, V4 high) noexcept { return __builtin_shufflevector(low, high, 0, 1, 2, 3, 4, 5, 6, 7); }
FABRIC_INLINE V4 Low(V8 v) noexcept { return __builtin_shufflevector(v, v, 0, 1, 2, 3); }
FABRIC_INLINE V4 High(V8 v) noexcept { return __builtin_shufflevector(v, v, 4, 5, 6, 7); }

FABRIC_INLINE Lanes3Of<V8> Join(const Lanes3& a, const Lanes3& b) noexcept {
  return {Join(a.x, b.x), Join(a.y, b.y), Join(a.z, b.z)};
}
FABRIC_INLINE Lanes3 Low(const Lanes3Of<V8>& a) noexcept { return {Low(a.x), Low(a.y), Low(a.z)}; }
FABRIC_INLINE Lanes3 High(const Lanes3Of<V8>& a) noexcept { return {High(a.x), High(a.y), High(a.z)}; }

ElementLanesOf<V8> Join(const ElementLanes (&e)[2]) noexcept {
  return {Join(e[0].g1x, e[1].g1x), Join(e[0].g1y, e[1].g1y), Join(e[0].g2x, e[1].g2x),
          Join(e[0].g2y, e[1].g2y), Join(e[0].p1x, e[1].p1x), Join(e[0].p1y, e[1].p1y),
          Join(e[0].p2x, e[1].p2x), Join(e[0].p2y, e[1].p2y), Join(e[0].area, e[1].area)};
}
CornerLanesOf<V8> Join(const CornerLanes (&c)[2]) noexcept {
  return {Join(c[0].x0, c[1].x0), Join(c[0].x1, c[1].x1), Join(c[0].x2, c[1].x2)};
}
RotationLanesOf<V8> Join(const RotationLanes (&r)[2]) noexcept { return {Join(r[0].a, r[1].a), Join(r[0].b, r[1].b)}; }
void Split(const ForceLanesOf<V8>& f, ForceLanes (&out)[2]) noexcept {
  for (int k = 0; k < 3; ++k) out[0].f[k] = Low(f.f[k]), out[1].f[k] = High(f.f[k]);
  out[0].g00 = Low(f.g00), out[0].g01 = Low(f.g01), out[0].g02 = Low(f.g02);
  out[0].g11 = Low(f.g11), out[0].g12 = Low(f.g12), out[0].g22 = Low(f.g22);
  out[1].g00 = High(f.g00), out[1].g01 = High(f.g01), out[1].g02 = High(f.g02);
  out[1].g11 = High(f.g11), out[1].g12 = High(f.g12), out[1].g22 = High(f.g22);
}

}  // namespace

template <>
struct LaneOps<V8> {
  FABRIC_INLINE static V8 Splat(double s) noexcept { return _mm512_set1_pd(s); }
  // the masked forms with every lane set, as in Join; Max and Min have the four-lane ones'
  // semantics (where a lane of a is NaN, b's)
  FABRIC_INLINE static V8 Sqrt(V8 a) noexcept { return _mm512_mask_sqrt_pd(a, 0xFF, a); }
  FABRIC_INLINE static V8 Max(V8 a, V8 b) noexcept { return _mm512_mask_max_pd(a, 0xFF, a, b); }
  FABRIC_INLINE static V8 Min(V8 a, V8 b) noexcept { return _mm512_mask_min_pd(a, 0xFF, a, b); }
  FABRIC_INLINE static V8 MultiplyAdd(V8 a, V8 b, V8 c) noexcept { return _mm512_mask_fmadd_pd(a, 0xFF, b, c); }
  FABRIC_INLINE static V8 MultiplySub(V8 a, V8 b, V8 c) noexcept { return _mm512_mask_fmsub_pd(a, 0xFF, b, c); }
};

void PolarPair8(const ElementLanes (&e)[2], const CornerLanes (&c)[2], PolarLanes (&out)[2]) noexcept {
  const PolarLanesOf<V8> p = PolarOf(Join(e), Join(c));
  out[0] = {{Low(p.r.a), Low(p.r.b)}, Low(p.normal_norm), Low(p.l1_squared), Low(p.r_squared), Low(p.scale)};
  out[1] = {{High(p.r.a), High(p.r.b)}, High(p.normal_norm), High(p.l1_squared), High(p.r_squared), High(p.scale)};
}

void ForcesPair8(const ElementLanes (&e)[2], const RotationLanes (&r)[2], const CornerLanes (&c)[2],
                const Elasticity& elasticity, bool geometric, ForceLanes (&out)[2]) noexcept {
  ForceLanesOf<V8> f;
  ForcesOf(Join(e), Join(r), Join(c), elasticity, geometric, f);
  Split(f, out);
}

void EnergiesAndStressPair8(const ElementLanes (&e)[2], const RotationLanes (&r)[2], const CornerLanes (&c)[2],
                           const Elasticity& elasticity, V4 (&out)[2], double* const (&stress)[2]) noexcept {
  StressLanesOf<V8> s;
  const V8 energy = EnergiesAndStressOf(Join(e), Join(r), Join(c), elasticity, s);
  out[0] = Low(energy), out[1] = High(energy);
  StoreStress({Low(s.s11), Low(s.s22), Low(s.s12)}, stress[0]);
  StoreStress({High(s.s11), High(s.s22), High(s.s12)}, stress[1]);
}

void ForcesFromStressPair8(const ElementLanes (&e)[2], const RotationLanes (&r)[2], const double* const (&stress)[2],
                          bool geometric, ForceLanes (&out)[2]) noexcept {
  const StressLanes s0 = LoadStress(stress[0]), s1 = LoadStress(stress[1]);
  const StressLanesOf<V8> s{Join(s0.s11, s1.s11), Join(s0.s22, s1.s22), Join(s0.s12, s1.s12)};
  ForceLanesOf<V8> f;
  ForcesFromStressOf(Join(e), Join(r), s, geometric, f);
  Split(f, out);
}

}  // namespace fabric::sim::internal

#endif
