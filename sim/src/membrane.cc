#include "fabric/sim/membrane.h"

#include <cmath>

#include "packed.h"

namespace fabric::sim {
namespace {

// local displacements u = (u0, u1, u2) with u0 = 0: u_k = R'(x_k - x_0) - p_k
Eigen::Matrix<double, 6, 1> LocalDisplacement(const MembraneElement& e, const Matrix32d& R,
                                              const Vector9d& x) {
  Eigen::Matrix<double, 6, 1> u;
  u.segment<2>(0).setZero();
  u.segment<2>(2) = R.transpose() * (x.segment<3>(3) - x.segment<3>(0)) - e.p1;
  u.segment<2>(4) = R.transpose() * (x.segment<3>(6) - x.segment<3>(0)) - e.p2;
  return u;
}

// K_g's scalars A g' σ⁺ g from the co-rotated stress in Voigt form (σ11, σ22, σ12)
Eigen::Matrix3d GeometricFromStress(const MembraneElement& e, const Eigen::Vector3d& voigt) noexcept {
  // tensile part of the 2x2 stress, its eigenvalues λ1 >= λ2 clamped at zero: σ⁺ = σ when
  // λ2 >= 0, 0 when λ1 <= 0, and λ1 times the projector onto λ1's eigenvector, λ1 (σ - λ2 I) /
  // (λ1 - λ2), when they differ in sign. All three are s (σ - q I) with p = max(λ1, 0),
  // q = min(λ2, 0) and s = p / (p - q) (0 for a zero stress): one formula of min, max and a
  // division, with no branch. (The sign pattern changes from triangle to triangle, and
  // mispredicted branches cost more than the square root and the division that the case of
  // equal signs does not need.)
  const double a = voigt[0], b = voigt[2], c = voigt[1];
  const double mean = 0.5 * (a + c), half_gap = 0.5 * (a - c);
  const double d = std::sqrt(half_gap * half_gap + b * b);
  const double p = internal::MaxOf(mean + d, 0.0), q = internal::MinOf(mean - d, 0.0);
  const double s = p / internal::MaxOf(p - q, 1e-300);
  Eigen::Matrix2d stress;
  stress << s * (a - q), s * b, s * b, s * (c - q);
  // A g_a' σ⁺ g_b for the shape gradients g_1, g_2 (the rows of Dm⁻¹) and g_0 = -(g_1 + g_2):
  // three products give the other three entries
  const Eigen::Vector2d g1 = e.dm_inv.row(0).transpose(), g2 = e.dm_inv.row(1).transpose();
  const Eigen::Vector2d sg1 = stress * g1, sg2 = stress * g2;
  const double m11 = g1.dot(sg1), m12 = g1.dot(sg2), m22 = g2.dot(sg2);
  const double m01 = -(m11 + m12), m02 = -(m12 + m22), m00 = m11 + 2.0 * m12 + m22;
  Eigen::Matrix3d m;
  m << m00, m01, m02, m01, m11, m12, m02, m12, m22;
  return e.area * m;
}

}  // namespace

Result<MembraneElement> MakeMembraneElement(const Eigen::Vector3d& X0, const Eigen::Vector3d& X1,
                                            const Eigen::Vector3d& X2, const Eigen::Vector3d& warp,
                                            const Eigen::Matrix3d& elasticity) {
  const Eigen::Vector3d e1 = X1 - X0, e2 = X2 - X0;
  const Eigen::Vector3d normal = e1.cross(e2);
  const double twice_area = normal.norm();
  if (!(twice_area > 0.0)) return Error{"degenerate triangle"};
  const Eigen::Vector3d n = normal / twice_area;
  // material frame: u along the warp projected on the triangle, v = n x u
  Eigen::Vector3d u = warp - warp.dot(n) * n;
  if (u.norm() < 1e-9 * warp.norm()) return Error{"warp direction has no projection on a triangle"};
  u.normalize();
  const Eigen::Vector3d v = n.cross(u);

  MembraneElement el;
  el.p1 = Eigen::Vector2d(e1.dot(u), e1.dot(v));
  el.p2 = Eigen::Vector2d(e2.dot(u), e2.dot(v));
  Eigen::Matrix2d dm;
  dm << el.p1, el.p2;
  el.dm_inv = dm.inverse();
  el.area = 0.5 * twice_area;

  // strain-displacement matrix B (3x6): shape-function gradients are the rows of dm_inv
  const Eigen::Vector2d g1 = el.dm_inv.row(0).transpose();
  const Eigen::Vector2d g2 = el.dm_inv.row(1).transpose();
  const Eigen::Vector2d g0 = -(g1 + g2);
  Eigen::Matrix<double, 3, 6> B;
  const Eigen::Vector2d g[3] = {g0, g1, g2};
  for (int k = 0; k < 3; ++k) {
    B.block<3, 2>(0, 2 * k) << g[k].x(), 0.0,  //
        0.0, g[k].y(),                         //
        g[k].y(), g[k].x();
  }
  el.stiffness = el.area * B.transpose() * elasticity * B;
  el.slot.fill(-1);
  return el;
}

Matrix32d PolarRotation(const MembraneElement& e, const Eigen::Vector3d& x0,
                        const Eigen::Vector3d& x1, const Eigen::Vector3d& x2,
                        const Matrix32d& fallback) noexcept {
  const Eigen::Vector3d d1 = x1 - x0, d2 = x2 - x0;
  const Eigen::Vector3d normal = d1.cross(d2);
  const double l1_squared = d1.squaredNorm(), nn = normal.norm();
  if (!(nn > 1e-300) || !(l1_squared > 0.0)) return fallback;
  // In the orthonormal basis a = d1 / l1, b = (n x d1) / (|n| l1) of the deformed triangle's
  // plane, [d1 d2] = [a b] D with D = [[l1, d1.d2 / l1], [0, |n| / l1]], so F = [a b] D Dm^-1.
  // The polar rotation of the 2x2 matrix D Dm^-1 is closed form and does not change when the
  // matrix is scaled: it is taken from l1 D Dm^-1, which needs no division, and every length
  // is divided out at the end by one reciprocal (this runs for every triangle every step; a
  // division or a square root costs several multiplications).
  Eigen::Matrix2d ds;
  ds << l1_squared, d1.dot(d2), 0.0, nn;
  const Eigen::Matrix2d f = ds * e.dm_inv;
  const double c = f(0, 0) + f(1, 1), s = f(1, 0) - f(0, 1);
  const double r_squared = c * c + s * s;
  if (!(r_squared > 0.0)) return fallback;
  // R = [a b] [[c, -s], [s, c]] / r = [|n| d1, n x d1] [[c, -s], [s, c]] / (l1 |n| r)
  const double scale = 1.0 / std::sqrt(l1_squared * (nn * nn) * r_squared);
  if (!std::isfinite(scale)) return fallback;
  const Eigen::Vector3d w0 = nn * d1, w1 = normal.cross(d1);
  Matrix32d rotation;
  rotation.col(0) = (c * scale) * w0 + (s * scale) * w1;
  rotation.col(1) = (c * scale) * w1 - (s * scale) * w0;
  return rotation;
}

double MembraneEnergy(const MembraneElement& e, const Matrix32d& R, const Vector9d& x) noexcept {
  const Eigen::Matrix<double, 6, 1> u = LocalDisplacement(e, R, x);
  return 0.5 * u.dot(e.stiffness * u);
}

Vector9d MembraneForce(const MembraneElement& e, const Matrix32d& R, const Vector9d& x) noexcept {
  const Eigen::Matrix<double, 6, 1> f_local = -(e.stiffness * LocalDisplacement(e, R, x));
  Vector9d f;
  for (int k = 0; k < 3; ++k) f.segment<3>(3 * k) = R * f_local.segment<2>(2 * k);
  return f;
}

Matrix9d MembraneHessian(const MembraneElement& e, const Matrix32d& R) noexcept {
  Matrix9d k;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      k.block<3, 3>(3 * a, 3 * b) = R * e.stiffness.block<2, 2>(2 * a, 2 * b) * R.transpose();
    }
  }
  return k;
}

