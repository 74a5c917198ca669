#include "fabric/sim/step.h"

#include "cholmod_solver.h"
#include "contact.h"
#include "fabric/config.h"
#include "fabric/sim/forces.h"
#include "system.h"

namespace fabric::sim {

void ResetFilterToPins(const Model& model, State& state) noexcept {
  for (int i = 0; i < model.num_vertices; ++i) {
    state.filter[i] = model.is_pinned[i] ? FilterKind::kFixed : FilterKind::kFree;
  }
  state.z.setZero();
}

void PredictVelocityChange(const Model& model, const State& state, Eigen::VectorXd& guess) noexcept {
  if (model.solver.warm_start) {
    guess = 2.0 * state.dv - state.dv_before;
  } else {
    guess.setZero();
  }
}

namespace {

bool AllFinite(const Eigen::VectorXd& v) noexcept { return v.allFinite(); }

// no cloth gains 1000 m/s in one step: a solve that says so has failed
constexpr double kMaxVelocityChange = 1e3;

}  // namespace

StepStatus Step(const Model& model, State& state) noexcept {
  const double h = model.dt;
  const Components& c = model.components;
  state.membrane_coeff = h * model.material.damping.stretch + h * h;
  state.bending_coeff = c.bending ? h * model.material.damping.bend + h * h : 0.0;

  // forces at the start of the step: membrane, bending, gravity
  // fingertips first: contact vertices are moved onto the spheres before the forces
  if (c.fingers) internal::DetectContacts(model, state);
  ComputeForces(model, state, RotationUpdate::kRecompute);
  if (c.fingers) internal::ApplyFriction(model, state);
  // b = h (f0 + h ∂f/∂x v0) with the viscous forces -τ K v folded in: -(h τ + h²) K v0
  // and the viscous forces -τ K v0 added to the reported force
  state.rhs = h * state.force;
  internal::AddVelocityTerms(model, state);

  if (c.fingers) state.rhs += h * state.friction;

  // constraints: pins, then the fingertip contacts
  ResetFilterToPins(model, state);
  if (c.fingers) internal::ApplyContactFilter(model, state);

  // solve A dv = b under the filter
  PredictVelocityChange(model, state, state.dv_before);
  state.dv.swap(state.dv_before);  // dv: the guess; dv_before: the last step's change
  StepStatus status = StepStatus::kOk;
  const bool definite = internal::BuildPreconditioner(model, state);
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
  if (!Rejected(status) && !AllFinite(state.dv)) status = StepStatus::kNonFinite;
  if (!Rejected(status) && state.dv.cwiseAbs().maxCoeff() > kMaxVelocityChange) status = StepStatus::kDiverged;
  if (Rejected(status)) {
    // reject: positions and velocities stay as they were, the warm start is dropped
    state.dv.setZero();
    state.dv_before.setZero();
    state.reaction.setZero();
    state.last_status = status;
    ++state.rejected_steps;
    return status;
  }

  // constraint reactions: λ = (I - S)(A dv - b), the force is λ / h
  if (c.pins || c.fingers) internal::ComputeReactions(model, state);
  if (c.fingers) internal::FinishContacts(model, state);

  // velocity and position update
  state.v += state.dv;
  state.x += h * state.v;
  state.time += h;
  ++state.steps;
  state.last_status = status;
  return status;
}

}  // namespace fabric::sim
