#include "timed_run.h"

#include <algorithm>
#include <chrono>
#include <map>

#include "fabric/sim/contact.h"
#include "fabric/sim/step.h"
#include "options.h"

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
    t.zero_guess_residual.push_back(reference);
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
  state.time_phases = true;
  for (long k = 0; k < warmup + steps; ++k) {
    sim::SetFingersFromPaths(model, state);
    const auto s0 = Clock::now();
    const sim::StepStatus status = sim::Step(model, state);
    const auto s1 = Clock::now();
    if (k < warmup || sim::Rejected(status)) continue;
    const sim::StepPhases& p = state.phases;
    t.step_us.push_back(Micros(s0, s1));
    t.update_us.push_back(p.update_us);
    t.pcg_us.push_back(p.pcg_us);
    t.rest_us.push_back(p.rest_us);
    t.iterations.push_back(state.last_solve.iterations);
    if (progress && (k & 15) == 0) progress(k + 1);
  }
  state.time_phases = false;
  return t;
}

IterationLine FitIterationLine(const std::vector<double>& iterations, const std::vector<double>& solves,
                               const std::vector<double>& us) {
  std::map<double, std::vector<double>> by_count;  // iterations -> the steps' times
  for (size_t k = 0; k < us.size(); ++k) {
    if (solves[k] == 1.0) by_count[iterations[k]].push_back(us[k]);
  }
  // weighted least squares through (count, median time), weight = the count's steps
  double w = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  IterationLine line;
  for (auto& [count, times] : by_count) {
    if (times.size() < 3) continue;
    const double n = static_cast<double>(times.size()), y = Summarise(times).median;
    w += n, sx += n * count, sy += n * y, sxx += n * count * count, sxy += n * count * y;
    line.steps += static_cast<long>(times.size());
    line.counts.push_back(count);
    line.medians.push_back(y);
  }
  const double spread = w * sxx - sx * sx;
  if (line.counts.size() < 2 || spread <= 0.0) return IterationLine{};
  line.iteration_us = (w * sxy - sx * sy) / spread;
  line.fixed_us = (sy - line.iteration_us * sx) / w;
  line.valid = true;
  return line;
}

}  // namespace fabric::bench
