#include "fabric/client/packet_filter.h"

namespace fabric::client {

std::uint64_t LinkCounters::dropped() const {
  std::uint64_t n = duplicate + stale;
  for (std::uint64_t m : malformed) n += m;
  return n;
}

bool SequenceNewer(std::uint32_t candidate, std::uint32_t last) noexcept {
  return static_cast<std::int32_t>(candidate - last) > 0;
}

template <typename Packet>
Verdict PacketFilter<Packet>::Offer(std::span<const std::uint8_t> bytes, Packet& out,
                                    DecodeError* error) noexcept {
  ++counters_.received;
  // decode into a local: a packet that fails any check must not leave a trace in `out`
  Packet decoded;
  const DecodeError e = Decode(bytes, decoded);
  if (error) *error = e;
  if (e != DecodeError::kNone) {
    ++counters_.malformed[static_cast<int>(e)];
    return Verdict::kMalformed;
  }
  if (have_last_) {
    if (decoded.sequence == last_sequence_) {
      ++counters_.duplicate;
      return Verdict::kDuplicate;
    }
    if (!SequenceNewer(decoded.sequence, last_sequence_)) {
      ++counters_.stale;
      return Verdict::kStale;
    }
  }
  have_last_ = true;
  last_sequence_ = decoded.sequence;
  ++counters_.accepted;
  out = decoded;
  return Verdict::kAccepted;
}

template <typename Packet>
void PacketFilter<Packet>::Resync() noexcept {
  if (have_last_) ++counters_.resyncs;
  have_last_ = false;
}

template class PacketFilter<DeviceState>;
template class PacketFilter<HostCommand>;

}  // namespace fabric::client
