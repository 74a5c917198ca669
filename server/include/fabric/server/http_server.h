// The network side, after Beast's async server example: a listener accepts, one session per
// connection owns its stream, its timeouts and its body limit, and hands each parsed request
// to a handler (Api::Handle) that knows nothing about sockets.
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>

#include "fabric/server/http.h"
#include "fabric/server/metrics.h"

namespace fabric::server {

struct HttpLimits {
  std::size_t body_limit = 1 << 20;     // bytes; larger bodies get 413
  std::size_t header_limit = 16 << 10;  // bytes; larger headers get 431
  // the whole request (headers and body) must arrive within this time, so a slow client
  // cannot hold a connection; an idle keep-alive connection is closed after it too
  std::chrono::milliseconds read_timeout{10000};
  std::chrono::milliseconds write_timeout{10000};
};

using Handler = std::function<Response(const Request&)>;

class HttpServer {
 public:
  HttpServer(boost::asio::io_context& ioc, const boost::asio::ip::tcp::endpoint& endpoint, Handler handler,
             HttpLimits limits, Metrics& metrics);
  ~HttpServer();

  boost::asio::ip::tcp::endpoint local_endpoint() const;
  void Start();
  // Graceful: stops accepting, closes idle connections, lets requests in flight finish and
  // be answered (with Connection: close). io_context::run returns once all are done.
  void Shutdown();

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace fabric::server
