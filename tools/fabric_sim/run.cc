#include "run.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "fabric/sim/contact.h"
#include "fabric/sim/energy.h"
#include "fabric/sim/step.h"

namespace fabric::tools {

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = p / 100.0 * static_cast<double>(values.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(rank));
  const size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (rank - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

long Settle(const sim::Model& model, sim::State& state, double rest_speed, long max_steps) {
  long calm = 0;
  for (long k = 0; k < max_steps; ++k) {
    for (size_t f = 0; f < model.fingers.size(); ++f) {
      if (model.fingers[f].path.empty()) continue;
      state.fingers[f].center = sim::PathPosition(model.fingers[f], 0.0);
      state.fingers[f].velocity.setZero();
    }
    sim::Step(model, state);
    calm = sim::MaxSpeed(state) < rest_speed ? calm + 1 : 0;
    if (calm >= 50) {
      state.time = 0.0;
      state.steps = 0;
      return k + 1;
    }
  }
  return -1;
}

RunSummary RunScene(const sim::Model& model, sim::State& state, const RunOptions& options,
                    const std::function<void(long)>& progress) {
  using Clock = std::chrono::steady_clock;
  RunSummary summary;
  const long cap = options.until_rest ? options.max_steps : options.steps;
  summary.step_us.reserve(static_cast<size_t>(std::min(cap, 2000000L)));
  summary.iterations.reserve(summary.step_us.capacity());
  long calm = 0;
  auto last_report = Clock::now();
  summary.finger_force.resize(model.fingers.size());
  for (long k = 0; k < cap; ++k) {
    sim::SetFingersFromPaths(model, state);
    const auto t0 = Clock::now();
    const sim::StepStatus status = sim::Step(model, state);
    const auto t1 = Clock::now();
    summary.step_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    summary.iterations.push_back(state.last_solve.iterations);
    if (status == sim::StepStatus::kNotConverged) ++summary.not_converged;
    if (status == sim::StepStatus::kEnergyGrowth) ++summary.energy_corrected;
    if (sim::Rejected(status)) ++summary.rejected;
    ++summary.steps;
    if (summary.steps % summary.finger_sample_every == 0) {
      for (size_t f = 0; f < state.fingers.size(); ++f) {
        const Eigen::Vector3d& force = state.fingers[f].force;
        summary.finger_force[f].push_back({state.time, force.x(), force.y(), force.z()});
      }
    }
    if (options.until_rest) {
      calm = sim::MaxSpeed(state) < options.rest_speed ? calm + 1 : 0;
      if (calm >= options.rest_window) {
        summary.reached_rest = true;
        break;
      }
    }
    if (progress && t1 - last_report > std::chrono::seconds(1)) {
      progress(summary.steps);
      last_report = t1;
    }
  }
  return summary;
}

}  // namespace fabric::tools
