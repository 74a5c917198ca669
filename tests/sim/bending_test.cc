#include "fabric/sim/bending.h"

#include <gtest/gtest.h>

#include "fabric/sim/energy.h"
#include "fabric/sim/forces.h"
#include "test_scenes.h"

namespace fabric::sim {
namespace {

Eigen::VectorXd Field(const Model& m, double (*f)(double, double)) {
  Eigen::VectorXd w(m.num_vertices);
  for (int i = 0; i < m.num_vertices; ++i) w[i] = f(m.rest_positions[i].x(), m.rest_positions[i].y());
  return w;
}

// D_ab = M⁻¹ L_ab ≈ -∂a∂b, exactly for quadratic fields on the rows it keeps
TEST(CurvatureOperators, AreExactOnQuadraticFields) {
  auto spec = testing::GridScene(0.3, 0.2, 7, 6, testing::ClothMaterial());
  const Model m = testing::CompileOrDie(spec);
  const CurvatureOperators ops = MakeCurvatureOperators(m);
  const Eigen::VectorXd xx = Field(m, [](double x, double) { return x * x; });
  const Eigen::VectorXd yy = Field(m, [](double, double y) { return y * y; });
  const Eigen::VectorXd xy = Field(m, [](double x, double y) { return x * y; });
  const Eigen::VectorXd d11_xx = ops.d11 * xx, d22_yy = ops.d22 * yy, d12_xy = ops.d12 * xy;
  const Eigen::VectorXd d11_yy = ops.d11 * yy, d22_xx = ops.d22 * xx, d11_xy = ops.d11 * xy;
  int rows11 = 0, rows22 = 0, rows12 = 0;
  for (int i = 0; i < m.num_vertices; ++i) {
    if (ops.d11.row(i).nonZeros() > 0) {
      ++rows11;
      EXPECT_NEAR(d11_xx[i], -2.0, 1e-9) << "vertex " << i;
      EXPECT_NEAR(d11_yy[i], 0.0, 1e-9) << "vertex " << i;
      EXPECT_NEAR(d11_xy[i], 0.0, 1e-9) << "vertex " << i;
    }
    if (ops.d22.row(i).nonZeros() > 0) {
      ++rows22;
      EXPECT_NEAR(d22_yy[i], -2.0, 1e-9) << "vertex " << i;
      EXPECT_NEAR(d22_xx[i], 0.0, 1e-9) << "vertex " << i;
    }
    if (ops.d12.row(i).nonZeros() > 0) {
      ++rows12;
      EXPECT_NEAR(d12_xy[i], -1.0, 1e-9) << "vertex " << i;
    }
  }
  // D_11 is kept on the y± edges (along the warp) but not on x±, D_22 the other way round
  EXPECT_EQ(rows11, 5 * 6);
  EXPECT_EQ(rows22, 7 * 4);
  EXPECT_EQ(rows12, 5 * 4);
}

TEST(BendingHessian, IsSymmetricPositiveSemidefiniteWithOnlyAffineNullModes) {
  auto spec = testing::GridScene(0.1, 0.08, 6, 5, testing::ClothMaterial());
  const Model m = testing::CompileOrDie(spec);
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(m.num_vertices, m.num_vertices);
  for (int i = 0; i < m.num_vertices; ++i) {
    for (int s = m.bending.row_start[i]; s < m.bending.row_start[i + 1]; ++s) k(i, m.bending.col[s]) = m.bending.value[s];
  }
  EXPECT_LT((k - k.transpose()).norm(), 1e-12 * k.norm());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(k);
  const Eigen::VectorXd ev = eig.eigenvalues();
  // 1, x, y are the only fields without curvature
  EXPECT_LT(std::abs(ev[2]), 1e-9 * ev.maxCoeff());
  EXPECT_GT(ev[3], 1e-6 * ev.maxCoeff());
}

// a sheet rolled onto a cylinder about the weft axis: E = ½ B1 κ² A
TEST(Bending, CylindricalBendGivesTheRigidityTimesCurvatureSquared) {
  for (bool along_warp : {true, false}) {
    Material mat = testing::ClothMaterial();
    auto spec = testing::GridScene(0.1, 0.1, 21, 21, mat);
    const Model m = testing::CompileOrDie(spec);
    State s = MakeState(m);
    const double radius = 0.05, kappa = 1.0 / radius;
    for (int i = 0; i < m.num_vertices; ++i) {
      const Eigen::Vector3d X = m.rest_positions[i];
      const double arc = along_warp ? X.x() : X.y(), other = along_warp ? X.y() : X.x();
      const double a = arc * kappa;
      const Eigen::Vector3d p(radius * std::sin(a), other, radius * (1 - std::cos(a)));
      s.x.segment<3>(3 * i) = along_warp ? p : Eigen::Vector3d(p.y(), p.x(), p.z());
    }
    const double rigidity = along_warp ? mat.bend->warp : mat.bend->weft;
    const double expected = 0.5 * rigidity * kappa * kappa * 0.1 * 0.1;
    const double e = ComputeEnergies(m, s).bending;
    // rows on the curved edges are dropped (free-edge moment is zero): O(h) in the energy
    EXPECT_NEAR(e, expected, 0.06 * expected) << (along_warp ? "warp" : "weft");
  }
}

TEST(Bending, CylindricalBendEnergyConvergesUnderRefinement) {
  double previous_error = 1e9;
  for (int n : {11, 21, 41}) {
    Material mat = testing::ClothMaterial();
    const Model m = testing::CompileOrDie(testing::GridScene(0.1, 0.1, n, n, mat));
    State s = MakeState(m);
    const double radius = 0.05;
    for (int i = 0; i < m.num_vertices; ++i) {
      const Eigen::Vector3d X = m.rest_positions[i];
      s.x.segment<3>(3 * i) = Eigen::Vector3d(radius * std::sin(X.x() / radius), X.y(), radius * (1 - std::cos(X.x() / radius)));
    }
    const double expected = 0.5 * mat.bend->warp / (radius * radius) * 0.01;
    const double error = std::abs(ComputeEnergies(m, s).bending - expected) / expected;
    EXPECT_LT(error, previous_error);
    previous_error = error;
  }
  EXPECT_LT(previous_error, 0.03);
}

TEST(Bending, ForceIsMinusTheGradientOfTheBendingEnergy) {
  Material mat = testing::ClothMaterial(true);
  auto spec = testing::GridScene(0.05, 0.04, 6, 5, mat);
  spec.gravity.setZero();
  const Model m = testing::CompileOrDie(spec);
  State s = MakeState(m);
  for (int i = 0; i < m.num_vertices; ++i) s.x[3 * i + 2] = 0.002 * std::sin(90.0 * s.x[3 * i]) * std::cos(70.0 * s.x[3 * i + 1]);
  ComputeForces(m, s, RotationUpdate::kRecompute);
  Eigen::VectorXd bending_force = Eigen::VectorXd::Zero(3 * m.num_vertices);
  for (int i = 0; i < m.num_vertices; ++i) {
    for (int k = m.bending.row_start[i]; k < m.bending.row_start[i + 1]; ++k) {
      bending_force.segment<3>(3 * i) -= m.bending.value[k] * s.x.segment<3>(3 * m.bending.col[k]);
    }
  }
  const double h = 1e-8;
  for (int dof = 0; dof < 3 * m.num_vertices; dof += 7) {
    State p = s, q = s;
    p.x[dof] += h;
    q.x[dof] -= h;
    const double fd = -(ComputeEnergies(m, p).bending - ComputeEnergies(m, q).bending) / (2 * h);
    EXPECT_NEAR(fd, bending_force[dof], 1e-6 * bending_force.cwiseAbs().maxCoeff()) << "dof " << dof;
  }
}

}  // namespace
}  // namespace fabric::sim
