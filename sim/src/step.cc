#include "fabric/sim/step.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include "cholmod_solver.h"
#include "contact.h"
#include "energy_guard.h"
#include "fabric/config.h"
#include "fabric/sim/forces.h"
#include "parallel.h"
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

using internal::AllFinite;

// no cloth gains 1000 m/s in one step: a solve that says so has failed
constexpr double kMaxVelocityChange = 1e3;

// The plane start (State::start_in_plane) costs the first pass over A's rows a third product,
// Â d, about two thirds of an iteration at 32², and pays where the motion changed: after a
// contact is caught or let go of, the extrapolation is poor for a few steps (in the figure-8
// scene at 32², 13.4 iterations two steps after such an event with the plane, 16.3 without).
// Elsewhere it saves 0.3 iterations a step, less than it costs. So it is taken after a step
// that needed more than kPlaneAfter times the running mean of the iterations, a mean over
// about kTypicalSteps steps (fabric-bench scaling --per-step: bench/README.md), or whose
// extrapolation was poor (PoorStart in sim/src/pcg_start.cc: the motion changed, and the next
// steps' extrapolations carry that change).
constexpr double kPlaneAfter = 1.3;
constexpr double kTypicalSteps = 16.0;

// Contacts let go (and solves repeated) per step at most; a pull left after them is let go at
// the end of the step, for the next one.
constexpr int kReleasePasses = 3;
// Below this fraction of the energies involved, a growth is round-off.
constexpr double kRoundOff = 1e-10;

bool SameVector(const Eigen::VectorXd& a, const Eigen::VectorXd& b) noexcept {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0;
}

// True when the step solves with the CHOLMOD reference instead of the PCG.
bool UsesCholmod(const Model& model, const State& state) noexcept {
#if FABRIC_WITH_SUITESPARSE
  return model.solver.linear_solver == LinearSolverType::kCholmod && state.cholmod;
#else
  (void)model;
  (void)state;
  return false;
#endif
}

// True when the PCG with SSOR solves: it makes b itself, in its first pass over A's rows.
bool UsesSsorPcg(const Model& model, const State& state) noexcept {
  return !UsesCholmod(model, state) && model.solver.preconditioner == PreconditionerType::kSsor;
}

// Solves A dv = b under the filter with the solver the model asks for; dv holds the warm start,
// state.impulse b's part without the velocity terms, which this completes into state.rhs.
StepStatus Solve(const Model& model, State& state) noexcept {
  StepStatus status = StepStatus::kOk;
  const bool definite = internal::BuildPreconditioner(model, state);
  if (definite && !UsesSsorPcg(model, state)) internal::CompleteRhs(model, state);
  // b is finite when its parts are and K v0 did not overflow (checked after the solve)
  if (!definite || !AllFinite(state.impulse) || !AllFinite(state.v)) {
    status = definite ? StepStatus::kNonFinite : StepStatus::kIndefinite;
#if FABRIC_WITH_SUITESPARSE
  } else if (UsesCholmod(model, state)) {
    state.last_solve = SolveStats{};
    if (!state.cholmod->Solve(model, state)) {
      status = StepStatus::kIndefinite;
    } else {
      state.last_solve.converged = true;
    }
#endif
  } else {
    const SolveStats before = state.last_solve;
    state.last_solve = internal::SolvePcg(model, state);
    // a second solve of the same step adds to the first
    state.last_solve.iterations += before.iterations;
    state.last_solve.solves += before.solves;
    state.last_solve.poor_start = state.last_solve.poor_start || before.poor_start;
    if (state.last_solve.indefinite) {
      status = StepStatus::kIndefinite;
    } else if (!state.last_solve.converged) {
      status = StepStatus::kNotConverged;
    }
  }
  if (definite && !AllFinite(state.rhs)) status = StepStatus::kNonFinite;
  return status;
}

// constraint reactions: λ = (I - S)(A dv - b), the force is λ / h
void Reactions(const Model& model, State& state) noexcept {
  if (model.components.pins || model.components.fingers) internal::ComputeReactions(model, state);
}

// The trial end of the step from state.dv: v1 = v + dv, x1 = x + h v1.
void MakeTrial(const Model& model, State& state) noexcept {
  state.trial_v = state.v + state.dv;
  state.trial_x = state.x + model.dt * state.trial_v;
}

