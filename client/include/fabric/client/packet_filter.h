// The receive side of the device link: decodes a datagram, then keeps only packets newer than
// the last one accepted. Everything dropped is counted by reason, and nothing dropped reaches
// the caller. Standard library only, so the libFuzzer target can build it alone.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "fabric/client/protocol.h"

namespace fabric::client {

enum class Verdict : std::uint8_t {
  kAccepted = 0,
  kMalformed,  // see the DecodeError
  kDuplicate,  // same sequence number as the last accepted packet
  kStale,      // older than the last accepted packet (reordered or replayed)
};

struct LinkCounters {
  std::uint64_t received = 0;
  std::uint64_t accepted = 0;
  std::array<std::uint64_t, kNumDecodeErrors> malformed{};  // indexed by DecodeError (0 unused)
  std::uint64_t duplicate = 0;
  std::uint64_t stale = 0;
  std::uint64_t resyncs = 0;  // sequence filter restarted after the device went silent

  std::uint64_t dropped() const;
};

// Sequence numbers compare in serial-number arithmetic (RFC 1982): b is newer than a when
// (int32)(b - a) > 0, so a wrap from 2^32 - 1 to 0 is a step forward, not a jump back.
bool SequenceNewer(std::uint32_t candidate, std::uint32_t last) noexcept;

// Accepts device packets for the host (DeviceState) or host packets for the device
// (HostCommand): the template argument is the packet type it expects.
template <typename Packet>
class PacketFilter {
 public:
  // On kAccepted `out` holds the packet; otherwise `out` is untouched and `error` (if given)
  // says why a malformed packet was dropped.
  Verdict Offer(std::span<const std::uint8_t> bytes, Packet& out,
                DecodeError* error = nullptr) noexcept;

  // Forgets the last sequence number, so a restarted peer (whose numbers begin again) is
  // accepted. The host calls it when its watchdog has expired, never while packets flow.
  void Resync() noexcept;

  const LinkCounters& counters() const { return counters_; }

 private:
  LinkCounters counters_;
  bool have_last_ = false;
  std::uint32_t last_sequence_ = 0;
};

extern template class PacketFilter<DeviceState>;
extern template class PacketFilter<HostCommand>;

}  // namespace fabric::client
