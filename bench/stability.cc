#include "stability.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "fabric/sim/contact.h"
#include "fabric/sim/energy.h"
#include "fabric/sim/step.h"
#include "run.h"  // fabric::tools::Percentile

namespace fabric::bench {

const char* ToString(Verdict v) {
  switch (v) {
    case Verdict::kStable: return "stable";
    case Verdict::kRecovered: return "recovered";
    case Verdict::kUnstableFlagged: return "unstable (flagged)";
    case Verdict::kUnstableUnflagged: return "unstable (not flagged)";
    case Verdict::kNonFiniteFlagged: return "non-finite (flagged)";
    case Verdict::kNonFiniteEscaped: return "NON-FINITE ESCAPED";
  }
  return "?";
}

namespace {

bool OutputFinite(const sim::State& s) {
  if (!s.x.allFinite() || !s.v.allFinite()) return false;
  for (const sim::FingerState& f : s.fingers) {
    if (!f.force.allFinite()) return false;
  }
  return true;
}

}  // namespace

CellResult RunCell(const sim::Model& model, sim::State& state, long steps, const CellLimits& limits,
                   const Injector& inject) {
  CellResult r;
  EnergyGrowth energy(model, state);
  bool nonfinite_seen = false, escaped = false, beyond = false;
  std::vector<double> iterations;
  iterations.reserve(static_cast<size_t>(steps));
  for (long k = 0; k < steps; ++k) {
    sim::SetFingersFromPaths(model, state);
    if (inject) inject(k, state);
    const sim::StepStatus status = sim::Step(model, state);
    ++r.steps;
    iterations.push_back(state.last_solve.iterations);
    switch (status) {
      case sim::StepStatus::kOk: break;
      case sim::StepStatus::kNotConverged: ++r.not_converged; break;
      case sim::StepStatus::kIndefinite: ++r.indefinite; break;
      case sim::StepStatus::kNonFinite: ++r.nonfinite; break;
      case sim::StepStatus::kDiverged: ++r.diverged; break;
      case sim::StepStatus::kEnergyGrowth: ++r.energy_growth; break;
    }
    const bool rejected = sim::Rejected(status);
    if (rejected) ++r.rejected;
    if (!OutputFinite(state)) {
      // what reaches a caller after an accepted step must be finite
      nonfinite_seen = true;
      if (!rejected) escaped = true;
      continue;
    }
    bool touching = false;
    for (const sim::FingerState& f : state.fingers) {
      touching = touching || !f.contacts.empty();
      r.max_finger_force = std::max(r.max_finger_force, f.force.norm());
    }
    if (touching) ++r.contact_steps;
    const double growth = energy.AfterStep(state, rejected);
    r.max_energy_growth = std::max(r.max_energy_growth, growth);
    r.max_speed = std::max(r.max_speed, sim::MaxSpeed(state));
    if (!std::isfinite(growth) || growth > limits.energy_growth || r.max_speed > limits.max_speed) beyond = true;
  }
  r.sim_time = state.time;
  r.finite = !nonfinite_seen;
  if (!iterations.empty()) {
    r.median_iterations = tools::Percentile(iterations, 50);
    r.max_iterations = *std::max_element(iterations.begin(), iterations.end());
  }
  if (escaped) {
    r.verdict = Verdict::kNonFiniteEscaped;
  } else if (nonfinite_seen) {
    r.verdict = Verdict::kNonFiniteFlagged;
  } else if (beyond) {
    r.verdict = r.flagged() > 0 ? Verdict::kUnstableFlagged : Verdict::kUnstableUnflagged;
  } else {
    r.verdict = r.flagged() > 0 ? Verdict::kRecovered : Verdict::kStable;
  }
  return r;
}

}  // namespace fabric::bench
