// The stability harness: steps one scene for a bounded number of steps and says whether it
// stayed stable, by energy (the step is dissipative: total energy may grow only by the work
// the fingers do), by speed, and by finiteness of everything that reaches the output (positions,
// velocities, finger forces), and whether the solver itself flagged the trouble (a rejected
// step, or a step its energy guard corrected: kEnergyGrowth).
#pragma once

#include <functional>
#include <string>

#include "energy_growth.h"  // CellLimits
#include "fabric/sim/model.h"
#include "fabric/sim/state.h"

namespace fabric::bench {

enum class Verdict {
  kStable,             // finite, bounded energy and speed, no rejected or corrected step
  kRecovered,          // finite and bounded, but the solver rejected or corrected (and recovered from) steps
  kUnstableFlagged,    // energy or speed beyond the bound; the solver rejected or corrected some steps
  kUnstableUnflagged,  // energy or speed beyond the bound; the solver never said so
  kNonFiniteFlagged,   // a non-finite number appeared, and every step after it was rejected
  kNonFiniteEscaped,   // a non-finite number reached the output after a step that said kOk
};
const char* ToString(Verdict v);

struct CellResult {
  long steps = 0;             // Step calls
  double sim_time = 0.0;      // s actually advanced (rejected steps do not advance)
  bool finite = true;         // x, v and finger forces finite after every step
  long rejected = 0, indefinite = 0, nonfinite = 0, diverged = 0, not_converged = 0;
  long energy_growth = 0;  // steps the solver's energy guard corrected (kEnergyGrowth, taken)
  long flagged() const { return rejected + energy_growth; }
  double max_energy_growth = 0.0;  // max over steps of (E - E0 - W_fingers) / (m |g| L)
  double max_speed = 0.0;          // m/s
  double median_iterations = 0.0, max_iterations = 0.0;
  double max_finger_force = 0.0;   // N
  long contact_steps = 0;          // steps with at least one vertex touching a finger
  Verdict verdict = Verdict::kStable;
  bool stable() const { return verdict == Verdict::kStable; }
};

// Called before each step (index k, from 0) to disturb the state, e.g. to inject a NaN.
using Injector = std::function<void(long k, sim::State& state)>;

CellResult RunCell(const sim::Model& model, sim::State& state, long steps, const CellLimits& limits,
                   const Injector& inject = {});

}  // namespace fabric::bench