// Work the constraints do on the cloth over the step: h Σ (λ + friction)·v1 (pins do none, a
// contact's reaction works along the finger's velocity, which its vertex has after the step).
double ConstraintWork(const Model& model, const State& state) noexcept {
  double w = 0.0;
  for (int i : state.contact_vertices) {
    w += (state.reaction.segment<3>(3 * i) + state.friction.segment<3>(3 * i)).dot(state.trial_v.segment<3>(3 * i));
  }
  return model.dt * w;
}

struct EndEnergy {
  double elastic = 0.0;  // membrane + bending
  double total = 0.0;
};

// Energy at the trial end, with the polar rotations there (stored in state.trial_rotation) and
// K_b x1 (in state.guard_bending: the next step's bending force, if this trial is committed).
EndEnergy TrialEnergy(const Model& model, State& state) noexcept {
  // halves of the triangle batches and of the vertices, on two threads when the state has a worker
  EndEnergy part[2];
  internal::RunParts(state, [&](int k) {
    const int batches = static_cast<int>(model.split.lanes.size());
    const internal::Range t = internal::Half(batches, k), v = internal::Half(model.num_vertices, k);
    part[k].elastic =
        internal::MembraneEnergyPolar(model, state.trial_x, state.rotation, state.trial_rotation,
                                      state.trial_stress.data(), t.begin, t.end);
    if (model.components.bending) {
      part[k].elastic +=
          internal::BendingEnergyAndProduct(model, state.trial_x, state.guard_bending, v.begin, v.end);
    }
    part[k].total = part[k].elastic + internal::KineticEnergy(model, state.trial_v, v.begin, v.end) +
                    internal::GravitationalEnergy(model, state.trial_x, v.begin, v.end);
  });
  return EndEnergy{part[0].elastic + part[1].elastic, part[0].total + part[1].total};
}

