// The last stage before a force leaves for the device. Whatever comes in (a coupling force, a
// NaN from a failed solve), what goes out is finite and within the device limit:
//
// - a non-finite input, or a failed solve, sends exactly zero at once and restarts the soft
//   start below;
// - the magnitude is clamped to max_force;
// - a gain in [0, 1] ramps down to 0 over ramp_time while the device is silent for longer than
//   the watchdog timeout (a stale device never gets the last force again), and ramps back up
//   over the same time once packets return, and at the start of a session;
// - the change per period is limited to max_rate * period (a step in the rendered force is a
//   click the user feels, and it can excite the device), except a change to zero, which is
//   always allowed.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace fabric::client {

struct GuardOptions {
  double max_force = 2.0;          // N, magnitude clamp per finger (the device's continuous limit)
  double max_rate = 200.0;         // N/s, largest change of the force vector
  double watchdog_timeout = 0.05;  // s without an accepted device packet before ramping down
  double ramp_time = 0.02;         // s from full force to zero (and back)
  double period = 1e-3;            // s

  bool IsValid(std::string* error) const;
};

struct GuardResult {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  bool clamped = false;
  bool rate_limited = false;
};

class ForceGuard {
 public:
  explicit ForceGuard(const GuardOptions& options) : options_(options) {}

  // Advances the gain by `elapsed_s` of real time (the loop's own period, or longer after a
  // missed deadline: the ramp is a time, not a count of periods): towards 1 when
  // `device_fresh`, towards 0 otherwise.
  void UpdateGain(bool device_fresh, double elapsed_s) noexcept;
  // Zero force now and restart the soft start (after a failed solve or a fault).
  void Trip() noexcept;
  // The force to send for one finger; `previous` is what was sent last period.
  GuardResult Apply(const Eigen::Vector3d& desired, const Eigen::Vector3d& previous) const noexcept;

  double gain() const { return gain_; }

 private:
  GuardOptions options_;
  double gain_ = 0.0;  // soft start from zero
};

}  // namespace fabric::client
