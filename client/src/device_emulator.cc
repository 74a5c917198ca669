#include "fabric/client/device_emulator.h"

#include <cmath>

#include "fabric/client/clock.h"

namespace fabric::client {

bool EmulatorOptions::IsValid(std::string* error) const {
  if (!hand.IsValid(error) || !impairment.IsValid(error)) return false;
  if (period_ns < 100'000 || period_ns > 100'000'000) {
    if (error) *error = "device period must be between 0.1 and 100 ms";
    return false;
  }
  if (!script_options.origin.allFinite() || !(script_options.finger_radius > 0) ||
      !(script_options.depth >= 0 && script_options.depth < 0.05) ||
      !(script_options.travel >= 0 && script_options.travel < 0.2)) {
    if (error)
      *error = "script origin must be finite, radius > 0, depth in [0, 5) cm, travel in [0, 20) cm";
    return false;
  }
  if (!(silent_for_s > 0)) {
    if (error) *error = "silence length must be positive";
    return false;
  }
  return true;
}

DeviceEmulator::DeviceEmulator(const EmulatorOptions& options, DatagramLink* link)
    : options_(options),
      link_(link),
      sender_(link, options.impairment),
      hands_{HandModel(options.hand), HandModel(options.hand)} {
  const auto targets = ScriptTarget(options.script, options.script_options, 0.0);
  for (int k = 0; k < kNumFingers; ++k) hands_[k].Reset(targets[k].position);
  samples_.reserve(1 << 16);
}

void DeviceEmulator::Tick(std::int64_t now_ns) {
  if (start_ns_ < 0) start_ns_ = now_ns;
  const double t = static_cast<double>(now_ns - start_ns_) * 1e-9;
  const double h = static_cast<double>(options_.period_ns) * 1e-9;

  // newest host command; latency from the echo of our own timestamp
  for (int n = 0; n < 64; ++n) {
    const long size = link_->Receive(rx_);
    if (size < 0) break;
    HostCommand c;
    const std::size_t length = std::min<std::size_t>(static_cast<std::size_t>(size), rx_.size());
    if (filter_.Offer(std::span<const std::uint8_t>(rx_.data(), length), c) != Verdict::kAccepted) {
      ++rejected_commands_;
      continue;
    }
    command_ = c;
    have_command_ = true;
    if (c.echo_device_time_ns != 0) {
      latency_.Add(now_ns - static_cast<std::int64_t>(c.echo_device_time_ns));
    }
    if (c.flags & kHostWatchdog) ++watchdog_commands_;
    for (const auto& f : c.force) {
      const double m = std::sqrt(f.x * f.x + f.y * f.y + f.z * f.z);
      if (!std::isfinite(m)) all_finite_ = false;
      if (m > max_force_) max_force_ = m;
    }
  }

  // the hand moves under its intent and the device force
  const auto targets = ScriptTarget(options_.script, options_.script_options, t);
  DeviceState s;
  s.status = kDeviceEnabled;
  for (int k = 0; k < kNumFingers; ++k) {
    const Eigen::Vector3d force(command_.force[k].x, command_.force[k].y, command_.force[k].z);
    hands_[k].Advance(targets[k], targets[k].tracked ? force : Eigen::Vector3d::Zero(), h);
    if (targets[k].tracked) s.status |= (k == 0 ? kIndexTracked : kThumbTracked);
    const Eigen::Vector3d& x = hands_[k].position();
    const Eigen::Vector3d& v = hands_[k].velocity();
    s.position[k] = {x.x(), x.y(), x.z()};
    s.velocity[k] = {v.x(), v.y(), v.z()};
  }

  // send, unless in the silent window or no host has spoken yet
  const bool silent = options_.silent_after_s >= 0 && t >= options_.silent_after_s &&
                      t < options_.silent_after_s + options_.silent_for_s;
  if (!silent && have_command_) {
    s.sequence = sequence_++;
    s.device_time_ns = static_cast<std::uint64_t>(MonotonicNs());
    sender_.Send(s, now_ns);
  } else {
    sender_.Flush(now_ns);
  }

  if (ticks_ % options_.record_every == 0) {
    EmulatorSample sample;
    sample.t = t;
    for (int k = 0; k < kNumFingers; ++k) {
      sample.position[k] = hands_[k].position();
      sample.force[k] =
          Eigen::Vector3d(command_.force[k].x, command_.force[k].y, command_.force[k].z);
    }
    sample.host_flags = command_.flags;
    sample.sending = !silent;
    samples_.push_back(sample);
  }
  ++ticks_;
}

void DeviceEmulator::Run(double duration_s, const std::atomic<bool>& stop) {
  const std::int64_t start = MonotonicNs();
  const std::int64_t end = start + static_cast<std::int64_t>(duration_s * 1e9);
  std::int64_t deadline = start;
  while (!stop.load(std::memory_order_relaxed)) {
    SleepUntilNs(deadline);
    const std::int64_t now = MonotonicNs();
    if (now >= end) break;
    Tick(now);
    deadline += options_.period_ns;
    if (MonotonicNs() > deadline) {
      deadline = MonotonicNs();  // overran: restart the grid here, never burst
    }
  }
}

nlohmann::json DeviceEmulator::RecordJson() const {
  const LinkCounters& c = filter_.counters();
  const ImpairmentCounters& i = sender_.counters();
  auto us = [](std::int64_t ns) { return static_cast<double>(ns) * 1e-3; };
  nlohmann::json j;
  j["format"] = "fabrichand.device-emulator";
  j["version"] = 1;
  j["script"] = ToString(options_.script);
  j["ticks"] = ticks_;
  j["sent"] = {{"offered", i.offered},       {"sent", i.sent},           {"lost", i.lost},
               {"duplicated", i.duplicated}, {"reordered", i.reordered}, {"corrupted", i.corrupted},
               {"poisoned", i.poisoned},     {"overflow", i.overflow}};
  j["received"] = {{"received", c.received},
                   {"accepted", c.accepted},
                   {"dropped", c.dropped()},
                   {"duplicate", c.duplicate},
                   {"stale", c.stale}};
  j["forces_finite"] = all_finite_;
  j["max_force_n"] = max_force_;
  j["watchdog_commands"] = watchdog_commands_;
  j["device_to_force_latency_us"] = {{"count", latency_.count()},
                                     {"mean", latency_.mean_ns() * 1e-3},
                                     {"median", us(latency_.Percentile(0.5))},
                                     {"p99", us(latency_.Percentile(0.99))},
                                     {"p999", us(latency_.Percentile(0.999))},
                                     {"max", us(latency_.max_ns())}};
  nlohmann::json t = nlohmann::json::array(), flags = nlohmann::json::array(),
                 sending = nlohmann::json::array();
  std::array<nlohmann::json, kNumFingers> pos, force;
  for (int k = 0; k < kNumFingers; ++k) pos[k] = force[k] = nlohmann::json::array();
  for (const EmulatorSample& s : samples_) {
    t.push_back(s.t);
    flags.push_back(s.host_flags);
    sending.push_back(s.sending);
    for (int k = 0; k < kNumFingers; ++k) {
      pos[k].push_back({s.position[k].x(), s.position[k].y(), s.position[k].z()});
      force[k].push_back({s.force[k].x(), s.force[k].y(), s.force[k].z()});
    }
  }
  j["samples"] = {{"every", options_.record_every},
                  {"t", t},
                  {"host_flags", flags},
                  {"sending", sending},
                  {"position", {pos[0], pos[1]}},
                  {"force", {force[0], force[1]}}};
  return j;
}

}  // namespace fabric::client
