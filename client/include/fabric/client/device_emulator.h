// The device side of the link, in software: it plays a script through the hand model at the
// device rate, sends DeviceState packets through the impairment stage, and accepts the host's
// commands through the same filter the host uses (so it counts what the host got wrong too).
// It measures device-to-force latency with the echo of its own timestamp.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fabric/client/datagram_link.h"
#include "fabric/client/hand_script.h"
#include "fabric/client/histogram.h"
#include "fabric/client/impairment.h"
#include "fabric/client/packet_filter.h"

namespace fabric::client {

struct EmulatorOptions {
  Script script = Script::kPress;
  ScriptOptions script_options;
  HandOptions hand;
  ImpairmentOptions impairment;
  std::int64_t period_ns = 1'000'000;  // device controller rate
  double silent_after_s =
      -1.0;                   // stop sending from this time on (< 0: never), to trip the watchdog
  double silent_for_s = 1e9;  // ... for this long, then resume
  int record_every = 1;       // keep every n-th period in the record

  bool IsValid(std::string* error) const;
};

struct EmulatorSample {
  double t = 0.0;  // s since the start
  std::array<Eigen::Vector3d, kNumFingers> position{};
  std::array<Eigen::Vector3d, kNumFingers> force{};  // last accepted host force
  std::uint32_t host_flags = 0;
  bool sending = true;
};

class DeviceEmulator {
 public:
  DeviceEmulator(const EmulatorOptions& options, DatagramLink* link);

  // One device period at `now_ns` (monotonic).
  void Tick(std::int64_t now_ns);
  // Ticks on absolute deadlines until duration or stop.
  void Run(double duration_s, const std::atomic<bool>& stop);

  // Counters, latency and what was received, as JSON (the --record file).
  nlohmann::json RecordJson() const;

  const LinkCounters& host_counters() const { return filter_.counters(); }
  const ImpairmentCounters& impairment_counters() const { return sender_.counters(); }
  double max_force_received() const { return max_force_; }
  std::uint64_t watchdog_commands() const { return watchdog_commands_; }
  const DurationHistogram& latency() const { return latency_; }

 private:
  EmulatorOptions options_;
  DatagramLink* link_;
  ImpairedSender sender_;
  PacketFilter<HostCommand> filter_;
  std::array<HandModel, kNumFingers> hands_;
  HostCommand command_{};
  bool have_command_ = false;
  std::int64_t start_ns_ = -1;
  std::uint32_t sequence_ = 0;
  std::int64_t ticks_ = 0;
  double max_force_ = 0.0;
  bool all_finite_ = true;
  std::uint64_t watchdog_commands_ = 0, rejected_commands_ = 0;
  DurationHistogram latency_{10'000, 10'000};  // 10 µs bins up to 100 ms
  std::vector<EmulatorSample> samples_;
  std::array<std::uint8_t, kMaxDatagramSize> rx_{};
};

}  // namespace fabric::client
