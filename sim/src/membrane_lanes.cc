#include "membrane_lanes.h"

namespace fabric::sim::internal {
namespace {

// the 3-vectors x[3 v[k]..] of the four lanes, coordinate by coordinate: four loads and a
// transpose, not twelve scalar loads put together lane by lane
Lanes3 Gather(const std::array<int, 4>& v, const double* x) noexcept {
  V4 a = Load3(x + 3 * v[0]), b = Load3(x + 3 * v[1]), c = Load3(x + 3 * v[2]), d = Load3(x + 3 * v[3]);
  Transpose(a, b, c, d);
  return {a, b, c};
}

Lanes3 Splat3(const Eigen::Vector3d& v) noexcept { return {Splat(v.x()), Splat(v.y()), Splat(v.z())}; }

// the local displacements u_k = R'(x_k - x_0) - p_k of corners 1 and 2 (u_0 = 0), and the strain
// ε = B u in Voigt form (ε11, ε22, 2 ε12)
struct StrainLanes {
  V4 e11, e22, e12;
};
FABRIC_INLINE StrainLanes Strain(const ElementLanes& e, const RotationLanes& r, const CornerLanes& c) noexcept {
  const Lanes3 d1 = c.x1 - c.x0, d2 = c.x2 - c.x0;
  const V4 u1x = Dot(r.a, d1) - e.p1x, u1y = Dot(r.b, d1) - e.p1y;
  const V4 u2x = Dot(r.a, d2) - e.p2x, u2y = Dot(r.b, d2) - e.p2y;
  return {e.g1x * u1x + e.g2x * u2x, e.g1y * u1y + e.g2y * u2y,
          (e.g1y * u1x + e.g1x * u1y) + (e.g2y * u2x + e.g2x * u2y)};
}

// σ = C ε
struct StressLanes {
  V4 s11, s22, s12;
};
FABRIC_INLINE StressLanes Stress(const StrainLanes& e, const Eigen::Matrix3d& c) noexcept {
  return {c(0, 0) * e.e11 + c(0, 1) * e.e22 + c(0, 2) * e.e12, c(1, 0) * e.e11 + c(1, 1) * e.e22 + c(1, 2) * e.e12,
          c(2, 0) * e.e11 + c(2, 1) * e.e22 + c(2, 2) * e.e12};
}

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

PolarLanes Polar(const ElementLanes& e, const CornerLanes& c) noexcept {
  // In the orthonormal basis a = d1 / l1, b = (n x d1) / (|n| l1) of the deformed triangle's
  // plane, [d1 d2] = [a b] D with D = [[l1, d1.d2 / l1], [0, |n| / l1]], so F = [a b] D Dm^-1.
  // The polar rotation of the 2x2 matrix D Dm^-1 is closed form and does not change when the
  // matrix is scaled: it is taken from l1 D Dm^-1, which needs no division, and every length
  // is divided out at the end by one reciprocal.
  const Lanes3 d1 = c.x1 - c.x0, d2 = c.x2 - c.x0;
  const Lanes3 normal = Cross(d1, d2);
  const V4 l1_squared = Dot(d1, d1), nn = Sqrt(Dot(normal, normal)), d12 = Dot(d1, d2);
  // f = [[l1², d1.d2], [0, |n|]] Dm⁻¹, whose rows of Dm⁻¹ are g1 and g2
  const V4 f00 = l1_squared * e.g1x + d12 * e.g2x, f01 = l1_squared * e.g1y + d12 * e.g2y;
  const V4 f10 = nn * e.g2x, f11 = nn * e.g2y;
  const V4 cosine = f00 + f11, sine = f10 - f01;
  const V4 r_squared = cosine * cosine + sine * sine;
  // R = [a b] [[c, -s], [s, c]] / r = [|n| d1, n x d1] [[c, -s], [s, c]] / (l1 |n| r)
  const V4 scale = Splat(1.0) / Sqrt(l1_squared * (nn * nn) * r_squared);
  const Lanes3 w0 = nn * d1, w1 = Cross(normal, d1);
  const V4 cs = cosine * scale, sn = sine * scale;
  return {{cs * w0 + sn * w1, cs * w1 - sn * w0}, nn, l1_squared, r_squared, scale};
}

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
  // ½ u' K u with K = A B' C B is ½ A ε' C ε
  const StrainLanes strain = Strain(e, r, c);
  const StressLanes s = Stress(strain, elasticity);
  return Splat(0.5) * e.area * (strain.e11 * s.s11 + strain.e22 * s.s22 + strain.e12 * s.s12);
}

void GeometricFromStress(const ElementLanes& e, V4 s11, V4 s22, V4 s12, ForceLanes& out) noexcept {
  // tensile part of the 2x2 stress, its eigenvalues λ1 >= λ2 clamped at zero: σ⁺ = σ when
  // λ2 >= 0, 0 when λ1 <= 0, and λ1 times the projector onto λ1's eigenvector, λ1 (σ - λ2 I) /
  // (λ1 - λ2), when they differ in sign. All three are s (σ - q I) with p = max(λ1, 0),
  // q = min(λ2, 0) and s = p / (p - q) (0 for a zero stress): one formula of min, max and a
  // division, the same in every lane, where the sign pattern changes from triangle to triangle.
  const V4 mean = Splat(0.5) * (s11 + s22), half_gap = Splat(0.5) * (s11 - s22);
  const V4 d = Sqrt(half_gap * half_gap + s12 * s12);
  const V4 p = Max(mean + d, Splat(0.0)), q = Min(mean - d, Splat(0.0));
  const V4 s = p / Max(p - q, Splat(1e-300));
  const V4 t11 = s * (s11 - q), t22 = s * (s22 - q), t12 = s * s12;
  // A g_a' σ⁺ g_b for the shape gradients g_1, g_2 and g_0 = -(g_1 + g_2): three products give
  // the other three entries
  const V4 sg1x = t11 * e.g1x + t12 * e.g1y, sg1y = t12 * e.g1x + t22 * e.g1y;
  const V4 sg2x = t11 * e.g2x + t12 * e.g2y, sg2y = t12 * e.g2x + t22 * e.g2y;
  const V4 m11 = e.g1x * sg1x + e.g1y * sg1y, m12 = e.g1x * sg2x + e.g1y * sg2y, m22 = e.g2x * sg2x + e.g2y * sg2y;
  out.g11 = e.area * m11, out.g12 = e.area * m12, out.g22 = e.area * m22;
  out.g01 = e.area * (Splat(0.0) - (m11 + m12)), out.g02 = e.area * (Splat(0.0) - (m12 + m22));
  out.g00 = e.area * (m11 + Splat(2.0) * m12 + m22);
}

void Forces(const ElementLanes& e, const RotationLanes& r, const CornerLanes& c, const Eigen::Matrix3d& elasticity,
            bool geometric, ForceLanes& out) noexcept {
  const StressLanes s = Stress(Strain(e, r, c), elasticity);
  // f_k = -A R B_k' σ with B_k' σ = (g_k,x σ11 + g_k,y σ12, g_k,y σ22 + g_k,x σ12)
  const V4 gx[3] = {Splat(0.0) - (e.g1x + e.g2x), e.g1x, e.g2x};
  const V4 gy[3] = {Splat(0.0) - (e.g1y + e.g2y), e.g1y, e.g2y};
  const V4 minus_area = Splat(0.0) - e.area;
  for (int k = 0; k < 3; ++k) {
    const V4 lx = minus_area * (gx[k] * s.s11 + gy[k] * s.s12), ly = minus_area * (gy[k] * s.s22 + gx[k] * s.s12);
    out.f[k] = lx * r.a + ly * r.b;
  }
  if (geometric) {
    GeometricFromStress(e, s.s11, s.s22, s.s12, out);
  } else {
    out.g00 = out.g01 = out.g02 = out.g11 = out.g12 = out.g22 = Splat(0.0);
  }
}

Eigen::Matrix3d GeometricOfLane(const ForceLanes& f, int lane) noexcept {
  Eigen::Matrix3d m;
  m << f.g00[lane], f.g01[lane], f.g02[lane], f.g01[lane], f.g11[lane], f.g12[lane], f.g02[lane], f.g12[lane],
      f.g22[lane];
  return m;
}

}  // namespace fabric::sim::internal
