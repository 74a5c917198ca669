// A datagram transport seen by the haptic loop and the emulator: non-blocking receive and send
// of whole datagrams. UdpSocket is the real one; tests put a FakeLink (drops, duplicates,
// reorders) in its place, so the loop is tested without sockets.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace fabric::client {

class DatagramLink {
 public:
  virtual ~DatagramLink() = default;

  // Copies the next pending datagram into `buffer` and returns its full length (which may
  // exceed buffer.size(): the datagram was truncated and is wrong by construction); returns -1
  // when nothing is pending or on an error. Never blocks, never allocates.
  virtual long Receive(std::span<std::uint8_t> buffer) noexcept = 0;

  // Sends one datagram to the peer; false when it could not be sent (no peer yet, buffer
  // full: the datagram is lost, as UDP allows). Never blocks, never allocates.
  virtual bool Send(std::span<const std::uint8_t> datagram) noexcept = 0;
};

}  // namespace fabric::client