Eigen::Matrix3d MembraneGeometricStiffness(const MembraneElement& e, const Matrix32d& R,
                                           const Vector9d& x,
                                           const Eigen::Matrix3d& elasticity) noexcept {
  // co-rotated stretch S = R' F and its linear strain, Voigt (e11, e22, 2 e12)
  Eigen::Matrix<double, 3, 2> ds;
  ds << x.segment<3>(3) - x.segment<3>(0), x.segment<3>(6) - x.segment<3>(0);
  const Eigen::Matrix2d s = R.transpose() * ds * e.dm_inv;
  const Eigen::Vector3d strain(s(0, 0) - 1.0, s(1, 1) - 1.0, s(0, 1) + s(1, 0));
  return GeometricFromStress(e, elasticity * strain);
}

void MembraneForceAndGeometric(const MembraneElement& e, const Matrix32d& R, const Vector9d& x,
                               const Eigen::Matrix3d& elasticity, Vector9d& force,
                               Eigen::Matrix3d* geometric) noexcept {
  const Eigen::Matrix<double, 6, 1> u = LocalDisplacement(e, R, x);
  const Eigen::Vector2d g1 = e.dm_inv.row(0).transpose(), g2 = e.dm_inv.row(1).transpose();
  const Eigen::Vector2d g[3] = {-(g1 + g2), g1, g2};
  // ε = B u (u_0 = 0)
  Eigen::Vector3d strain = Eigen::Vector3d::Zero();
  for (int k = 1; k < 3; ++k) {
    const Eigen::Vector2d uk = u.segment<2>(2 * k);
    strain += Eigen::Vector3d(g[k].x() * uk.x(), g[k].y() * uk.y(), g[k].y() * uk.x() + g[k].x() * uk.y());
  }
  const Eigen::Vector3d sigma = elasticity * strain;
  // f_k = -A R B_k' σ
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d local(g[k].x() * sigma[0] + g[k].y() * sigma[2], g[k].y() * sigma[1] + g[k].x() * sigma[2]);
    force.segment<3>(3 * k) = -e.area * (R * local);
  }
  if (geometric) *geometric = GeometricFromStress(e, sigma);
}

}  // namespace fabric::sim
