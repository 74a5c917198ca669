#include "fabric/sim/forces.h"

#include "fabric/sim/membrane.h"

#include <random>

#include <gtest/gtest.h>

#include "system.h"
#include "test_scenes.h"

namespace fabric::sim {
namespace {

// dense -∂f/∂x = K_m + K_b ⊗ I3 from the assembled blocks
Eigen::MatrixXd AssembledStiffness(const Model& m, const State& s) {
  const int n = 3 * m.num_vertices;
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd e = Eigen::VectorXd::Zero(n), col(n);
  for (int j = 0; j < n; ++j) {
    e.setZero();
    e[j] = 1.0;
    col.setZero();
    internal::AddMembraneProduct(m, s, 1.0, e, col);
    if (m.components.bending) internal::AddBendingProduct(m, 1.0, e, col);
    k.col(j) = col;
  }
  return k;
}

class AssembledJacobian : public ::testing::TestWithParam<bool> {};

TEST_P(AssembledJacobian, MatchesFiniteDifferencesOfTheTotalForce) {
  const bool bending = GetParam();
  auto spec = testing::GridScene(0.04, 0.03, 5, 4, testing::ClothMaterial(bending));
  const Model m = testing::CompileOrDie(spec);
  State s = MakeState(m);
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1e-3);
  for (int i = 0; i < s.x.size(); ++i) s.x[i] += n(rng);
  ComputeForces(m, s, RotationUpdate::kRecompute, Tangent::kCorotational);
  const Eigen::MatrixXd k = AssembledStiffness(m, s);
  const int dofs = 3 * m.num_vertices;
  Eigen::MatrixXd fd(dofs, dofs);
  const double h = 1e-7;
  for (int j = 0; j < dofs; ++j) {
    State p = s, q = s;
    p.x[j] += h;
    q.x[j] -= h;
    ComputeForces(m, p, RotationUpdate::kFrozen);
    ComputeForces(m, q, RotationUpdate::kFrozen);
    fd.col(j) = -(p.force - q.force) / (2 * h);
  }
  EXPECT_LT((fd - k).norm(), 1e-6 * k.norm());
  EXPECT_LT((k - k.transpose()).norm(), 1e-12 * k.norm());
}

INSTANTIATE_TEST_SUITE_P(MembraneWithAndWithoutBending, AssembledJacobian, ::testing::Bool());

// The frozen rotation misses the sideways stiffness of a stretched sheet; K_g restores it. On
// a flat sheet under biaxial tension the out-of-plane block of the exact energy Hessian is
// A g' diag(σ_i / λ_i) g, which K_g matches to the strain (σ vs σ / λ).
TEST(GeometricStiffness, IsTheOutOfPlaneStiffnessOfAStretchedSheet) {
  Material mat;
  mat.density = 0.2;
  mat.stretch = {500.0, 500.0, 500.0 / 2.6, 0.3};  // isotropic: the force is the exact gradient
  auto spec = testing::GridScene(0.04, 0.03, 5, 4, mat);
  spec.gravity.setZero();
  const Model m = testing::CompileOrDie(spec);
  State s = MakeState(m);
  for (int i = 0; i < m.num_vertices; ++i) {
    s.x[3 * i] *= 1.01;
    s.x[3 * i + 1] *= 1.005;
  }
  ComputeForces(m, s, RotationUpdate::kRecompute, Tangent::kWithGeometric);
  const Eigen::MatrixXd k = AssembledStiffness(m, s);
  // Hessian of the membrane energy in the z directions, by central differences of the force
  const int nv = m.num_vertices;
  Eigen::MatrixXd fd(nv, nv), kzz(nv, nv);
  const double h = 1e-7;
  for (int j = 0; j < nv; ++j) {
    State p = s, q = s;
    p.x[3 * j + 2] += h;
    q.x[3 * j + 2] -= h;
    ComputeForces(m, p, RotationUpdate::kRecompute);
    ComputeForces(m, q, RotationUpdate::kRecompute);
    for (int i = 0; i < nv; ++i) {
      fd(i, j) = -(p.force[3 * i + 2] - q.force[3 * i + 2]) / (2 * h);
      kzz(i, j) = k(3 * i + 2, 3 * j + 2);
    }
  }
  ASSERT_GT(fd.norm(), 0.0);
  EXPECT_LT((kzz - fd).norm(), 0.02 * fd.norm());
  // without K_g the tangent has no out-of-plane stiffness at all
  ComputeForces(m, s, RotationUpdate::kRecompute, Tangent::kCorotational);
  const Eigen::MatrixXd k0 = AssembledStiffness(m, s);
  double zz = 0.0;
  for (int i = 0; i < nv; ++i) zz = std::max(zz, std::abs(k0(3 * i + 2, 3 * i + 2)));
  EXPECT_LT(zz, 1e-12 * k0.norm());
}

TEST(GeometricStiffness, VanishesUnderCompressionAndStaysPositiveSemidefinite) {
  const auto tri = MakeMembraneElement({0, 0, 0}, {0.01, 0, 0}, {0.004, 0.008, 0}, Eigen::Vector3d::UnitX(),
                                       testing::ClothMaterial().ElasticityTensor());
  ASSERT_TRUE(tri.ok());
  Matrix32d r;
  r << 1, 0, 0, 1, 0, 0;
  for (double sx : {0.97, 1.02}) {
    for (double sy : {0.98, 1.03}) {
      Vector9d x;
      x << 0, 0, 0, 0.01 * sx, 0, 0, 0.004 * sx, 0.008 * sy, 0;
      const Eigen::Matrix3d g = MembraneGeometricStiffness(*tri, r, x, testing::ClothMaterial().ElasticityTensor());
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(g);
      EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-12 * (g.norm() + 1e-30));
      EXPECT_LT(g.rowwise().sum().norm(), 1e-12 * (g.norm() + 1e-30));
      if (sx < 1 && sy < 1) {
        EXPECT_EQ(g.norm(), 0.0);
      }
      if (sx > 1 && sy > 1) {
        EXPECT_GT(g.norm(), 0.0);
      }
    }
  }
}

TEST(SystemMatrix, IsSymmetricPositiveDefinite) {
  auto spec = testing::GridScene(0.04, 0.03, 5, 4, testing::ClothMaterial(true));
  spec.material.damping = {0.01, 0.02};
  const Model m = testing::CompileOrDie(spec);
  State s = MakeState(m);
  std::mt19937 rng(8);
  std::normal_distribution<double> n(0.0, 2e-3);
  for (int i = 0; i < s.x.size(); ++i) s.x[i] += n(rng);
  ComputeForces(m, s, RotationUpdate::kRecompute);
  s.membrane_coeff = m.dt * 0.01 + m.dt * m.dt;
  s.bending_coeff = m.dt * 0.02 + m.dt * m.dt;
  const int dofs = 3 * m.num_vertices;
  Eigen::MatrixXd a(dofs, dofs);
  Eigen::VectorXd e(dofs), col(dofs);
  for (int j = 0; j < dofs; ++j) {
    e.setZero();
    e[j] = 1.0;
    internal::MultiplySystem(m, s, e, col);
    a.col(j) = col;
  }
  EXPECT_LT((a - a.transpose()).norm(), 1e-14 * a.norm());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(a);
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
}

}  // namespace
}  // namespace fabric::sim
