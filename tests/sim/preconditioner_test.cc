// The SSOR preconditioner (Eisenstat's trick on the filtered system) and block Jacobi solve the
// same filtered system: both agree with the CHOLMOD reference step by step, through pins,
// one-axis contact filters and stuck (fixed) contact vertices, and SSOR does it in fewer
// iterations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fabric/sim/contact.h"
#include "system.h"
#include "test_scenes.h"

namespace fabric::sim {
namespace {

// a pinned cloth with a fingertip pressing into it while it strokes (SlowStrokingFinger)
SceneSpec PressAndStroke(LinearSolverType solver, PreconditionerType pc, double omega) {
  auto spec = testing::PinnedDampedCloth(0.1, 12);
  spec.solver.linear_solver = solver;
  spec.solver.preconditioner = pc;
  spec.solver.ssor_omega = omega;
  spec.solver.tolerance = 1e-12;
  spec.solver.velocity_tolerance = 0.0;
  spec.solver.max_iterations = 5000;
  spec.fingers = {testing::SlowStrokingFinger()};
  return spec;
}

struct Outcome {
  State state;
  long iterations = 0;
  long contact_steps = 0;
};

Outcome RunSteps(const SceneSpec& spec, int steps) {
  const Model m = testing::CompileOrDie(spec);
  Outcome run{MakeState(m)};
  for (int k = 0; k < steps; ++k) {
    SetFingersFromPaths(m, run.state);
    EXPECT_EQ(Step(m, run.state), StepStatus::kOk) << "step " << k;
    run.iterations += run.state.last_solve.iterations;
    if (!run.state.contact_vertices.empty()) ++run.contact_steps;
  }
  return run;
}

class Preconditioner : public ::testing::TestWithParam<double> {};

TEST_P(Preconditioner, SsorAndBlockJacobiAgreeWithCholmodThroughContact) {
  const double omega = GetParam();
  constexpr int kSteps = 160;
  const Outcome ref = RunSteps(PressAndStroke(LinearSolverType::kCholmod, PreconditionerType::kSsor, omega), kSteps);
  const Outcome ssor = RunSteps(PressAndStroke(LinearSolverType::kPcg, PreconditionerType::kSsor, omega), kSteps);
  const Outcome jacobi = RunSteps(PressAndStroke(LinearSolverType::kPcg, PreconditionerType::kBlockJacobi, omega), kSteps);
  ASSERT_GT(ref.contact_steps, kSteps / 2) << "the fingertip must be in contact for most steps";
  std::printf("%ld of %d steps in contact\n", ref.contact_steps, kSteps);
  for (const Outcome* run : {&ssor, &jacobi}) {
    EXPECT_LT((run->state.x - ref.state.x).norm(), 1e-9 * ref.state.x.norm());
    EXPECT_LT((run->state.v - ref.state.v).norm(), 1e-6 * ref.state.v.norm());
    EXPECT_LT((run->state.reaction - ref.state.reaction).norm(), 1e-6 * ref.state.reaction.norm());
  }
  std::printf("omega %.2f: PCG iterations over %d steps: ssor %ld, block jacobi %ld\n", omega, kSteps,
              ssor.iterations, jacobi.iterations);
  EXPECT_LT(ssor.iterations, jacobi.iterations);
}

INSTANTIATE_TEST_SUITE_P(Omegas, Preconditioner, ::testing::Values(0.7, 1.0, 1.5));

// BuildSsor's blocks against their definition, vertex by vertex: P_i = ω D̂_i⁻¹ S_i and G_i =
// ((2 - ω) / ω) S_i A_ii S_i, D̂_i = S_i A_ii S_i + I - S_i, A_ii = c_m K_ii + (m_i + c_b K_b,ii) I.
// The free vertices are built four to a register, so this also checks the lanes' transposes.
TEST(SsorBlocks, MatchTheirDefinitionOnFreePinnedAndContactVertices) {
  const Model m = testing::CompileOrDie(PressAndStroke(LinearSolverType::kPcg, PreconditionerType::kSsor, 1.2));
  State s = MakeState(m);
  // on to the first step with a sliding contact (S = I - n n' on its vertex)
  auto sliding = [&] {
    return std::any_of(s.filter.begin(), s.filter.end(),
                       [](FilterKind f) { return f == FilterKind::kOneAxis || f == FilterKind::kTwoAxes; });
  };
  for (int k = 0; k < 160 && !sliding(); ++k) {
    SetFingersFromPaths(m, s);
    ASSERT_EQ(Step(m, s), StepStatus::kOk) << "step " << k;
  }
  ASSERT_TRUE(sliding()) << "the fingertip must slide on some vertex";
  ASSERT_TRUE(internal::BuildPreconditioner(m, s));
  int kinds[4] = {0, 0, 0, 0};
  const double omega = m.solver.ssor_omega, g_scale = (2.0 - omega) / omega;
  for (int i = 0; i < m.num_vertices; ++i) {
    ++kinds[static_cast<int>(s.filter[i])];
    Eigen::Matrix3d a = s.membrane_coeff * internal::MembraneDiagonal(m, s, i);
    a.diagonal().array() += internal::DiagonalAdd(m, s, i);
    const Eigen::Matrix3d filter = internal::FilterMatrix(s, i);
    const Eigen::Matrix3d sas = filter * a * filter;
    const Eigen::Matrix3d d = sas + Eigen::Matrix3d::Identity() - filter;
    const Eigen::Matrix3d g = g_scale * sas;
    // P_i D̂_i = ω S_i (S_i commutes with D̂_i), checked as a residual: the inverse of a block this
    // ill-conditioned (an out-of-plane stiffness 1e-2 of the in-plane one) moves by more than
    // its round-off, the residual does not
    const Eigen::Matrix3d p = s.ssor_precond[i].topRows<3>();
    EXPECT_LE((p * d - omega * filter).norm(), 1e-13 * p.norm() * d.norm()) << "vertex " << i;
    EXPECT_LE((p - p.transpose()).norm(), 1e-13 * p.norm()) << "vertex " << i;
    EXPECT_LE((s.ssor_diag[i].topRows<3>() - g).norm(), 1e-14 * g.norm()) << "vertex " << i;
    EXPECT_TRUE(s.ssor_precond[i].row(3).isZero(0.0) && s.ssor_diag[i].row(3).isZero(0.0)) << "vertex " << i;
  }
  EXPECT_GT(kinds[static_cast<int>(FilterKind::kFree)], 4);
  EXPECT_GT(kinds[static_cast<int>(FilterKind::kFixed)], 0);
}

// A diagonal block that is not positive definite (a free vertex, built in a register's lane) or
// not finite (a pinned one, whose blocks are zero) makes BuildSsor say so
TEST(SsorBlocks, RefuseAnIndefiniteOrNonFiniteDiagonalBlock) {
  const Model m = testing::CompileOrDie(PressAndStroke(LinearSolverType::kPcg, PreconditionerType::kSsor, 1.2));
  State s = MakeState(m);
  ASSERT_EQ(Step(m, s), StepStatus::kOk);
  ASSERT_TRUE(internal::BuildPreconditioner(m, s));
  auto diagonal_block = [&](State& state, int i) -> PackedBlock& {
    return state.stiffness_blocks[m.pattern.block[m.pattern.diag[i]]];
  };
  const int free_vertex = m.num_vertices / 2 + 3, pinned = m.pinned.front();
  ASSERT_EQ(s.filter[free_vertex], FilterKind::kFree);
  ASSERT_EQ(s.filter[pinned], FilterKind::kFixed);
  {
    State bad = s;
    // c_m K_ii + m_i I with K_ii = -(1000 m_i / c_m) I: negative definite
    diagonal_block(bad, free_vertex).topRows<3>() =
        -1e3 * m.mass[free_vertex] / bad.membrane_coeff * Eigen::Matrix3d::Identity();
    EXPECT_FALSE(internal::BuildPreconditioner(m, bad));
  }
  {
    State bad = s;
    diagonal_block(bad, pinned)(1, 1) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(internal::BuildPreconditioner(m, bad));
  }
}

TEST(PreconditionerOptions, RelaxationOutsideTheOpenIntervalIsRefused) {
  SolverOptions o;
  std::string error;
  for (double omega : {2.0, -1.0, -1e-300, 1.0 / 0.0, 0.0 / 0.0}) {
    o.ssor_omega = omega;
    EXPECT_FALSE(o.IsValid(&error)) << omega;
    EXPECT_NE(error.find("ssor_omega"), std::string::npos);
  }
  for (double omega : {0.0, 1e-3, 1.5, 1.999}) {  // 0: by the mesh's size
    o.ssor_omega = omega;
    EXPECT_TRUE(o.IsValid(&error)) << omega;
  }
}

TEST(PreconditionerOptions, DefaultRelaxationFollowsTheMeasuredOptimumWithTheMeshSize) {
  // the measured points (scene.h), the interpolation between them, the ends kept outside
  EXPECT_DOUBLE_EQ(DefaultSsorOmega(16 * 16), 1.2);
  EXPECT_DOUBLE_EQ(DefaultSsorOmega(32 * 32), 1.3);
  EXPECT_DOUBLE_EQ(DefaultSsorOmega(64 * 64), 1.6);
  EXPECT_DOUBLE_EQ(DefaultSsorOmega(128 * 128), 1.8);
  EXPECT_NEAR(DefaultSsorOmega(45 * 45), 1.3 + 0.3 * std::log2(45.0 / 32.0), 1e-12);
  EXPECT_DOUBLE_EQ(DefaultSsorOmega(3 * 3), 1.2);
  EXPECT_DOUBLE_EQ(DefaultSsorOmega(0), 1.2);
  EXPECT_DOUBLE_EQ(DefaultSsorOmega(1000 * 1000), 1.8);
  double last = 0.0;
  for (int side = 2; side <= 300; ++side) {
    const double omega = DefaultSsorOmega(side * side);
    EXPECT_GE(omega, last) << side;
    EXPECT_TRUE(omega > 0.0 && omega < 2.0) << side;
    last = omega;
  }
}

TEST(PreconditionerOptions, CompileResolvesTheDefaultRelaxationAndKeepsAGivenOne) {
  auto spec = testing::PinnedDampedCloth(0.1, 12);
  spec.solver.ssor_omega = 0.0;
  auto by_size = Compile(spec);
  ASSERT_TRUE(by_size.ok()) << by_size.error();
  EXPECT_DOUBLE_EQ(by_size.value().solver.ssor_omega, DefaultSsorOmega(by_size.value().num_vertices));
  spec.solver.ssor_omega = 1.05;
  auto given = Compile(spec);
  ASSERT_TRUE(given.ok()) << given.error();
  EXPECT_DOUBLE_EQ(given.value().solver.ssor_omega, 1.05);
}

}  // namespace
}  // namespace fabric::sim
