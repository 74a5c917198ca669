#include "fabric/sim/step.h"

#include "cholmod_solver.h"
#include "fabric/config.h"
#include "fabric/sim/membrane.h"
#include "system.h"

namespace fabric::sim {

void ResetFilterToPins(const Model& model, State& state) noexcept {
  for (int i = 0; i < model.num_vertices; ++i) {
    state.filter[i] = model.is_pinned[i] ? FilterKind::kFixed : FilterKind::kFree;
  }
  state.z.setZero();
}

namespace {

// rotations, elastic forces and the membrane blocks R K R', in one pass over the triangles
void AssembleMembrane(const Model& model, State& state) noexcept {
  for (auto& block : state.stiffness_blocks) block.setZero();
  for (int t = 0; t < model.num_triangles; ++t) {
    const MembraneElement& e = model.elements[t];
    // gather
    Vector9d x;
    for (int k = 0; k < 3; ++k) x.segment<3>(3 * k) = state.x.segment<3>(3 * e.v[k]);
    // rotation of the polar decomposition (kept from the last step if the triangle collapsed)
    const Matrix32d R = PolarRotation(e, x.segment<3>(0), x.segment<3>(3), x.segment<3>(6),
                                      state.rotation[t]);
    state.rotation[t] = R;
    // f = -R K (R'x - p), scattered
    const Vector9d f = MembraneForce(e, R, x);
    for (int k = 0; k < 3; ++k) state.force.segment<3>(3 * e.v[k]) += f.segment<3>(3 * k);
    // stiffness blocks R K_ab R' into their preallocated slots
    for (int a = 0; a < 3; ++a) {
      const Eigen::Matrix<double, 3, 2> rk0 = R * e.stiffness.block<2, 2>(2 * a, 0);
      const Eigen::Matrix<double, 3, 2> rk1 = R * e.stiffness.block<2, 2>(2 * a, 2);
      const Eigen::Matrix<double, 3, 2> rk2 = R * e.stiffness.block<2, 2>(2 * a, 4);
      state.stiffness_blocks[e.slot[3 * a + 0]].noalias() += rk0 * R.transpose();
      state.stiffness_blocks[e.slot[3 * a + 1]].noalias() += rk1 * R.transpose();
      state.stiffness_blocks[e.slot[3 * a + 2]].noalias() += rk2 * R.transpose();
    }
  }
}

bool AllFinite(const Eigen::VectorXd& v) noexcept { return v.allFinite(); }

}  // namespace

StepStatus Step(const Model& model, State& state) noexcept {
  const double h = model.dt;
  const Components& c = model.components;
  state.membrane_coeff = h * model.material.damping.stretch + h * h;
  state.bending_coeff = c.bending ? h * model.material.damping.bend + h * h : 0.0;

  // forces at the start of the step: membrane, bending, gravity
  state.force.setZero();
  AssembleMembrane(model, state);
  if (c.bending) internal::AddBendingProduct(model, -1.0, state.x, state.force);
  if (c.gravity) {
    for (int i = 0; i < model.num_vertices; ++i) {
      state.force.segment<3>(3 * i) += model.mass[i] * model.gravity;
    }
  }
  // b = h (f0 + h ∂f/∂x v0) with the viscous forces -τ K v folded in: -(h τ + h²) K v0
  state.rhs = h * state.force;
  internal::AddMembraneProduct(model, state, -state.membrane_coeff, state.v, state.rhs);
  if (c.bending) internal::AddBendingProduct(model, -state.bending_coeff, state.v, state.rhs);
  if (c.membrane_damping) {
    internal::AddMembraneProduct(model, state, -model.material.damping.stretch, state.v, state.force);
  }
  if (c.bending_damping) {
    internal::AddBendingProduct(model, -model.material.damping.bend, state.v, state.force);
  }

  // constraints: pins (fingers add theirs before the solve)
  ResetFilterToPins(model, state);

  // solve A dv = b under the filter
  if (!model.solver.warm_start) state.dv.setZero();
  StepStatus status = StepStatus::kOk;
  const bool definite = internal::BuildBlockJacobi(model, state);
  if (!definite || !AllFinite(state.rhs)) {
    status = definite ? StepStatus::kNonFinite : StepStatus::kIndefinite;
#if FABRIC_WITH_SUITESPARSE
  } else if (model.solver.linear_solver == LinearSolverType::kCholmod && state.cholmod) {
    state.last_solve = SolveStats{};
    if (!state.cholmod->Solve(model, state)) {
      status = StepStatus::kIndefinite;
    } else {
      state.last_solve.converged = true;
    }
#endif
  } else {
    state.last_solve = internal::SolvePcg(model, state);
    if (state.last_solve.indefinite) {
      status = StepStatus::kIndefinite;
    } else if (!state.last_solve.converged) {
      status = StepStatus::kNotConverged;
    }
  }
  if (status != StepStatus::kIndefinite && !AllFinite(state.dv)) status = StepStatus::kNonFinite;
  if (status == StepStatus::kIndefinite || status == StepStatus::kNonFinite) {
    // reject: positions and velocities stay as they were, the warm start is dropped
    state.dv.setZero();
    state.reaction.setZero();
    state.last_status = status;
    ++state.rejected_steps;
    return status;
  }

  // constraint reactions: λ = (I - S)(A dv - b), the force is λ / h
  if (c.pins) {
    internal::MultiplySystem(model, state, state.dv, state.residual_full);
    state.residual_full -= state.rhs;
    state.reaction = state.residual_full;
    internal::ApplyComplementFilter(state, state.reaction);
    state.reaction /= h;
  }

  // velocity and position update
  state.v += state.dv;
  state.x += h * state.v;
  state.time += h;
  ++state.steps;
  state.last_status = status;
  return status;
}

}  // namespace fabric::sim
