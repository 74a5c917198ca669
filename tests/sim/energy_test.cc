#include "fabric/sim/energy.h"

#include <random>

#include <gtest/gtest.h>

#include "fabric/sim/step.h"
#include "test_scenes.h"

namespace fabric::sim {
namespace {

// a free cloth (no pins, no gravity) released from a random deformation with a random velocity
State Released(const Model& m, unsigned seed) {
  State s = MakeState(m);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < s.x.size(); ++i) {
    s.x[i] += 5e-4 * n(rng);
    s.v[i] = 0.05 * n(rng);
  }
  return s;
}

SceneSpec FreeCloth() {
  auto spec = testing::GridScene(0.1, 0.1, 12, 12, testing::ClothMaterial());
  spec.gravity.setZero();
  spec.solver.tolerance = 1e-10;
  spec.solver.velocity_tolerance = 0.0;
  spec.solver.max_iterations = 2000;
  return spec;
}

TEST(Conservation, LinearMomentumIsConservedWithoutPinsOrGravity) {
  const Model m = testing::CompileOrDie(FreeCloth());
  State s = Released(m, 11);
  const Eigen::Vector3d p0 = LinearMomentum(m, s);
  const double scale = m.total_mass() * MaxSpeed(s);
  for (int k = 0; k < 200; ++k) ASSERT_EQ(Step(m, s), StepStatus::kOk);
  // exact in exact arithmetic; here to the PCG tolerance
  EXPECT_LT((LinearMomentum(m, s) - p0).norm(), 1e-7 * scale);
}

TEST(Conservation, AngularMomentumIsNearlyConserved) {
  const Model m = testing::CompileOrDie(FreeCloth());
  State s = MakeState(m);
  // spin an unstrained sheet about its centre
  for (int i = 0; i < m.num_vertices; ++i) {
    const Eigen::Vector3d r = s.x.segment<3>(3 * i) - Eigen::Vector3d(0.05, 0.05, 0);
    s.v.segment<3>(3 * i) = Eigen::Vector3d(0, 0, 2.0).cross(r);
  }
  const Eigen::Vector3d l0 = AngularMomentum(m, s);
  for (int k = 0; k < 200; ++k) ASSERT_EQ(Step(m, s), StepStatus::kOk);
  // backward Euler evaluates the forces at the end of the step but integrates the torque
  // about the start positions, so it keeps angular momentum only to O(h ω)
  EXPECT_LT((AngularMomentum(m, s) - l0).norm(), 1e-2 * l0.norm());
}

// a smooth out-of-plane mode with a little stretch, so that backward Euler's own damping of
// high frequencies does not dominate
State SmoothlyDisplaced(const Model& m) {
  State s = MakeState(m);
  const double pi = 3.14159265358979;
  for (int i = 0; i < m.num_vertices; ++i) {
    const Eigen::Vector3d X = m.rest_positions[i];
    s.x[3 * i] *= 1.002;
    s.x[3 * i + 2] = 0.003 * std::sin(pi * X.x() / 0.1) * std::sin(pi * X.y() / 0.1);
  }
  return s;
}

TEST(Conservation, EnergyDoesNotGrowWithoutDampingAndDecaysFasterWithIt) {
  double final_energy[2] = {0, 0};
  for (bool damping : {false, true}) {
    auto spec = FreeCloth();
    if (damping) spec.material.damping = {0.01, 0.05};
    const Model m = testing::CompileOrDie(spec);
    State s = SmoothlyDisplaced(m);
    const double e0 = ComputeEnergies(m, s).total();
    double previous = e0;
    for (int k = 0; k < 300; ++k) {
      ASSERT_EQ(Step(m, s), StepStatus::kOk);
      const double e = ComputeEnergies(m, s).total();
      // backward Euler only removes energy; allow round-off of the nonlinear rotation update
      EXPECT_LE(e, previous * (1 + 1e-6)) << "step " << k;
      previous = e;
    }
    final_energy[damping] = previous / e0;
  }
  EXPECT_LT(final_energy[0], 1.0);
  EXPECT_LT(final_energy[1], 0.5 * final_energy[0]);
}

}  // namespace
}  // namespace fabric::sim
