// Timing a scene step by step, and the step split into its parts (update, PCG, rest).
#pragma once

#include <functional>
#include <vector>

#include "fabric/sim/model.h"
#include "fabric/sim/state.h"

namespace fabric::bench {

struct StepTimes {
  std::vector<double> step_us;   // wall time of each Step call, µs
  std::vector<double> iterations;  // PCG iterations per step
  std::vector<double> contacts;    // vertices touching a fingertip, per step
  std::vector<double> caught, released;  // vertices that came into / left the fingertips' contact sets
  std::vector<double> solves;          // PCG solves per step (a contact let go of solves again)
  std::vector<double> start_ratio;     // the start's residual over the zero guess's (last solve)
  std::vector<double> zero_guess_residual;  // the zero guess's preconditioned residual, the tolerance's reference
  std::vector<double> plane;           // 1 where the (last) PCG solve started from the plane
  long not_converged = 0, rejected = 0;
  long energy_corrected = 0;  // kEnergyGrowth: taken after the energy guard corrected them
};

// Steps `warmup` untimed steps, then `steps` timed ones (fingers follow their paths).
StepTimes TimeSteps(const sim::Model& model, sim::State& state, long warmup, long steps,
                    const std::function<void(long)>& progress);

// The parts of a step (sim::StepPhases: update, PCG, rest), from the clock the step reads at
// its phases' ends when State::time_phases is set, in a pass of its own (so that the timed pass
// of TimeSteps reads no more clocks than its own two a step).
struct SplitTimes {
  std::vector<double> step_us, update_us, pcg_us, rest_us;
  std::vector<double> iterations;  // PCG iterations of each measured step
};
SplitTimes TimeSplit(const sim::Model& model, sim::State& state, long warmup, long steps,
                     const std::function<void(long)>& progress);

// A step's time against its PCG iterations, in the real step with the caches as its other work
// leaves them: the line us = fixed_us + iterations * iteration_us through the steps that solved
// once (a second solve builds the preconditioner and starts again). Each iteration count's
// median time is one point, weighted by its steps, so a step the machine delayed moves no point.
// valid is false with fewer than two counts of three steps each.
struct IterationLine {
  bool valid = false;
  double fixed_us = 0.0;      // all the work besides the iterations
  double iteration_us = 0.0;  // one more iteration
  long steps = 0;             // the steps the line went through
  std::vector<double> counts, medians;  // its points: iteration counts and their median times, µs
};
IterationLine FitIterationLine(const std::vector<double>& iterations, const std::vector<double>& solves,
                               const std::vector<double>& us);

}  // namespace fabric::bench
