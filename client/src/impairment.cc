#include "fabric/client/impairment.h"

#include <cmath>
#include <limits>

namespace fabric::client {

bool ImpairmentOptions::IsValid(std::string* error) const {
  for (double p : {loss, duplicate, reorder, corrupt}) {
    if (!(p >= 0.0 && p <= 1.0)) {
      if (error) *error = "impairment probabilities must lie in [0, 1]";
      return false;
    }
  }
  if (!(std::isfinite(delay_s) && delay_s >= 0.0 && delay_s <= 1.0)) {
    if (error) *error = "delay must lie in [0, 1] s";
    return false;
  }
  return true;
}

ImpairedSender::ImpairedSender(DatagramLink* link, const ImpairmentOptions& options)
    : link_(link), options_(options), rng_(options.seed) {}

bool ImpairedSender::Chance(double p) noexcept { return p > 0.0 && unit_(rng_) < p; }

void ImpairedSender::Enqueue(std::span<const std::uint8_t> bytes, std::int64_t due_ns) noexcept {
  if (num_pending_ == pending_.size()) {
    ++counters_.overflow;
    return;
  }
  Pending& p = pending_[num_pending_++];
  p.due_ns = due_ns;
  p.size = std::min(bytes.size(), p.bytes.size());
  std::copy(bytes.begin(), bytes.begin() + static_cast<long>(p.size), p.bytes.begin());
}

void ImpairedSender::SendCorrupt(const DeviceState& packet, std::int64_t due_ns) noexcept {
  std::array<std::uint8_t, kDeviceStateSize> bytes{};
  ++counters_.corrupted;
  int kind = static_cast<int>(unit_(rng_) * 5.0);
  // a replay is stale only once the host has had newer packets: 10 sent in order since
  if (kind == 4 && !(have_old_ && sent_since_old_ >= 10)) kind = 0;
  if (kind == 4) {
    // a well-formed stale packet, far away
    DeviceState replay = old_;
    for (auto& p : replay.position) p.z += 1.0;
    Encode(replay, bytes);
    ++counters_.poisoned;
    Enqueue(bytes, due_ns);
    return;
  }
  DeviceState bad = packet;
  for (auto& p : bad.position) p.z += 1.0;  // if any of these were acted on, it would show
  if (kind == 3) bad.position[0].x = std::numeric_limits<double>::quiet_NaN();
  Encode(bad, bytes);
  if (kind == 0) bytes[0] ^= 0xFF;                                               // magic
  if (kind == 1) bytes[4] ^= 0x02;                                               // version
  const std::size_t size = kind == 2 ? kDeviceStateSize - 7 : kDeviceStateSize;  // truncated
  Enqueue(std::span<const std::uint8_t>(bytes.data(), size), due_ns);
}

void ImpairedSender::Send(const DeviceState& packet, std::int64_t now_ns) noexcept {
  ++counters_.offered;
  const std::int64_t due = now_ns + static_cast<std::int64_t>(options_.delay_s * 1e9);
  if (Chance(options_.corrupt)) SendCorrupt(packet, due);
  if (Chance(options_.loss)) {
    ++counters_.lost;
    return;
  }
  std::array<std::uint8_t, kDeviceStateSize> bytes{};
  Encode(packet, bytes);
  // held back by 3 ms: the next packets overtake it, and it arrives stale
  const bool late = Chance(options_.reorder);
  if (late) ++counters_.reordered;
  // remember a packet sent in order, some 20 packets back, for poisoned replays
  if (!late) {
    ++sent_since_old_;
    if (!have_old_ || sent_since_old_ > 20) {
      old_ = packet;
      have_old_ = true;
      sent_since_old_ = 0;
    }
  }
  Enqueue(bytes, late ? due + 3'000'000 : due);
  if (Chance(options_.duplicate)) {
    ++counters_.duplicated;
    Enqueue(bytes, due);
  }
  Flush(now_ns);
}

void ImpairedSender::Flush(std::int64_t now_ns) noexcept {
  // send due datagrams in the order they were queued; keep the rest in order
  std::size_t kept = 0;
  for (std::size_t i = 0; i < num_pending_; ++i) {
    Pending& p = pending_[i];
    if (p.due_ns <= now_ns) {
      if (link_->Send(std::span<const std::uint8_t>(p.bytes.data(), p.size))) ++counters_.sent;
    } else {
      if (kept != i) pending_[kept] = p;
      ++kept;
    }
  }
  num_pending_ = kept;
}

}  // namespace fabric::client
