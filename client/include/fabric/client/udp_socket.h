// POSIX UDP socket behind DatagramLink: non-blocking, IPv4. The host side sends to a fixed device
// address and ignores datagrams from anyone else; the device side binds a port and answers the
// source of the most recent datagram (a device controller learns its host from the host's
// packets, which the host sends every period from the start).
#pragma once

#include <netinet/in.h>

#include <cstdint>
#include <memory>
#include <string>

#include "fabric/client/datagram_link.h"
#include "fabric/common/result.h"

namespace fabric::client {

struct UdpEndpoint {
  std::string host;  // dotted IPv4 address or "localhost"
  std::uint16_t port = 0;
};

// Parses "udp://HOST:PORT" (the --device argument). HOST must be an IPv4 address or
// "localhost"; PORT 1..65535.
Result<UdpEndpoint> ParseUdpUrl(const std::string& url);

class UdpSocket final : public DatagramLink {
 public:
  // Host side: a socket bound to an ephemeral port that sends to `peer`.
  static Result<std::unique_ptr<UdpSocket>> Connect(const UdpEndpoint& peer);
  // Device side: a socket bound to `local` (port 0 picks a free port, see local_port()). It
  // sends to the source address of the most recent datagram received.
  static Result<std::unique_ptr<UdpSocket>> Bind(const UdpEndpoint& local);

  ~UdpSocket() override;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  long Receive(std::span<std::uint8_t> buffer) noexcept override;
  bool Send(std::span<const std::uint8_t> datagram) noexcept override;

  std::uint16_t local_port() const { return local_port_; }
  bool has_peer() const { return has_peer_; }
  std::uint64_t send_failures() const { return send_failures_; }

 private:
  UdpSocket() = default;
  int fd_ = -1;
  bool learn_peer_ = false;  // device side: the peer is whoever wrote last
  bool has_peer_ = false;
  sockaddr_in peer_{};
  std::uint16_t local_port_ = 0;
  std::uint64_t send_failures_ = 0;
};

}  // namespace fabric::client