// The energy guard, after the solve and the reactions, before FinishContacts. Backward Euler
// with this linearisation loses energy (numerical and viscous damping), so
//   E1 - E0 <= W  (E: kinetic + membrane + bending + gravitational; W: the constraints' work),
// up to round-off; what breaks it is an unconverged solve (its residual acts as a force that
// works on the cloth) or the linearisation itself (large rotations in one stiff step). The
// growth beyond W goes on a ledger, paid back by later dissipation but never credited below
// -budget; a step that takes the ledger beyond +budget is corrected:
//  1. an unconverged PCG solve is continued from its iterate with up to rescue_iterations more
//     iterations (a converged solve is what the dissipation argument assumes);
//  2. if the energy still grows beyond the budget, the free velocities (the filtered part: not
//     the pins, not what a contact prescribes) are scaled by s in [0, 1) and the positions follow
//     (x1 = x0 + h v1(s)), with s from the line between E(0) and E(1) (E(s) is about convex:
//     kinetic energy and the stretch of a linearised rotation both grow as s²), halved until
//     E(s) is within budget (at most three tries), else s = 0. This is a damping of this step's
//     motion only: it removes the excess of a linearisation that turned too far (the stiff,
//     light 5 ms cell). Where E(0) >= E(1), the growth comes from what the constraints
//     prescribe and damping cannot remove it: the step is kept as solved, reported, and its
//     growth counted in EnergyGuardStats::unresolved.
// The step is taken, not rejected: a rejected step would meet the same state and the same
// linearisation again (cell (b) of the stability matrix grows in a converged step), and time
// has to advance under a haptic loop. After a rescue the reactions are those of the longer
// solve; after damping they stay those of the solve (see there).
StepStatus GuardEnergy(const Model& model, State& state, double e0, double e0_scale, StepStatus status,
                       double& elastic1) noexcept {
  EnergyGuardStats& g = state.guard;
  MakeTrial(model, state);
  double work = ConstraintWork(model, state);
  EndEnergy e1 = TrialEnergy(model, state);
  auto excess_of = [&](const EndEnergy& e, double w) { return e.total - e0 - w; };
  double excess = excess_of(e1, work);
  g.last_excess = excess;
  elastic1 = e1.elastic;
  const double round_off = kRoundOff * (e0_scale + std::abs(e1.total) + std::abs(work));
  const double allowance = std::max(0.0, g.budget - g.ledger) + round_off;
  if (std::isfinite(excess) && excess <= allowance) {
    g.ledger = std::max(-g.budget, g.ledger + excess);
    return status;
  }
  ++g.fired;

  // 1. rescue: the PCG continued from its iterate
  if (status == StepStatus::kNotConverged && !UsesCholmod(model, state) && model.solver.rescue_iterations > 0) {
    state.trial_dv = state.dv;
    const SolveStats first = state.last_solve;
    // one long run: restarting CG every max_iterations would throw its Krylov space away
    const SolveStats s = internal::SolvePcg(model, state, model.solver.rescue_iterations);
    const int used = s.iterations;
    const bool ok = !s.indefinite && AllFinite(state.dv);
    if (!ok) {
      state.dv = state.trial_dv;  // keep the first solve
      state.last_solve = first;
    } else {
      state.last_solve.iterations = first.iterations + used;
      state.last_solve.initial_residual = first.initial_residual;
      Reactions(model, state);
      MakeTrial(model, state);
      work = ConstraintWork(model, state);
      e1 = TrialEnergy(model, state);
      excess = excess_of(e1, work);
      elastic1 = e1.elastic;
      if (std::isfinite(excess) && excess <= allowance) {
        ++g.rescued;
        g.ledger = std::max(-g.budget, g.ledger + excess);
        return StepStatus::kEnergyGrowth;
      }
    }
  }

  // 2. damping of the free velocities: v1(s) = v1 - (1 - s) u, u = S v1. Where the growth comes
  // from what the constraints prescribe (a contact vertex pushed several millimetres in one
  // step: the linearisation of its triangles), stopping the free motion only adds stretch,
  // E(0) > E(1): the step is then kept as solved, reported, and its growth counted unresolved.
  const double target = e0 + work + allowance;
  Eigen::VectorXd& u = state.trial_dv;  // scratch
  u = state.v + state.dv;
  internal::ApplyFilter(model, state, u);
  auto trial_at = [&](double s) {
    state.trial_v = state.v + state.dv - (1.0 - s) * u;
    state.trial_x = state.x + model.dt * state.trial_v;
    return TrialEnergy(model, state);
  };
  const EndEnergy zero = trial_at(0.0);
  double s = 1.0;
  EndEnergy best = e1;
  if (zero.total < e1.total) {
    s = 0.0;
    best = zero;
    if (zero.total < target) {
      double trial = (target - zero.total) / (e1.total - zero.total);
      for (int k = 0; k < 3; ++k, trial *= 0.5) {
        const EndEnergy e = trial_at(trial);
        if (e.total <= target) {
          s = trial;
          best = e;
          break;
        }
      }
    }
  }
  if (s == 1.0 || s == 0.0) best = trial_at(s);  // the trial state and rotations of s
  if (s < 1.0) ++g.damped;
  // the corrected step: dv(s). The reactions stay those of the solve: the damping is an extra
  // viscosity of the free motion that no finger exerts (recomputed from dv(s), a stiff cloth
  // whose free motion stopped would need a huge force to follow a contact), and the constrained
  // velocities, along which they work, are the solve's
  state.dv = state.trial_v - state.v;
  work = ConstraintWork(model, state);
  excess = best.total - e0 - work;
  if (excess > allowance) g.unresolved += excess - allowance;
  g.ledger = std::clamp(g.ledger + excess, -g.budget, g.budget);
  elastic1 = best.elastic;
  return StepStatus::kEnergyGrowth;
}

// The clock of State::time_phases: read only when the caller asked for the phases
class PhaseClock {
 public:
  explicit PhaseClock(bool on) noexcept : on_(on), start_(Now()) {}
  std::chrono::steady_clock::time_point Now() const noexcept {
    return on_ ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
  }
  // marks the end of the update phase
  void UpdateDone() noexcept { update_end_ = Now(); }
  // the solver's call, its time added to the PCG phase
  StepStatus Solve(const Model& model, State& state) noexcept {
    const auto begin = Now();
    const StepStatus status = ::fabric::sim::Solve(model, state);
    pcg_ += Now() - begin;
    return status;
  }
  // writes the phases (the step ends)
  void Finish(State& state) const noexcept {
    if (!on_) return;
    using Micros = std::chrono::duration<double, std::micro>;
    const double update = Micros(update_end_ - start_).count(), pcg = Micros(pcg_).count();
    state.phases = StepPhases{update, pcg, Micros(Now() - update_end_).count() - pcg};
  }

 private:
  bool on_;
  std::chrono::steady_clock::time_point start_, update_end_;
  std::chrono::steady_clock::duration pcg_{};
};

}  // namespace

