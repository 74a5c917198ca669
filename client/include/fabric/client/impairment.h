// Network impairment on the sending side of a DatagramLink: loss, delay, duplication,
// reordering and corruption, decided by a seeded generator so a test run is repeatable. Used
// by the device emulator (and by tests as a fake network). Corruption comes in kinds the host
// must drop: a wrong magic, a wrong version, a truncated datagram, a NaN position, and a
// "poisoned replay": a well-formed copy of an old packet (an old sequence number) whose
// positions are moved 1 m away, so a host that acted on a stale packet would show it.
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <span>
#include <string>

#include "fabric/client/datagram_link.h"
#include "fabric/client/protocol.h"

namespace fabric::client {

struct ImpairmentOptions {
  double loss = 0.0;       // probability a datagram is dropped
  double duplicate = 0.0;  // probability it is sent twice
  double reorder = 0.0;    // probability it is held back behind the next ones
  double corrupt = 0.0;    // probability a corrupted or poisoned datagram is sent as well
  double delay_s = 0.0;    // constant one-way delay, s
  std::uint32_t seed = 1;

  bool IsValid(std::string* error) const;
  bool any() const {
    return loss > 0 || duplicate > 0 || reorder > 0 || corrupt > 0 || delay_s > 0;
  }
};

struct ImpairmentCounters {
  std::uint64_t offered = 0, sent = 0, lost = 0, duplicated = 0, reordered = 0, corrupted = 0;
  std::uint64_t poisoned = 0;  // of the corrupted: stale replays with far-away positions
  std::uint64_t overflow = 0;  // pending queue full: datagram dropped
};

class ImpairedSender {
 public:
  ImpairedSender(DatagramLink* link, const ImpairmentOptions& options);

  // Offers a device packet (the sender sees the decoded packet so it can poison replays).
  void Send(const DeviceState& packet, std::int64_t now_ns) noexcept;
  // Sends whatever is due at `now_ns`.
  void Flush(std::int64_t now_ns) noexcept;

  const ImpairmentCounters& counters() const { return counters_; }

 private:
  struct Pending {
    std::int64_t due_ns = 0;
    std::size_t size = 0;
    std::array<std::uint8_t, kDeviceStateSize> bytes{};
  };
  void Enqueue(std::span<const std::uint8_t> bytes, std::int64_t due_ns) noexcept;
  bool Chance(double p) noexcept;
  void SendCorrupt(const DeviceState& packet, std::int64_t due_ns) noexcept;

  DatagramLink* link_;
  ImpairmentOptions options_;
  std::mt19937 rng_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  std::array<Pending, 256> pending_{};
  std::size_t num_pending_ = 0;
  DeviceState old_{};  // an older packet, replayed (poisoned) as a stale one
  bool have_old_ = false;
  int sent_since_old_ = 0;
  ImpairmentCounters counters_;
};

}  // namespace fabric::client
