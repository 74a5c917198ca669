// Runs a compiled scene for a number of steps or until rest, timing every step.
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "fabric/sim/model.h"
#include "fabric/sim/state.h"

namespace fabric::tools {

struct RunOptions {
  long steps = 0;              // fixed step count (used when until_rest is false)
  bool until_rest = false;
  double rest_speed = 1e-4;    // m/s: at rest when every vertex is slower than this ...
  long rest_window = 50;       // ... for this many consecutive steps
  long max_steps = 200000;     // cap for until_rest
};

struct RunSummary {
  long steps = 0;
  bool reached_rest = false;
  std::vector<double> step_us;   // wall time of each step, µs
  std::vector<int> iterations;   // PCG iterations of each step
  long not_converged = 0;
  long rejected = 0;
  long energy_corrected = 0;  // kEnergyGrowth: taken, after the solver's energy guard corrected them
  // per finger, sampled every `finger_sample_every` steps: time and force on the finger
  int finger_sample_every = 10;
  std::vector<std::vector<std::array<double, 4>>> finger_force;
};

// `progress` (may be empty) is called about once a second with the steps done so far.
RunSummary RunScene(const sim::Model& model, sim::State& state, const RunOptions& options,
                    const std::function<void(long)>& progress);

// Lets the cloth come to rest with every finger held still at the start of its path, then
// sets the clock back to zero, so a run measures interaction with a draped cloth (a haptic
// session starts that way) rather than its first fall. Returns the steps taken, or -1 when
// it did not settle within max_steps.
long Settle(const sim::Model& model, sim::State& state, double rest_speed, long max_steps);

double Percentile(std::vector<double> values, double p);

}  // namespace fabric::tools
