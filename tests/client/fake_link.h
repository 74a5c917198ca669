// An in-memory DatagramLink for the loop tests: the test queues datagrams for the loop to
// receive (in any order, duplicated, corrupted) and reads back what the loop sent. Fixed
// storage, so it allocates nothing after construction (the allocation test relies on it).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstring>

#include "fabric/client/datagram_link.h"
#include "fabric/client/protocol.h"

namespace fabric::client::testing {

class FakeLink final : public DatagramLink {
 public:
  static constexpr std::size_t kSlots = 256;

  // A loopback link is a wire: what is sent is what the next Receive calls return.
  explicit FakeLink(bool loopback = false) : loopback_(loopback) {}

  // Queues a datagram for the loop's next Receive calls (dropped when the inbox is full).
  void Push(std::span<const std::uint8_t> bytes) {
    if (count_ == kSlots) return;
    Slot& s = inbox_[(head_ + count_) % kSlots];
    s.size = std::min(bytes.size(), s.bytes.size());
    std::memcpy(s.bytes.data(), bytes.data(), s.size);
    ++count_;
  }
  void PushDevice(const DeviceState& packet) {
    std::array<std::uint8_t, kDeviceStateSize> b{};
    Encode(packet, b);
    Push(b);
  }

  long Receive(std::span<std::uint8_t> buffer) noexcept override {
    if (count_ == 0) return -1;
    const Slot& s = inbox_[head_];
    head_ = (head_ + 1) % kSlots;
    --count_;
    std::memcpy(buffer.data(), s.bytes.data(), std::min(buffer.size(), s.size));
    return static_cast<long>(s.size);
  }

  bool Send(std::span<const std::uint8_t> datagram) noexcept override {
    ++sent_;
    if (loopback_) Push(datagram);
    last_size_ = std::min(datagram.size(), last_.size());
    std::memcpy(last_.data(), datagram.data(), last_size_);
    return true;
  }

  long sent() const { return sent_; }
  // The last datagram the loop sent, decoded (the test fails if it does not decode).
  bool LastCommand(HostCommand& out) const {
    return Decode(std::span<const std::uint8_t>(last_.data(), last_size_), out) ==
           DecodeError::kNone;
  }

 private:
  struct Slot {
    std::size_t size = 0;
    std::array<std::uint8_t, kMaxDatagramSize> bytes{};
  };
  std::array<Slot, kSlots> inbox_{};
  std::size_t head_ = 0, count_ = 0;
  std::array<std::uint8_t, kMaxDatagramSize> last_{};
  std::size_t last_size_ = 0;
  long sent_ = 0;
  bool loopback_ = false;
};

// A device sample with both fingers tracked at `index` and `thumb` (m, device frame).
inline DeviceState DeviceAt(std::uint32_t sequence, const Eigen::Vector3d& index,
                            const Eigen::Vector3d& index_velocity = Eigen::Vector3d::Zero()) {
  DeviceState s;
  s.sequence = sequence;
  s.status = kDeviceEnabled | kIndexTracked;
  s.device_time_ns = 1000 + sequence;
  s.position[0] = {index.x(), index.y(), index.z()};
  s.velocity[0] = {index_velocity.x(), index_velocity.y(), index_velocity.z()};
  s.position[1] = {0.0, 0.0, 0.2};
  return s;
}

}  // namespace fabric::client::testing
