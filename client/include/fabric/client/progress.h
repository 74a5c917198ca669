// A live account of a haptic session for the person watching it: every few seconds, one line
// with the loop's rate, the deadlines it missed, the step's time and the force sent, and one
// warning the first time the loop falls behind its period. It reads the TickRecords the loop
// pushed, on the recorder's thread, so the real-time loop does nothing for it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "fabric/client/haptic_loop.h"
#include "fabric/client/histogram.h"

namespace fabric::client {

class ProgressMeter {
 public:
  // period_ns: the loop's period; interval_s: the wall time each line covers (> 0); remedies:
  // what the warning suggests to shorten the step (e.g. "a coarser mesh").
  ProgressMeter(std::int64_t period_ns, double interval_s, std::string remedies);

  // Takes the next tick (in order); returns the report, one or two lines ending in a newline,
  // when this tick closes an interval.
  std::optional<std::string> Add(const TickRecord& record);

 private:
  std::string Report(const TickRecord& last);

  std::int64_t period_ns_;
  std::int64_t interval_ns_;
  std::int64_t session_start_ns_ = -1;  // wake time of the session's first tick
  // the interval begins at a tick's wake (the session's first, or the last interval's last)
  std::int64_t interval_start_ns_ = 0;
  std::int64_t misses_at_start_ = 0;    // the loop's deadline misses then
  std::int64_t ticks_ = 0;              // after the interval's start
  std::int64_t unsettled_steps_ = 0;    // steps not kOk (not converged, corrected, rejected)
  double max_force_ = 0.0;              // N, the larger fingertip's
  DurationHistogram step_time_;         // this interval's steps, in the loop's own bins
  std::string remedies_;
  bool warned_ = false;
};

}  // namespace fabric::client
