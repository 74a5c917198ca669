#include "fabric/client/udp_socket.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace fabric::client {

namespace {

Result<sockaddr_in> ToAddress(const UdpEndpoint& endpoint) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(endpoint.port);
  const std::string host = endpoint.host == "localhost" ? "127.0.0.1" : endpoint.host;
  if (inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1) {
    return Error{"'" + endpoint.host + "' is not an IPv4 address (or localhost)"};
  }
  return a;
}

std::string Errno(const std::string& what) { return what + ": " + std::strerror(errno); }

}  // namespace

Result<UdpEndpoint> ParseUdpUrl(const std::string& url) {
  const std::string scheme = "udp://";
  if (url.rfind(scheme, 0) != 0)
    return Error{"device '" + url + "' must look like udp://HOST:PORT"};
  const std::string rest = url.substr(scheme.size());
  const auto colon = rest.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == rest.size()) {
    return Error{"device '" + url + "' must look like udp://HOST:PORT"};
  }
  UdpEndpoint e;
  e.host = rest.substr(0, colon);
  const std::string port = rest.substr(colon + 1);
  if (port.find_first_not_of("0123456789") != std::string::npos || port.size() > 5) {
    return Error{"device '" + url + "': port '" + port + "' is not a number"};
  }
  const long p = std::stol(port);
  if (p < 1 || p > 65535) return Error{"device '" + url + "': port must be 1..65535"};
  e.port = static_cast<std::uint16_t>(p);
  auto address = ToAddress(e);
  if (!address) return Error{"device '" + url + "': " + address.error()};
  return e;
}

Result<std::unique_ptr<UdpSocket>> UdpSocket::Connect(const UdpEndpoint& peer) {
  auto address = ToAddress(peer);
  if (!address) return Error{address.error()};
  auto bound = Bind(UdpEndpoint{"0.0.0.0", 0});
  if (!bound) return bound;
  std::unique_ptr<UdpSocket> s = std::move(bound.value());
  s->learn_peer_ = false;
  s->peer_ = *address;
  s->has_peer_ = true;
  return s;
}

Result<std::unique_ptr<UdpSocket>> UdpSocket::Bind(const UdpEndpoint& local) {
  auto address = ToAddress(local);
  if (!address) return Error{address.error()};
  std::unique_ptr<UdpSocket> s(new UdpSocket());
  s->fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (s->fd_ < 0) return Error{Errno("socket")};
  if (::bind(s->fd_, reinterpret_cast<const sockaddr*>(&address.value()), sizeof(sockaddr_in)) !=
      0) {
    return Error{Errno("bind " + local.host + ":" + std::to_string(local.port))};
  }
  sockaddr_in actual{};
  socklen_t len = sizeof(actual);
  ::getsockname(s->fd_, reinterpret_cast<sockaddr*>(&actual), &len);
  s->local_port_ = ntohs(actual.sin_port);
  s->learn_peer_ = true;
  return s;
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

long UdpSocket::Receive(std::span<std::uint8_t> buffer) noexcept {
  sockaddr_in from{};
  socklen_t len = sizeof(from);
  // MSG_TRUNC: return the real length, so an oversized datagram is seen as the wrong size
  const ssize_t n = ::recvfrom(fd_, buffer.data(), buffer.size(), MSG_TRUNC,
                               reinterpret_cast<sockaddr*>(&from), &len);
  if (n < 0) return -1;
  if (learn_peer_) {
    peer_ = from;
    has_peer_ = true;
  } else if (from.sin_addr.s_addr != peer_.sin_addr.s_addr || from.sin_port != peer_.sin_port) {
    // the host listens to its device only; a stray sender's datagram is reported as empty
    // (length 0), which the decoder counts as wrong size
    return 0;
  }
  return static_cast<long>(n);
}

bool UdpSocket::Send(std::span<const std::uint8_t> datagram) noexcept {
  if (!has_peer_) return false;
  const ssize_t n = ::sendto(fd_, datagram.data(), datagram.size(), 0,
                             reinterpret_cast<const sockaddr*>(&peer_), sizeof(peer_));
  if (n != static_cast<ssize_t>(datagram.size())) {
    ++send_failures_;
    return false;
  }
  return true;
}

}  // namespace fabric::client
