#include "fabric/sim/membrane.h"

#include <random>

#include <gtest/gtest.h>

#include "fabric/sim/forces.h"
#include "test_scenes.h"

namespace fabric::sim {
namespace {

Material Isotropic() {
  // Y = 500 N/m, nu = 0.3: shear G = Y / (2 (1 + nu)) makes C isotropic
  Material m;
  m.density = 0.2;
  m.stretch = {500.0, 500.0, 500.0 / 2.6, 0.3};
  return m;
}

struct Triangle {
  Eigen::Vector3d X[3];
};

// an ordinary triangle and two near-degenerate ones (a sliver and a needle)
std::vector<Triangle> RestTriangles() {
  return {{{{0, 0, 0}, {0.01, 0.001, 0}, {0.003, 0.009, 0}}},
          {{{0, 0, 0}, {0.01, 0, 0}, {0.005, 0.00005, 0}}},
          {{{0, 0, 0}, {0.0001, 0.00002, 0}, {0.00003, 0.01, 0}}}};
}

Vector9d Stack(const Triangle& t) {
  Vector9d x;
  for (int k = 0; k < 3; ++k) x.segment<3>(3 * k) = t.X[k];
  return x;
}

Vector9d Deform(const Vector9d& rest, double amount, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const double scale = (rest.segment<3>(3) - rest.segment<3>(0)).norm() +
                       (rest.segment<3>(6) - rest.segment<3>(0)).norm();
  Vector9d x = rest;
  for (int i = 0; i < 9; ++i) x[i] += amount * scale * n(rng);
  return x;
}

Matrix32d Rot(const MembraneElement& e, const Vector9d& x) {
  return PolarRotation(e, x.segment<3>(0), x.segment<3>(3), x.segment<3>(6), Matrix32d::Zero());
}

TEST(Membrane, ForceIsMinusTheGradientOfTheEnergyWithRotationFrozen) {
  std::mt19937 rng(1);
  const Eigen::Matrix3d c = testing::ClothMaterial().ElasticityTensor();
  for (const Triangle& t : RestTriangles()) {
    auto e = MakeMembraneElement(t.X[0], t.X[1], t.X[2], Eigen::Vector3d::UnitX());
    ASSERT_TRUE(e.ok());
    for (int trial = 0; trial < 5; ++trial) {
      const Vector9d x = Deform(Stack(t), 0.1, rng);
      const Matrix32d R = Rot(*e, x);
      const Vector9d f = MembraneForce(*e, R, x, c);
      Vector9d fd;
      const double h = 1e-7 * (x.segment<3>(3) - x.segment<3>(0)).norm();
      for (int i = 0; i < 9; ++i) {
        Vector9d xp = x, xm = x;
        xp[i] += h;
        xm[i] -= h;
        fd[i] = -(MembraneEnergy(*e, R, xp, c) - MembraneEnergy(*e, R, xm, c)) / (2 * h);
      }
      EXPECT_LT((fd - f).norm(), 1e-6 * f.norm() + 1e-12) << "f = " << f.transpose() << "\nfd = " << fd.transpose();
    }
  }
}

TEST(Membrane, StiffnessIsTheJacobianOfTheForceWithRotationFrozen) {
  std::mt19937 rng(2);
  const Eigen::Matrix3d c = testing::ClothMaterial().ElasticityTensor();
  for (const Triangle& t : RestTriangles()) {
    auto e = MakeMembraneElement(t.X[0], t.X[1], t.X[2], Eigen::Vector3d(1, 0.3, 0));
    ASSERT_TRUE(e.ok());
    const Vector9d x = Deform(Stack(t), 0.2, rng);
    const Matrix32d R = Rot(*e, x);
    const Matrix9d k = MembraneHessian(*e, R, c);
    Matrix9d fd;
    const double h = 1e-6 * (x.segment<3>(3) - x.segment<3>(0)).norm();
    for (int i = 0; i < 9; ++i) {
      Vector9d xp = x, xm = x;
      xp[i] += h;
      xm[i] -= h;
      fd.col(i) = -(MembraneForce(*e, R, xp, c) - MembraneForce(*e, R, xm, c)) / (2 * h);
    }
    EXPECT_LT((fd - k).norm(), 1e-6 * k.norm());
    EXPECT_LT((k - k.transpose()).norm(), 1e-12 * k.norm());
    // positive semi-definite
    Eigen::SelfAdjointEigenSolver<Matrix9d> eig(k);
    EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-9 * k.norm());
  }
}

TEST(Membrane, IsotropicForceIsTheExactGradientWithTheRotationFollowingX) {
  std::mt19937 rng(3);
  const Eigen::Matrix3d c = Isotropic().ElasticityTensor();
  for (const Triangle& t : RestTriangles()) {
    auto e = MakeMembraneElement(t.X[0], t.X[1], t.X[2], Eigen::Vector3d::UnitX());
    ASSERT_TRUE(e.ok());
    const Vector9d x = Deform(Stack(t), 0.1, rng);
    const Vector9d f = MembraneForce(*e, Rot(*e, x), x, c);
    Vector9d fd;
    const double h = 1e-7 * (x.segment<3>(3) - x.segment<3>(0)).norm();
    for (int i = 0; i < 9; ++i) {
      Vector9d xp = x, xm = x;
      xp[i] += h;
      xm[i] -= h;
      fd[i] = -(MembraneEnergy(*e, Rot(*e, xp), xp, c) - MembraneEnergy(*e, Rot(*e, xm), xm, c)) / (2 * h);
    }
    EXPECT_LT((fd - f).norm(), 1e-5 * f.norm());
  }
}

TEST(Membrane, RigidMotionsGiveNoForceAndNoEnergy) {
  const Eigen::Matrix3d c = testing::ClothMaterial().ElasticityTensor();
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const Triangle& t : RestTriangles()) {
    auto e = MakeMembraneElement(t.X[0], t.X[1], t.X[2], Eigen::Vector3d::UnitX());
    ASSERT_TRUE(e.ok());
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::Matrix3d q =
          Eigen::AngleAxisd(3.0 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
      const Eigen::Vector3d shift(u(rng), u(rng), u(rng));
      Vector9d x;
      for (int k = 0; k < 3; ++k) x.segment<3>(3 * k) = q * t.X[k] + shift;
      const Matrix32d R = Rot(*e, x);
      const double scale = ElementStiffness(*e, c).norm() * (t.X[1] - t.X[0]).norm();
      EXPECT_LT(MembraneForce(*e, R, x, c).norm(), 1e-10 * scale);
      EXPECT_LT(MembraneEnergy(*e, R, x, c), 1e-20);
    }
  }
}

