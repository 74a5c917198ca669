#include "timed_run.h"

#include <algorithm>
#include <chrono>

#include "fabric/sim/contact.h"
#include "fabric/sim/forces.h"
#include "fabric/sim/step.h"
#include "system.h"  // sim's private PCG entry point, to replay the solve of a step

namespace fabric::bench {
namespace {

using Clock = std::chrono::steady_clock;

double Micros(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}


}  // namespace

StepTimes TimeSteps(const sim::Model& model, sim::State& state, long warmup, long steps,
                    const std::function<void(long)>& progress) {
  StepTimes t;
  t.step_us.reserve(static_cast<size_t>(steps));
  t.iterations.reserve(static_cast<size_t>(steps));
  // which vertices touched a fingertip after the last step and after this one (the contact
  // events that set the PCG's tail: bench/README.md)
  std::vector<char> touched(static_cast<size_t>(model.num_vertices), 0), touching(touched.size(), 0);
  for (long k = 0; k < warmup + steps; ++k) {
    sim::SetFingersFromPaths(model, state);
    const auto t0 = Clock::now();
    const sim::StepStatus status = sim::Step(model, state);
    const auto t1 = Clock::now();
    std::fill(touching.begin(), touching.end(), 0);
    double contacts = 0;
    for (const sim::FingerState& f : state.fingers) {
      contacts += static_cast<double>(f.contacts.size());
      for (int i : f.contacts) touching[static_cast<size_t>(i)] = 1;
    }
    double caught = 0, released = 0;
    for (size_t i = 0; i < touching.size(); ++i) {
      caught += touching[i] && !touched[i];
      released += touched[i] && !touching[i];
    }
    touched.swap(touching);
    if (k < warmup) continue;
    t.step_us.push_back(Micros(t0, t1));
    t.iterations.push_back(state.last_solve.iterations);
    t.contacts.push_back(contacts);
    t.caught.push_back(caught);
    t.released.push_back(released);
    t.solves.push_back(state.last_solve.solves);
    t.plane.push_back(state.last_solve.plane ? 1.0 : 0.0);
    const double reference = state.last_solve.initial_residual;
    t.start_ratio.push_back(reference > 0.0 ? state.last_solve.start_residual / reference : 0.0);
    if (status == sim::StepStatus::kNotConverged) ++t.not_converged;
    if (status == sim::StepStatus::kEnergyGrowth) ++t.energy_corrected;
    if (sim::Rejected(status)) ++t.rejected;
    if (progress && (k & 15) == 0) progress(k + 1);
  }
  return t;
}

SplitTimes TimeSplit(const sim::Model& model, sim::State& state, long warmup, long steps,
                     const std::function<void(long)>& progress) {
  SplitTimes t;
  sim::State scratch = state;  // allocated once; later assignments reuse its buffers
  Eigen::VectorXd warm(state.dv.size()), v0(state.v.size());
  for (long k = 0; k < warmup + steps; ++k) {
    sim::SetFingersFromPaths(model, state);
    // update, on a copy so the step itself starts from an untouched state
    scratch = state;
    const auto u0 = Clock::now();
    sim::ComputeForces(model, scratch, sim::RotationUpdate::kRecompute);
    const auto u1 = Clock::now();
    // the step
    sim::PredictVelocityChange(model, state, warm);
    v0 = state.v;
    const auto s0 = Clock::now();
    const sim::StepStatus status = sim::Step(model, state);
    const auto s1 = Clock::now();
    if (k < warmup || sim::Rejected(status) || model.solver.linear_solver != sim::LinearSolverType::kPcg) continue;
    // the step's solve, replayed from its warm start (b is made from v0 and state.impulse)
    scratch = state;
    scratch.dv = warm;
    scratch.v = v0;
    const auto p0 = Clock::now();
    const sim::SolveStats replay = sim::internal::SolvePcg(model, scratch);
    const auto p1 = Clock::now();
    if (replay.iterations != state.last_solve.iterations) ++t.replay_mismatches;
    const double step = Micros(s0, s1), update = Micros(u0, u1), pcg = Micros(p0, p1);
    t.step_us.push_back(step);
    t.update_us.push_back(update);
    t.pcg_us.push_back(pcg);
    t.rest_us.push_back(std::max(0.0, step - update - pcg));
    t.iterations.push_back(state.last_solve.iterations);
    if (progress && (k & 15) == 0) progress(k + 1);
  }
  return t;
}

}  // namespace fabric::bench
