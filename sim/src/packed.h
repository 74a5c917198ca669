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

#include <cstring>

#include <Eigen/Core>

#include "fabric/sim/state.h"

#define FABRIC_INLINE [[gnu::always_inline]] inline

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
  V4() = default;  // trivial, so that memcpy may fill it; V4 x = {} is zero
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
#endif

FABRIC_INLINE V4 Load(const double* d) noexcept {
  V4 v;
  std::memcpy(&v, d, sizeof v);
  return v;
}
FABRIC_INLINE void Store(double* d, V4 v) noexcept { std::memcpy(d, &v, sizeof v); }
FABRIC_INLINE V4 Load(const Packed3& x) noexcept { return Load(x.data()); }
FABRIC_INLINE void Store(Packed3& x, V4 v) noexcept { Store(x.data(), v); }
FABRIC_INLINE double Sum(V4 v) noexcept { return (v[0] + v[1]) + (v[2] + v[3]); }

inline Packed3 Pack(const Eigen::Vector3d& v) noexcept { return Packed3(v.x(), v.y(), v.z(), 0.0); }
inline PackedBlock Pack(const Eigen::Matrix3d& m) noexcept {
  PackedBlock b;
  b.topRows<3>() = m;
  b.row(3).setZero();
  return b;
}

// B x, from B's columns
FABRIC_INLINE V4 Times(const PackedBlock& b, V4 x) noexcept {
  const double* c = b.data();
  return (Load(c) * x[0] + Load(c + 4) * x[1]) + Load(c + 8) * x[2];
}

}  // namespace fabric::sim::internal