StepStatus Step(const Model& model, State& state) noexcept {
  PhaseClock clock(state.time_phases);
  const double h = model.dt;
  const Components& c = model.components;
  const bool guard = model.solver.energy_guard;
  state.membrane_coeff = h * model.material.damping.stretch + h * h;
  state.bending_coeff = c.bending ? h * model.material.damping.bend + h * h : 0.0;
  ++state.guard_stamp;
  // the rotations and K_b x the guard computed at the end of the last step are those of
  // state.x, unless the caller moved the cloth since
  const bool reuse = guard && state.guard_valid && SameVector(state.x, state.guard_x);
  state.guard_valid = false;

  // forces at the start of the step: membrane, bending, gravity
  // fingertips first: contact vertices are moved onto the spheres before the forces
  if (c.fingers) internal::DetectContacts(model, state);
  double elastic0 = 0.0;
  if (reuse) {
    // only the triangles around the contact vertices moved since the guard's polar rotations
    elastic0 = state.guard_elastic + internal::RefreshAroundContacts(model, state);
    ComputeForces(model, state, RotationUpdate::kFrozen, Tangent::kWithGeometric,
                  c.bending ? &state.guard_bending : nullptr, /*guard_stress=*/true);
  } else {
    ComputeForces(model, state, RotationUpdate::kRecompute);
    if (guard) {
      elastic0 = internal::MembraneEnergyWith(model, state.rotation, state.x) + internal::BendingEnergy(model, state.x);
    }
  }
  clock.UpdateDone();
  double e0 = 0.0, e0_scale = 0.0;
  if (guard) {
    const double gravitational = internal::GravitationalEnergy(model, state.x);
    e0 = elastic0 + gravitational + internal::KineticEnergy(model, state.v);
    e0_scale = std::abs(elastic0) + std::abs(gravitational) + std::abs(e0);
  }
  if (c.fingers) internal::ApplyFriction(model, state);
  // b = h (f0 + h ∂f/∂x v0) with the viscous forces -τ K v folded in: impulse - (h τ + h²) K v0,
  // completed by Solve (the viscous force is not part of state.force)
  state.impulse = h * state.force;
  if (c.fingers) state.impulse += h * state.friction;

  // constraints: pins, then the fingertip contacts
  ResetFilterToPins(model, state);
  if (c.fingers) internal::ApplyContactFilter(model, state);

  // solve A dv = b under the filter
  PredictVelocityChange(model, state, state.dv_before);
  state.dv.swap(state.dv_before);  // dv: the guess; dv_before: the last step's change
  state.start_in_plane =
      state.last_solve.iterations > kPlaneAfter * state.typical_iterations || state.last_solve.poor_start;
  state.last_solve = SolveStats{};
  StepStatus status = clock.Solve(model, state);
  bool reactions = false;
  // a contact can only push: one that drags the cloth is let go and the step solved again
  if (c.fingers && model.solver.release_pulling_contacts) {
    for (int pass = 0; pass < kReleasePasses && !Rejected(status) && AllFinite(state.dv); ++pass) {
      Reactions(model, state);
      reactions = true;
      if (internal::ReleasePullingContacts(model, state) == 0) break;
      status = clock.Solve(model, state);
      reactions = false;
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
    clock.Finish(state);
    return status;
  }

  if (!reactions) Reactions(model, state);
  double elastic1 = 0.0;
  if (guard) status = GuardEnergy(model, state, e0, e0_scale, status, elastic1);
  if (c.fingers) internal::FinishContacts(model, state);

  // velocity and position update
  if (guard) {
    // swapped, not copied: the trial vectors are scratch, rewritten by the next MakeTrial
    state.v.swap(state.trial_v);
    state.x.swap(state.trial_x);
    // the rotations at the new positions are the next step's (see `reuse`)
    state.rotation.swap(state.trial_rotation);
    state.guard_stress.swap(state.trial_stress);
    state.guard_x = state.x;
    state.guard_elastic = elastic1;
    state.guard_valid = true;
  } else {
    state.v += state.dv;
    state.x += h * state.v;
  }
  state.typical_iterations += (state.last_solve.iterations - state.typical_iterations) / kTypicalSteps;
  state.time += h;
  ++state.steps;
  state.last_status = status;
  clock.Finish(state);
  return status;
}

}  // namespace fabric::sim
