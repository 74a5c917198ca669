#include "fabric/sim/membrane.h"

#include "membrane_lanes.h"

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

// K_g's scalars A g' σ⁺ g from the co-rotated stress in Voigt form (σ11, σ22, σ12), by the
// kernel the force loop runs (membrane_lanes.h)
Eigen::Matrix3d GeometricFromStress(const MembraneElement& e, const Eigen::Vector3d& voigt) noexcept {
  internal::ForceLanes out;
  internal::GeometricFromStress(internal::OneElement(e), internal::Splat(voigt[0]), internal::Splat(voigt[1]),
                                internal::Splat(voigt[2]), out);
  return internal::GeometricOfLane(out, 0);
}

}  // namespace

Result<MembraneElement> MakeMembraneElement(const Eigen::Vector3d& X0, const Eigen::Vector3d& X1,
                                            const Eigen::Vector3d& X2, const Eigen::Vector3d& warp) {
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
  el.slot.fill(-1);
  return el;
}

Eigen::Matrix<double, 6, 6> ElementStiffness(const MembraneElement& e, const Eigen::Matrix3d& elasticity) noexcept {
  // strain-displacement matrix B (3x6): shape-function gradients are the rows of dm_inv
  const Eigen::Vector2d g1 = e.dm_inv.row(0).transpose();
  const Eigen::Vector2d g2 = e.dm_inv.row(1).transpose();
  const Eigen::Vector2d g0 = -(g1 + g2);
  Eigen::Matrix<double, 3, 6> B;
  const Eigen::Vector2d g[3] = {g0, g1, g2};
  for (int k = 0; k < 3; ++k) {
    B.block<3, 2>(0, 2 * k) << g[k].x(), 0.0,  //
        0.0, g[k].y(),                         //
        g[k].y(), g[k].x();
  }
  return e.area * B.transpose() * elasticity * B;
}

Matrix32d PolarRotation(const MembraneElement& e, const Eigen::Vector3d& x0,
                        const Eigen::Vector3d& x1, const Eigen::Vector3d& x2,
                        const Matrix32d& fallback) noexcept {
  // the kernel of the force loop and the energy guard, on this one triangle (membrane_lanes.h)
  const internal::PolarLanes p = internal::Polar(internal::OneElement(e), internal::OneCorners(x0, x1, x2));
  return internal::HasRotation(p, 0) ? internal::Lane(p.r, 0) : fallback;
}

double MembraneEnergy(const MembraneElement& e, const Matrix32d& R, const Vector9d& x,
                      const Eigen::Matrix3d& elasticity) noexcept {
  const Eigen::Matrix<double, 6, 1> u = LocalDisplacement(e, R, x);
  return 0.5 * u.dot(ElementStiffness(e, elasticity) * u);
}

Vector9d MembraneForce(const MembraneElement& e, const Matrix32d& R, const Vector9d& x,
                       const Eigen::Matrix3d& elasticity) noexcept {
  const Eigen::Matrix<double, 6, 1> f_local = -(ElementStiffness(e, elasticity) * LocalDisplacement(e, R, x));
  Vector9d f;
  for (int k = 0; k < 3; ++k) f.segment<3>(3 * k) = R * f_local.segment<2>(2 * k);
  return f;
}

Matrix9d MembraneHessian(const MembraneElement& e, const Matrix32d& R, const Eigen::Matrix3d& elasticity) noexcept {
  const Eigen::Matrix<double, 6, 6> stiffness = ElementStiffness(e, elasticity);
  Matrix9d k;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      k.block<3, 3>(3 * a, 3 * b) = R * stiffness.block<2, 2>(2 * a, 2 * b) * R.transpose();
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
  // the force loop's kernel on this one triangle (membrane_lanes.h)
  internal::ForceLanes out;
  internal::Forces(internal::OneElement(e), internal::OneRotation(R),
                   internal::OneCorners(x.segment<3>(0), x.segment<3>(3), x.segment<3>(6)), elasticity,
                   geometric != nullptr, out);
  for (int k = 0; k < 3; ++k) force.segment<3>(3 * k) = internal::Lane(out.f[k], 0);
  if (geometric) *geometric = internal::GeometricOfLane(out, 0);
}

}  // namespace fabric::sim
