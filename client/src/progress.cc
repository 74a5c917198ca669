#include "fabric/client/progress.h"

#include <algorithm>
#include <cstdio>
#include <utility>

#include "fabric/sim/state.h"

namespace fabric::client {
namespace {

std::string Format(const char* format, auto... args) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer, format, args...);
  return buffer;
}

double Us(std::int64_t ns) { return static_cast<double>(ns) * 1e-3; }

}  // namespace

ProgressMeter::ProgressMeter(std::int64_t period_ns, double interval_s, std::string remedies)
    : period_ns_(period_ns),
      interval_ns_(static_cast<std::int64_t>(interval_s * 1e9)),
      remedies_(std::move(remedies)) {}

std::optional<std::string> ProgressMeter::Add(const TickRecord& r) {
  if (session_start_ns_ < 0) {
    session_start_ns_ = interval_start_ns_ = r.wake_ns;
    misses_at_start_ = r.deadline_misses;
  } else {
    ++ticks_;
  }
  if (r.step_status != static_cast<std::int32_t>(sim::StepStatus::kOk)) ++unsettled_steps_;
  for (const Eigen::Vector3d& f : r.force) max_force_ = std::max(max_force_, f.norm());
  step_time_.Add(r.step_ns);
  if (ticks_ == 0 || r.wake_ns - interval_start_ns_ < interval_ns_) return std::nullopt;
  std::string report = Report(r);
  interval_start_ns_ = r.wake_ns;
  misses_at_start_ = r.deadline_misses;
  ticks_ = unsettled_steps_ = 0;
  max_force_ = 0.0;
  step_time_.Clear();
  return report;
}

std::string ProgressMeter::Report(const TickRecord& last) {
  const double wall_s = static_cast<double>(last.wake_ns - interval_start_ns_) * 1e-9;
  const double rate_hz = static_cast<double>(ticks_) / wall_s;
  // the loop counts a period's overrun after pushing its record: the last one's shows next time
  const std::int64_t missed = last.deadline_misses - misses_at_start_;
  const std::int64_t median = step_time_.Percentile(0.5), p99 = step_time_.Percentile(0.99);
  const double missed_pct = 100.0 * static_cast<double>(missed) / static_cast<double>(ticks_);
  std::string line = Format(
      "fabric-client: %.1f s: %.1f Hz, deadlines missed %lld (%.1f %%), step median %.0f us, p99 "
      "%.0f us, max force %.3f N",
      static_cast<double>(last.wake_ns - session_start_ns_) * 1e-9, rate_hz, static_cast<long long>(missed),
      missed_pct, Us(median), Us(p99), max_force_);
  if (unsettled_steps_ > 0) {
    line += Format(", %lld steps not settled (capped, corrected or rejected)", static_cast<long long>(unsettled_steps_));
  }
  line += "\n";
  // one warning a session, when the step itself does not fit the period
  if (!warned_ && missed_pct > 1.0 && p99 > period_ns_) {
    warned_ = true;
    line += Format("fabric-client: warning: the step (p99 %.0f us) does not fit the loop's %.0f us period, "
                   "so the loop misses deadlines (the forces stay clamped)",
                   Us(p99), Us(period_ns_));
    if (!remedies_.empty()) line += "; " + remedies_ + " would shorten it";
    line += "\n";
  }
  return line;
}

}  // namespace fabric::client