TEST(Membrane, RotationTakesTheRestFrameToTheDeformedTriangle) {
  const Triangle t = RestTriangles()[0];
  auto e = MakeMembraneElement(t.X[0], t.X[1], t.X[2], Eigen::Vector3d::UnitX());
  ASSERT_TRUE(e.ok());
  const Eigen::Matrix3d q = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, 0.5, 1).normalized()).toRotationMatrix();
  Vector9d x;
  for (int k = 0; k < 3; ++k) x.segment<3>(3 * k) = q * t.X[k];
  const Matrix32d R = Rot(*e, x);
  // the material axes (rest x and y here) turn with the triangle
  EXPECT_TRUE(R.col(0).isApprox(q.col(0), 1e-12));
  EXPECT_TRUE(R.col(1).isApprox(q.col(1), 1e-12));
}

// uniform stretch of a whole sheet: interior forces vanish and the edge reactions carry the
// exact plane stress C ε times the edge length
TEST(Membrane, UniformStretchPatchReproducesTheExactStress) {
  for (bool rotated : {false, true}) {
    Material mat = testing::ClothMaterial(false);
    auto spec = testing::GridScene(0.2, 0.1, 9, 6, mat);
    spec.gravity.setZero();
    const Model m = testing::CompileOrDie(spec);
    State s = MakeState(m);
    const double e1 = 0.02, e2 = -0.01;
    const Eigen::Matrix3d q = rotated ? Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix()
                                      : Eigen::Matrix3d::Identity();
    for (int i = 0; i < m.num_vertices; ++i) {
      const Eigen::Vector3d X = m.rest_positions[i];
      s.x.segment<3>(3 * i) = q * Eigen::Vector3d((1 + e1) * X.x(), (1 + e2) * X.y(), 0.0);
    }
    ComputeForces(m, s, RotationUpdate::kRecompute);
    const Eigen::Vector3d stress = mat.ElasticityTensor() * Eigen::Vector3d(e1, e2, 0.0);  // N/m
    Eigen::Vector3d right = Eigen::Vector3d::Zero(), top = Eigen::Vector3d::Zero();
    double interior = 0.0;
    for (int j = 0; j < 6; ++j) {
      for (int i = 0; i < 9; ++i) {
        const Eigen::Vector3d f = q.transpose() * s.force.segment<3>(3 * (i + 9 * j));
        if (i > 0 && i < 8 && j > 0 && j < 5) interior = std::max(interior, f.norm());
        if (i == 8) right += f;
        if (j == 5) top += f;
      }
    }
    // the elastic force on the x+ edge pulls back (-x) with the traction σ11 × rest width
    EXPECT_NEAR(right.x(), -stress[0] * 0.1, 1e-10 * std::abs(stress[0]));
    EXPECT_NEAR(top.y(), -stress[1] * 0.2, 1e-10 * std::abs(stress[0]));
    EXPECT_LT(interior, 1e-10 * std::abs(stress[0]));
  }
}

}  // namespace
}  // namespace fabric::sim

namespace fabric::sim {
namespace {

TEST(Membrane, OnePassForceAndGeometricStiffnessEqualTheSeparateFunctions) {
  // the step's fused kernel against the reference implementations the gradient tests check
  std::mt19937 rng(11);
  const Eigen::Matrix3d c = testing::ClothMaterial().ElasticityTensor();
  for (const Triangle& t : RestTriangles()) {
    auto e = MakeMembraneElement(t.X[0], t.X[1], t.X[2], Eigen::Vector3d(1.0, 0.3, 0.0));
    ASSERT_TRUE(e.ok());
    for (double amount : {0.01, 0.2}) {
      const Vector9d x = Deform(Stack(t), amount, rng);
      const Matrix32d r = Rot(*e, x);
      Vector9d f;
      Eigen::Matrix3d g;
      MembraneForceAndGeometric(*e, r, x, c, f, &g);
      const Vector9d f_ref = MembraneForce(*e, r, x, c);
      const Eigen::Matrix3d g_ref = MembraneGeometricStiffness(*e, r, x, c);
      EXPECT_LT((f - f_ref).norm(), 1e-12 * f_ref.norm());
      EXPECT_LT((g - g_ref).norm(), 1e-12 * (g_ref.norm() + 1e-30));
      Vector9d f_only;
      MembraneForceAndGeometric(*e, r, x, c, f_only, nullptr);
      EXPECT_EQ(f_only, f);
    }
  }
}

}  // namespace
}  // namespace fabric::sim
