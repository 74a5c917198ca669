#include "fabric/client/force_guard.h"

#include <algorithm>
#include <cmath>

namespace fabric::client {

bool GuardOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(max_force)) return fail("max force must be positive and finite (N)");
  if (!positive(max_rate)) return fail("max force rate must be positive and finite (N/s)");
  if (!positive(period)) return fail("period must be positive and finite (s)");
  if (!(positive(watchdog_timeout) && watchdog_timeout >= 2 * period)) {
    return fail("watchdog timeout must be at least two periods");
  }
  if (!(positive(ramp_time) && ramp_time >= period)) {
    return fail("watchdog ramp time must be at least one period");
  }
  return true;
}

void ForceGuard::UpdateGain(bool device_fresh, double elapsed_s) noexcept {
  const double step = std::max(0.0, elapsed_s) / options_.ramp_time;
  gain_ = std::clamp(gain_ + (device_fresh ? step : -step), 0.0, 1.0);
  if (gain_ < 1e-9) gain_ = 0.0;  // rounding must not leave a residue of force
}

void ForceGuard::Trip() noexcept { gain_ = 0.0; }

GuardResult ForceGuard::Apply(const Eigen::Vector3d& desired,
                              const Eigen::Vector3d& previous) const noexcept {
  GuardResult r;
  if (!desired.allFinite() || gain_ == 0.0) return r;  // zero
  // clamp the magnitude, then scale by the watchdog gain
  Eigen::Vector3d f = desired;
  const double magnitude = f.norm();
  if (magnitude > options_.max_force) {
    f *= options_.max_force / magnitude;
    r.clamped = true;
  }
  f *= gain_;
  // limit the change per period; a previous value that is not finite counts as zero
  const Eigen::Vector3d from = previous.allFinite() ? previous : Eigen::Vector3d::Zero();
  const Eigen::Vector3d change = f - from;
  const double max_change = options_.max_rate * options_.period;
  if (change.norm() > max_change) {
    f = from + change * (max_change / change.norm());
    r.rate_limited = true;
  }
  // the rate limit may hold a falling force above the ramp's envelope: the envelope wins
  const double out = f.norm();
  const double envelope = options_.max_force * gain_;
  if (!std::isfinite(out)) {
    f.setZero();
  } else if (out > envelope) {
    f *= envelope / out;
  }
  r.force = f;
  return r;
}

}  // namespace fabric::client
