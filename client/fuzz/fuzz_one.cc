#include "fuzz_one.h"

#include <cmath>
#include <cstring>
#include <span>
#include <type_traits>

#include "fabric/client/packet_filter.h"
#include "fabric/client/protocol.h"

namespace fabric::client {

namespace {

bool Finite(const Vec3f64& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

template <typename Packet>
bool Check(std::span<const std::uint8_t> bytes, std::size_t packet_size) {
  // decode: on success the packet re-encodes to exactly the input (reserved bytes excepted)
  Packet sentinel;
  sentinel.sequence = 0xDEADBEEF;
  Packet out = sentinel;
  const DecodeError e = Decode(bytes, out);
  if (e == DecodeError::kNone) {
    if (bytes.size() != packet_size) return false;
    std::uint8_t again[kMaxDatagramSize] = {};
    if (Encode(out, std::span<std::uint8_t>(again, sizeof(again))) != packet_size) return false;
    std::uint8_t input[kMaxDatagramSize] = {};
    std::memcpy(input, bytes.data(), packet_size);
    if constexpr (std::is_same_v<Packet, HostCommand>) std::memset(input + 28, 0, 4);  // reserved
    if (std::memcmp(again, input, packet_size) != 0) return false;
  } else if (out.sequence != sentinel.sequence) {
    return false;  // a rejected packet wrote to the output
  }
  // the filter: the same bytes twice are accepted at most once, and an accepted packet is finite
  PacketFilter<Packet> filter;
  Packet a = sentinel, b = sentinel;
  const Verdict first = filter.Offer(bytes, a);
  const Verdict second = filter.Offer(bytes, b);
  if (first == Verdict::kAccepted && second != Verdict::kDuplicate) return false;
  if (first != Verdict::kAccepted && second == Verdict::kAccepted) return false;
  if (first == Verdict::kAccepted) {
    if constexpr (std::is_same_v<Packet, DeviceState>) {
      for (int k = 0; k < kNumFingers; ++k) {
        if (!Finite(a.position[k]) || !Finite(a.velocity[k])) return false;
      }
    } else {
      for (int k = 0; k < kNumFingers; ++k) {
        if (!Finite(a.force[k])) return false;
      }
    }
  }
  return filter.counters().received == 2 &&
         filter.counters().accepted + filter.counters().dropped() == 2;
}

}  // namespace

bool FuzzOne(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  return Check<DeviceState>(bytes, kDeviceStateSize) && Check<HostCommand>(bytes, kHostCommandSize);
}

}  // namespace fabric::client
