// The membrane's per-triangle arithmetic, written once for any register of doubles V that holds
// one triangle per lane: V4 (four triangles, packed.h) everywhere, and an 8-lane AVX-512
// register where the target has one (membrane_lanes8.cc, two batches of four at once). Each
// kernel does the same operations in the same order whatever V is, and every operation is
// lane by lane and correctly rounded, so a triangle's results are the same to the bit in every
// width. V's splat, square root, max, min and fused multiply-adds come from LaneOps<V>: the
// multiply-adds are fused here by hand, not by the compiler, which fuses differently in code of
// different widths (the files of these kernels are built without its fusing:
// sim/CMakeLists.txt). Private to sim.
#pragma once

#include "packed.h"

namespace fabric::sim::internal {

template <typename V>
struct LaneOps;
template <>
struct LaneOps<V4> {
  FABRIC_INLINE static V4 Splat(double s) noexcept { return internal::Splat(s); }
  FABRIC_INLINE static V4 Sqrt(V4 a) noexcept { return internal::Sqrt(a); }
  FABRIC_INLINE static V4 Max(V4 a, V4 b) noexcept { return internal::Max(a, b); }
  FABRIC_INLINE static V4 Min(V4 a, V4 b) noexcept { return internal::Min(a, b); }
  FABRIC_INLINE static V4 MultiplyAdd(V4 a, V4 b, V4 c) noexcept { return internal::MultiplyAdd(a, b, c); }
  FABRIC_INLINE static V4 MultiplySub(V4 a, V4 b, V4 c) noexcept { return internal::MultiplySub(a, b, c); }
};
template <typename V>
FABRIC_INLINE V SplatAs(double s) noexcept {
  return LaneOps<V>::Splat(s);
}
// a b + c and a b - c, rounded once
template <typename V>
FABRIC_INLINE V Fma(V a, V b, V c) noexcept {
  return LaneOps<V>::MultiplyAdd(a, b, c);
}
template <typename V>
FABRIC_INLINE V Fms(V a, V b, V c) noexcept {
  return LaneOps<V>::MultiplySub(a, b, c);
}

// a 3-vector in each lane
template <typename V>
struct Lanes3Of {
  V x, y, z;
};
template <typename V>
FABRIC_INLINE Lanes3Of<V> operator-(const Lanes3Of<V>& a, const Lanes3Of<V>& b) noexcept {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <typename V>
FABRIC_INLINE Lanes3Of<V> operator+(const Lanes3Of<V>& a, const Lanes3Of<V>& b) noexcept {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <typename V>
FABRIC_INLINE Lanes3Of<V> operator*(V s, const Lanes3Of<V>& a) noexcept {
  return {s * a.x, s * a.y, s * a.z};
}
// s a + t b
template <typename V>
FABRIC_INLINE Lanes3Of<V> Combine(V s, const Lanes3Of<V>& a, V t, const Lanes3Of<V>& b) noexcept {
  return {Fma(t, b.x, s * a.x), Fma(t, b.y, s * a.y), Fma(t, b.z, s * a.z)};
}
template <typename V>
FABRIC_INLINE V Dot(const Lanes3Of<V>& a, const Lanes3Of<V>& b) noexcept {
  return Fma(a.z, b.z, Fma(a.y, b.y, a.x * b.x));
}
template <typename V>
FABRIC_INLINE Lanes3Of<V> Cross(const Lanes3Of<V>& a, const Lanes3Of<V>& b) noexcept {
  return {Fms(a.y, b.z, a.z * b.y), Fms(a.z, b.x, a.x * b.z), Fms(a.x, b.y, a.y * b.x)};
}

// the rest data of the lanes' triangles (TriangleLanes)
template <typename V>
struct ElementLanesOf {
  V g1x, g1y, g2x, g2y;  // the rows g1, g2 of D_m⁻¹
  V p1x, p1y, p2x, p2y;  // rest corners 1, 2 in the material frame
  V area;
};

// the corners' positions
template <typename V>
struct CornerLanesOf {
  Lanes3Of<V> x0, x1, x2;
};

// R = [a b], 3x2 with orthonormal columns
template <typename V>
struct RotationLanesOf {
  Lanes3Of<V> a, b;
};

// The rotation of the polar decomposition of each lane's deformation gradient, and what tells
// whether a lane has one (a collapsed triangle has not: HasRotation in membrane_lanes.h)
template <typename V>
struct PolarLanesOf {
  RotationLanesOf<V> r;
  V normal_norm, l1_squared, r_squared, scale;
};

// The force on each corner and the geometric stiffness's scalars A g_a' σ⁺ g_b, lane by lane
template <typename V>
struct ForceLanesOf {
  Lanes3Of<V> f[3];
  V g00, g01, g02, g11, g12, g22;
};

// The 3x3 elasticity C (Voigt) as nine plain doubles, read as c(row, column) like the
// Eigen::Matrix3d of the Model; the kernels take either
struct Elasticity {
  double c[3][3];
  FABRIC_INLINE double operator()(int row, int column) const noexcept { return c[row][column]; }
};
template <typename M>
Elasticity ElasticityOf(const M& m) noexcept {
  Elasticity e;
  for (int row = 0; row < 3; ++row) {
    for (int column = 0; column < 3; ++column) e.c[row][column] = m(row, column);
  }
  return e;
}

// the local displacements u_k = R'(x_k - x_0) - p_k of corners 1 and 2 (u_0 = 0), and the strain
// ε = B u in Voigt form (ε11, ε22, 2 ε12)
template <typename V>
struct StrainLanesOf {
  V e11, e22, e12;
};
template <typename V>
FABRIC_INLINE StrainLanesOf<V> StrainOf(const ElementLanesOf<V>& e, const RotationLanesOf<V>& r,
                                        const CornerLanesOf<V>& c) noexcept {
  const Lanes3Of<V> d1 = c.x1 - c.x0, d2 = c.x2 - c.x0;
  const V u1x = Dot(r.a, d1) - e.p1x, u1y = Dot(r.b, d1) - e.p1y;
  const V u2x = Dot(r.a, d2) - e.p2x, u2y = Dot(r.b, d2) - e.p2y;
  return {Fma(e.g2x, u2x, e.g1x * u1x), Fma(e.g2y, u2y, e.g1y * u1y),
          Fma(e.g1x, u1y, e.g1y * u1x) + Fma(e.g2x, u2y, e.g2y * u2x)};
}

// σ = C ε
template <typename V>
struct StressLanesOf {
  V s11, s22, s12;
};
template <typename V, typename C>
FABRIC_INLINE StressLanesOf<V> StressOf(const StrainLanesOf<V>& e, const C& c) noexcept {
  auto row = [&](int r) FABRIC_INLINE_LAMBDA {
    return Fma(SplatAs<V>(c(r, 2)), e.e12, Fma(SplatAs<V>(c(r, 1)), e.e22, SplatAs<V>(c(r, 0)) * e.e11));
  };
  return {row(0), row(1), row(2)};
}

template <typename V>
FABRIC_INLINE PolarLanesOf<V> PolarOf(const ElementLanesOf<V>& e, const CornerLanesOf<V>& c) noexcept {
  // In the orthonormal basis a = d1 / l1, b = (n x d1) / (|n| l1) of the deformed triangle's
  // plane, [d1 d2] = [a b] D with D = [[l1, d1.d2 / l1], [0, |n| / l1]], so F = [a b] D Dm^-1.
  // The polar rotation of the 2x2 matrix D Dm^-1 is closed form and does not change when the
  // matrix is scaled: it is taken from l1 D Dm^-1, which needs no division, and every length
  // is divided out at the end by one reciprocal.
  const Lanes3Of<V> d1 = c.x1 - c.x0, d2 = c.x2 - c.x0;
  const Lanes3Of<V> normal = Cross(d1, d2);
  const V l1_squared = Dot(d1, d1), nn = LaneOps<V>::Sqrt(Dot(normal, normal)), d12 = Dot(d1, d2);
  // f = [[l1², d1.d2], [0, |n|]] Dm⁻¹, whose rows of Dm⁻¹ are g1 and g2
  const V f00 = Fma(d12, e.g2x, l1_squared * e.g1x), f01 = Fma(d12, e.g2y, l1_squared * e.g1y);
  const V f10 = nn * e.g2x, f11 = nn * e.g2y;
  const V cosine = f00 + f11, sine = f10 - f01;
  const V r_squared = Fma(sine, sine, cosine * cosine);
  // R = [a b] [[c, -s], [s, c]] / r = [|n| d1, n x d1] [[c, -s], [s, c]] / (l1 |n| r)
  const V scale = SplatAs<V>(1.0) / LaneOps<V>::Sqrt(l1_squared * (nn * nn) * r_squared);
  const Lanes3Of<V> w0 = nn * d1, w1 = Cross(normal, d1);
  const V cs = cosine * scale, sn = sine * scale;
  return {{Combine(cs, w0, sn, w1), Combine(cs, w1, SplatAs<V>(0.0) - sn, w0)}, nn, l1_squared, r_squared, scale};
}

// ½ A ε'σ, the membrane energy of each lane under the rotation r, and its stress σ
template <typename V, typename C>
FABRIC_INLINE V EnergiesAndStressOf(const ElementLanesOf<V>& e, const RotationLanesOf<V>& r, const CornerLanesOf<V>& c,
                                    const C& elasticity, StressLanesOf<V>& s) noexcept {
  // ½ u' K u with K = A B' C B is ½ A ε' C ε
  const StrainLanesOf<V> strain = StrainOf(e, r, c);
  s = StressOf(strain, elasticity);
  return SplatAs<V>(0.5) * e.area * Fma(strain.e12, s.s12, Fma(strain.e22, s.s22, strain.e11 * s.s11));
}
template <typename V, typename C>
FABRIC_INLINE V EnergiesOf(const ElementLanesOf<V>& e, const RotationLanesOf<V>& r, const CornerLanesOf<V>& c,
                           const C& elasticity) noexcept {
  StressLanesOf<V> s;
  return EnergiesAndStressOf(e, r, c, elasticity, s);
}

template <typename V>
FABRIC_INLINE void GeometricFromStressOf(const ElementLanesOf<V>& e, V s11, V s22, V s12,
                                         ForceLanesOf<V>& out) noexcept {
  // tensile part of the 2x2 stress, its eigenvalues λ1 >= λ2 clamped at zero: σ⁺ = σ when
  // λ2 >= 0, 0 when λ1 <= 0, and λ1 times the projector onto λ1's eigenvector, λ1 (σ - λ2 I) /
  // (λ1 - λ2), when they differ in sign. All three are s (σ - q I) with p = max(λ1, 0),
  // q = min(λ2, 0) and s = p / (p - q) (0 for a zero stress): one formula of min, max and a
  // division, the same in every lane, where the sign pattern changes from triangle to triangle.
  const V zero = SplatAs<V>(0.0);
  const V mean = SplatAs<V>(0.5) * (s11 + s22), half_gap = SplatAs<V>(0.5) * (s11 - s22);
  const V d = LaneOps<V>::Sqrt(Fma(s12, s12, half_gap * half_gap));
  const V p = LaneOps<V>::Max(mean + d, zero), q = LaneOps<V>::Min(mean - d, zero);
  const V s = p / LaneOps<V>::Max(p - q, SplatAs<V>(1e-300));
  const V t11 = s * (s11 - q), t22 = s * (s22 - q), t12 = s * s12;
  // A g_a' σ⁺ g_b for the shape gradients g_1, g_2 and g_0 = -(g_1 + g_2): three products give
  // the other three entries
  const V sg1x = Fma(t12, e.g1y, t11 * e.g1x), sg1y = Fma(t22, e.g1y, t12 * e.g1x);
  const V sg2x = Fma(t12, e.g2y, t11 * e.g2x), sg2y = Fma(t22, e.g2y, t12 * e.g2x);
  const V m11 = Fma(e.g1y, sg1y, e.g1x * sg1x), m12 = Fma(e.g1y, sg2y, e.g1x * sg2x);
  const V m22 = Fma(e.g2y, sg2y, e.g2x * sg2x);
  out.g11 = e.area * m11, out.g12 = e.area * m12, out.g22 = e.area * m22;
  out.g01 = e.area * (zero - (m11 + m12)), out.g02 = e.area * (zero - (m12 + m22));
  out.g00 = e.area * Fma(SplatAs<V>(2.0), m12, m11 + m22);
}

// the forces and geometric stiffness from the lanes' stress σ (ForcesOf's second half)
template <typename V>
FABRIC_INLINE void ForcesFromStressOf(const ElementLanesOf<V>& e, const RotationLanesOf<V>& r,
                                      const StressLanesOf<V>& s, bool geometric, ForceLanesOf<V>& out) noexcept {
  // f_k = -A R B_k' σ with B_k' σ = (g_k,x σ11 + g_k,y σ12, g_k,y σ22 + g_k,x σ12)
  const V zero = SplatAs<V>(0.0);
  const V gx[3] = {zero - (e.g1x + e.g2x), e.g1x, e.g2x};
  const V gy[3] = {zero - (e.g1y + e.g2y), e.g1y, e.g2y};
  const V minus_area = zero - e.area;
  for (int k = 0; k < 3; ++k) {
    const V lx = minus_area * Fma(gy[k], s.s12, gx[k] * s.s11), ly = minus_area * Fma(gx[k], s.s12, gy[k] * s.s22);
    out.f[k] = Combine(lx, r.a, ly, r.b);
  }
  if (geometric) {
    GeometricFromStressOf(e, s.s11, s.s22, s.s12, out);
  } else {
    out.g00 = out.g01 = out.g02 = out.g11 = out.g12 = out.g22 = zero;
  }
}
template <typename V, typename C>
FABRIC_INLINE void ForcesOf(const ElementLanesOf<V>& e, const RotationLanesOf<V>& r, const CornerLanesOf<V>& c,
                            const C& elasticity, bool geometric, ForceLanesOf<V>& out) noexcept {
  ForcesFromStressOf(e, r, StressOf(StrainOf(e, r, c), elasticity), geometric, out);
}

}  // namespace fabric::sim::internal
