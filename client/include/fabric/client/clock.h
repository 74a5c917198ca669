// CLOCK_MONOTONIC in nanoseconds, and sleeping to an absolute deadline on it.
#pragma once

#include <cstdint>

namespace fabric::client {

std::int64_t MonotonicNs() noexcept;
// clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME): returns at or after `deadline_ns`, resuming
// after signals; returns at once for a deadline already past.
void SleepUntilNs(std::int64_t deadline_ns) noexcept;

}  // namespace fabric::client
