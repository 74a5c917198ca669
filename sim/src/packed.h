// Four doubles in one register, for the packed layout of State (a vertex as (x, y, z, 0), a
// 3x3 block as three such columns): GCC's vector extension, one instruction per operation with
// AVX (two SSE2 instructions without). Private to sim.
//
// Every helper is forced inline: the kernels that use them are chains of short products, and a
// call per product (what the compiler chose for Eigen's 4-vectors inside the SSOR sweeps) cost
// more than the products. (Without AVX, GCC would warn that a 32-byte vector argument changes
// the ABI: these functions never cross a library boundary, and sim/CMakeLists.txt turns the
// warning off.)
#pragma once

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include <Eigen/Core>

#include "fabric/sim/state.h"

#define FABRIC_INLINE [[gnu::always_inline]] inline
// the same for a lambda, written after its parameter list
#define FABRIC_INLINE_LAMBDA __attribute__((always_inline))

namespace fabric::sim::internal {

#if defined(__AVX__)
typedef double V4 __attribute__((vector_size(32)));
#else
// Without AVX (FABRIC_ARCH=x86-64): two SSE2 halves. With GCC's own lowering of a 32-byte
// vector the 32² update took 410 µs against the scalar code's 290; with these halves 290, but
// the sweeps are still slower than the scalar ones were (32²: PCG 740-940 µs against 570-600).
typedef double V2 __attribute__((vector_size(16)));
struct V4 {
  V2 lo, hi;
  V4() = default;  // trivial; V4 x = {} is zero
  constexpr V4(double a, double b, double c, double d) : lo{a, b}, hi{c, d} {}
  constexpr V4(V2 l, V2 h) : lo(l), hi(h) {}
  FABRIC_INLINE double operator[](int i) const noexcept { return i < 2 ? lo[i] : hi[i - 2]; }
  FABRIC_INLINE V4& operator+=(V4 o) noexcept { lo += o.lo, hi += o.hi; return *this; }
  FABRIC_INLINE V4& operator-=(V4 o) noexcept { lo -= o.lo, hi -= o.hi; return *this; }
};
FABRIC_INLINE V4 operator+(V4 a, V4 b) noexcept { return V4(a.lo + b.lo, a.hi + b.hi); }
FABRIC_INLINE V4 operator-(V4 a, V4 b) noexcept { return V4(a.lo - b.lo, a.hi - b.hi); }
FABRIC_INLINE V4 operator*(V4 a, V4 b) noexcept { return V4(a.lo * b.lo, a.hi * b.hi); }
FABRIC_INLINE V4 operator*(double s, V4 a) noexcept {
  const V2 b = {s, s};
  return V4(b * a.lo, b * a.hi);
}
FABRIC_INLINE V4 operator*(V4 a, double s) noexcept { return s * a; }
FABRIC_INLINE V4 operator/(V4 a, V4 b) noexcept { return V4(a.lo / b.lo, a.hi / b.hi); }
#endif

FABRIC_INLINE V4 Splat(double s) noexcept { return V4{s, s, s, s}; }
// lane k of v in every lane
template <int k>
FABRIC_INLINE V4 Broadcast(V4 v) noexcept {
#if defined(__AVX2__)
  return _mm256_permute4x64_pd(v, k * 0x55);
#else
  return Splat(v[k]);
#endif
}

// lane by lane square root, max and min (where a lane of an argument is NaN, max and min
// return b's)
#if defined(__AVX__)
FABRIC_INLINE V4 Sqrt(V4 a) noexcept { return _mm256_sqrt_pd(a); }
FABRIC_INLINE V4 Max(V4 a, V4 b) noexcept { return _mm256_max_pd(a, b); }
FABRIC_INLINE V4 Min(V4 a, V4 b) noexcept { return _mm256_min_pd(a, b); }
#else
FABRIC_INLINE V4 Sqrt(V4 a) noexcept { return V4(_mm_sqrt_pd(a.lo), _mm_sqrt_pd(a.hi)); }
FABRIC_INLINE V4 Max(V4 a, V4 b) noexcept { return V4(_mm_max_pd(a.lo, b.lo), _mm_max_pd(a.hi, b.hi)); }
FABRIC_INLINE V4 Min(V4 a, V4 b) noexcept { return V4(_mm_min_pd(a.lo, b.lo), _mm_min_pd(a.hi, b.hi)); }
#endif

// a * b + c in one rounding where the machine has FMA. (GCC's tuning for AMD cores keeps a sum
// that runs through a loop as separate multiplies and adds, to keep the adds' shorter latency
// on its chain; the sweeps' bending sums want the fewer instructions.)
FABRIC_INLINE V4 MultiplyAdd(V4 a, V4 b, V4 c) noexcept {
#if defined(__FMA__)
  return _mm256_fmadd_pd(a, b, c);
#else
  return a * b + c;
#endif
}
// a * b - c, rounded once where the target has FMA
FABRIC_INLINE V4 MultiplySub(V4 a, V4 b, V4 c) noexcept {
#if defined(__FMA__)
  return _mm256_fmsub_pd(a, b, c);
#else
  return a * b - c;
#endif
}

// Loads and stores through a vector type of double's alignment and alias set. (A memcpy is
// a character access to the compiler: it may alias anything, so after each store the sweeps
// reloaded every pointer and index they held, from the stack.)
typedef double V2Unaligned __attribute__((vector_size(16), aligned(8)));
#if defined(__AVX__)
typedef double V4Unaligned __attribute__((vector_size(32), aligned(8)));
FABRIC_INLINE V4 Load(const double* d) noexcept { return *reinterpret_cast<const V4Unaligned*>(d); }
FABRIC_INLINE void Store(double* d, V4 v) noexcept { *reinterpret_cast<V4Unaligned*>(d) = v; }
#else
FABRIC_INLINE V4 Load(const double* d) noexcept {
  return V4(*reinterpret_cast<const V2Unaligned*>(d), *reinterpret_cast<const V2Unaligned*>(d + 2));
}
FABRIC_INLINE void Store(double* d, V4 v) noexcept {
  *reinterpret_cast<V2Unaligned*>(d) = v.lo;
  *reinterpret_cast<V2Unaligned*>(d + 2) = v.hi;
}
#endif
// a 3-vector of an Eigen vector as (x, y, z, 0), with no read past its third double
FABRIC_INLINE V4 Load3(const double* d) noexcept {
#if defined(__AVX__)
  return _mm256_maskload_pd(d, _mm256_setr_epi64x(-1, -1, -1, 0));
#else
  return V4(*reinterpret_cast<const V2Unaligned*>(d), _mm_load_sd(d + 2));
#endif
}
// the first three lanes into a 3-vector of an Eigen vector, with no write past its third double
// (two plain stores: a masked store is slow on some AMD cores)
FABRIC_INLINE void Store3(double* d, V4 v) noexcept {
#if defined(__AVX__)
  *reinterpret_cast<V2Unaligned*>(d) = _mm256_castpd256_pd128(v);
  _mm_store_sd(d + 2, _mm256_extractf128_pd(v, 1));
#else
  *reinterpret_cast<V2Unaligned*>(d) = v.lo;
  _mm_store_sd(d + 2, v.hi);
#endif
}
// the four lanes as floats (the paired sweeps' blocks, sim/src/pcg_paired.cc)
FABRIC_INLINE void StoreFloats(float* f, V4 v) noexcept {
#if defined(__AVX__)
  _mm_storeu_ps(f, _mm256_cvtpd_ps(v));
#else
  for (int k = 0; k < 4; ++k) f[k] = static_cast<float>(v[k]);
#endif
}
// v with its last lane zero
FABRIC_INLINE V4 ZeroLast(V4 v) noexcept {
#if defined(__AVX__)
  return _mm256_blend_pd(v, _mm256_setzero_pd(), 0x8);
#else
  return V4{v[0], v[1], v[2], 0.0};
#endif
}
FABRIC_INLINE V4 Load(const Packed3& x) noexcept { return Load(x.data()); }
FABRIC_INLINE void Store(Packed3& x, V4 v) noexcept { Store(x.data(), v); }
FABRIC_INLINE double Sum(V4 v) noexcept { return (v[0] + v[1]) + (v[2] + v[3]); }

// (Σ a, Σ b, Σ c, 0): the lane sums of three registers at once (with AVX two horizontal adds,
// two lane swaps and an add, where three Sum() calls and a gather took about 20 instructions)
FABRIC_INLINE V4 Sums(V4 a, V4 b, V4 c) noexcept {
#if defined(__AVX__)
  const __m256d ab = _mm256_hadd_pd(a, b), cc = _mm256_hadd_pd(c, c);  // (a01, b01, a23, b23), (c01, c01, c23, c23)
  const __m256d sum = _mm256_add_pd(_mm256_permute2f128_pd(ab, cc, 0x20), _mm256_permute2f128_pd(ab, cc, 0x31));
  return _mm256_blend_pd(sum, _mm256_setzero_pd(), 0x8);
#else
  return V4{Sum(a), Sum(b), Sum(c), 0.0};
#endif
}

// The 4x4 transpose of the rows a, b, c, d: afterwards a holds their first lanes, b their
// second, and so on (a lane batch's corners or rotations, loaded vertex by vertex, into
// coordinate by coordinate, and back)
FABRIC_INLINE void Transpose(V4& a, V4& b, V4& c, V4& d) noexcept {
#if defined(__AVX__)
  const __m256d ab0 = _mm256_unpacklo_pd(a, b), ab1 = _mm256_unpackhi_pd(a, b);  // (a0 b0 a2 b2), (a1 b1 a3 b3)
  const __m256d cd0 = _mm256_unpacklo_pd(c, d), cd1 = _mm256_unpackhi_pd(c, d);
  a = _mm256_permute2f128_pd(ab0, cd0, 0x20);  // (a0 b0 c0 d0)
  b = _mm256_permute2f128_pd(ab1, cd1, 0x20);
  c = _mm256_permute2f128_pd(ab0, cd0, 0x31);
  d = _mm256_permute2f128_pd(ab1, cd1, 0x31);
#else
  const V4 r[4] = {a, b, c, d};
  a = V4{r[0][0], r[1][0], r[2][0], r[3][0]};
  b = V4{r[0][1], r[1][1], r[2][1], r[3][1]};
  c = V4{r[0][2], r[1][2], r[2][2], r[3][2]};
  d = V4{r[0][3], r[1][3], r[2][3], r[3][3]};
#endif
}

inline Packed3 Pack(const Eigen::Vector3d& v) noexcept { return Packed3(v.x(), v.y(), v.z(), 0.0); }
inline PackedBlock Pack(const Eigen::Matrix3d& m) noexcept {
  PackedBlock b;
  b.topRows<3>() = m;
  b.row(3).setZero();
  return b;
}

// B x, from B's columns; x a V4, or a pointer to its three coordinates in memory
template <typename X>
FABRIC_INLINE V4 Times(const PackedBlock& b, const X& x) noexcept {
  const double* c = b.data();
  return (Load(c) * x[0] + Load(c + 4) * x[1]) + Load(c + 8) * x[2];
}

}  // namespace fabric::sim::internal
