#include "fabric/sim/forces.h"

#include "fabric/sim/membrane.h"

#include <algorithm>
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

// ComputeForces runs the membrane four triangles at a time (Model::split.lanes): its forces,
// rotations and blocks are those of the triangles one by one (membrane.h's 6x6 stiffness),
// on a mesh whose batches include ones with unused lanes
TEST(ComputeForces, FourTrianglesAtATimeGiveThePerTriangleResults) {
  auto spec = testing::GridScene(0.04, 0.04, 4, 4, testing::ClothMaterial(false));
  spec.gravity.setZero();
  const Model m = testing::CompileOrDie(spec);
  ASSERT_TRUE(std::any_of(m.split.lanes.begin(), m.split.lanes.end(), [](const TriangleLanes& b) { return b.count < 4; }));
  State s = MakeState(m);
  std::mt19937 rng(12);
  std::normal_distribution<double> n(0.0, 1e-3);
  for (int i = 0; i < s.x.size(); ++i) s.x[i] += n(rng);
  ComputeForces(m, s, RotationUpdate::kRecompute, Tangent::kCorotational);
  const int dofs = 3 * m.num_vertices;
  Eigen::VectorXd force = Eigen::VectorXd::Zero(dofs);
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(dofs, dofs);
  for (int t = 0; t < m.num_triangles; ++t) {
    const MembraneElement& e = m.elements[t];
    Vector9d x;
    for (int c = 0; c < 3; ++c) x.segment<3>(3 * c) = s.x.segment<3>(3 * e.v[c]);
    const Matrix32d r = PolarRotation(e, x.segment<3>(0), x.segment<3>(3), x.segment<3>(6), Matrix32d::Zero());
    EXPECT_LT((r - s.rotation[t]).norm(), 1e-15) << "triangle " << t;
    const Vector9d f = MembraneForce(e, r, x, m.elasticity);
    const Matrix9d h = MembraneHessian(e, r, m.elasticity);
    for (int a = 0; a < 3; ++a) {
      force.segment<3>(3 * e.v[a]) += f.segment<3>(3 * a);
      for (int b = 0; b < 3; ++b) k.block<3, 3>(3 * e.v[a], 3 * e.v[b]) += h.block<3, 3>(3 * a, 3 * b);
    }
  }
  EXPECT_LT((s.force - force).norm(), 1e-12 * force.norm());
  EXPECT_LT((AssembledStiffness(m, s) - k).norm(), 1e-12 * k.norm());
}

// Each call writes the stiffness blocks anew: the first triangle to reach a block stores it
// (TriangleLanes::Scatter::first), so nothing of the call before may be left in them, on one
// thread or two
TEST(ComputeForces, BlocksHoldOnlyTheLastCallsStiffness) {
  for (int threads : {1, 2}) {
    auto spec = testing::GridScene(0.2, 0.2, 17, 17, testing::ClothMaterial(false));
    spec.solver.threads = threads;
    const Model m = testing::CompileOrDie(spec);
    State once = MakeState(m), twice = MakeState(m);
    std::mt19937 rng(5);
    std::normal_distribution<double> n(0.0, 5e-3);
    for (int i = 0; i < twice.x.size(); ++i) twice.x[i] += n(rng);
    ComputeForces(m, twice, RotationUpdate::kRecompute, Tangent::kWithGeometric);  // another state first
    for (int i = 0; i < once.x.size(); ++i) once.x[i] += n(rng);
    twice.x = once.x;
    ComputeForces(m, once, RotationUpdate::kRecompute, Tangent::kWithGeometric);
    ComputeForces(m, twice, RotationUpdate::kRecompute, Tangent::kWithGeometric);
    const Eigen::MatrixXd k = AssembledStiffness(m, once);
    EXPECT_LT((AssembledStiffness(m, twice) - k).norm(), 1e-14 * k.norm()) << threads << " thread(s)";
    EXPECT_LT((twice.force - once.force).norm(), 1e-14 * once.force.norm()) << threads << " thread(s)";
  }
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
  const auto tri = MakeMembraneElement({0, 0, 0}, {0.01, 0, 0}, {0.004, 0.008, 0}, Eigen::Vector3d::UnitX());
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

// K_g = A g_a' σ⁺ g_b with σ⁺ the co-rotated stress with its negative eigenvalues set to zero:
// against an eigendecomposition, for stresses with both eigenvalues positive, both negative and
// one of each (GeometricFromStress takes the three cases from one branch-free formula)
TEST(GeometricStiffness, ClampsTheStressEigenvaluesAtZero) {
  const Eigen::Matrix3d c = testing::ClothMaterial().ElasticityTensor();
  const auto tri = MakeMembraneElement({0, 0, 0}, {0.01, 0, 0}, {0.004, 0.008, 0}, Eigen::Vector3d::UnitX());
  ASSERT_TRUE(tri.ok());
  Matrix32d r;
  r << 1, 0, 0, 1, 0, 0;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> strain(-0.05, 0.05);
  int positive = 0, negative = 0, mixed = 0;
  for (int trial = 0; trial < 300; ++trial) {
    // an in-plane deformation gradient F = I + G, so that the co-rotated stretch is R' F
    Eigen::Matrix2d f = Eigen::Matrix2d::Identity();
    f(0, 0) += strain(rng), f(1, 1) += strain(rng), f(0, 1) += strain(rng), f(1, 0) = f(0, 1);
    Vector9d x = Vector9d::Zero();
    x.segment<2>(3) = f * tri->p1;
    x.segment<2>(6) = f * tri->p2;
    const Eigen::Matrix3d g = MembraneGeometricStiffness(*tri, r, x, c);
    // the reference, from the stress of the same strain
    const Eigen::Vector3d voigt = c * Eigen::Vector3d(f(0, 0) - 1.0, f(1, 1) - 1.0, 2.0 * f(0, 1));
    Eigen::Matrix2d stress;
    stress << voigt[0], voigt[2], voigt[2], voigt[1];
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(stress);
    const Eigen::Vector2d lambda = eig.eigenvalues();
    positive += lambda.minCoeff() > 0.0;
    negative += lambda.maxCoeff() < 0.0;
    mixed += lambda.minCoeff() < 0.0 && lambda.maxCoeff() > 0.0;
    const Eigen::Matrix2d tensile =
        eig.eigenvectors() * lambda.cwiseMax(0.0).asDiagonal() * eig.eigenvectors().transpose();
    const Eigen::Vector2d g1 = tri->dm_inv.row(0).transpose(), g2 = tri->dm_inv.row(1).transpose();
    const Eigen::Vector2d grad[3] = {-(g1 + g2), g1, g2};
    Eigen::Matrix3d expected;
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) expected(a, b) = tri->area * grad[a].dot(tensile * grad[b]);
    }
    EXPECT_LT((g - expected).norm(), 1e-10 * (expected.norm() + stress.norm() * tri->area * g1.squaredNorm()))
        << "stress eigenvalues " << lambda.transpose();
  }
  EXPECT_GT(positive, 0);
  EXPECT_GT(negative, 0);
  EXPECT_GT(mixed, 0);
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
