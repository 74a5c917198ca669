#include "fabric/server/http_server.h"

#include <iostream>
#include <mutex>
#include <set>

#include <boost/asio/strand.hpp>

#include "http_session.h"

namespace fabric::server {
namespace {

using tcp = net::ip::tcp;  // beast and net come from http_session.h

using Session = BasicSession<beast::tcp_stream>;

// every open session, so Shutdown can reach the idle ones
struct Registry {
  std::mutex mutex;
  std::set<std::weak_ptr<Session>, std::owner_less<std::weak_ptr<Session>>> sessions;
  bool stopping = false;
};

}  // namespace

struct HttpServer::Impl : std::enable_shared_from_this<HttpServer::Impl> {
  Impl(net::io_context& ioc, Handler handler, HttpLimits limits, Metrics& metrics)
      : ioc_(ioc), acceptor_(net::make_strand(ioc)), handler_(std::move(handler)), limits_(limits), metrics_(metrics) {}

  void Accept() {
    acceptor_.async_accept(net::make_strand(ioc_), [self = shared_from_this()](beast::error_code ec, tcp::socket socket) {
      if (ec) {
        if (ec == net::error::operation_aborted || !self->acceptor_.is_open()) return;
        return self->Accept();  // e.g. too many open files: keep serving the others
      }
      auto session = std::make_shared<Session>(beast::tcp_stream(std::move(socket)), self->handler_, self->limits_);
      {
        std::lock_guard<std::mutex> lock(self->registry_.mutex);
        if (self->registry_.stopping) return;
        // forget sessions that have ended
        for (auto it = self->registry_.sessions.begin(); it != self->registry_.sessions.end();) {
          it = it->expired() ? self->registry_.sessions.erase(it) : std::next(it);
        }
        self->registry_.sessions.insert(session);
        self->metrics_.SetOpenConnections(static_cast<int>(self->registry_.sessions.size()));
      }
      session->Run();
      self->Accept();
    });
  }

  net::io_context& ioc_;
  tcp::acceptor acceptor_;
  Handler handler_;
  HttpLimits limits_;
  Metrics& metrics_;
  Registry registry_;
};

HttpServer::HttpServer(net::io_context& ioc, const tcp::endpoint& endpoint, Handler handler, HttpLimits limits,
                       Metrics& metrics)
    : impl_(std::make_shared<Impl>(ioc, std::move(handler), limits, metrics)) {
  auto& a = impl_->acceptor_;
  a.open(endpoint.protocol());
  a.set_option(net::socket_base::reuse_address(true));
  a.bind(endpoint);
  a.listen(net::socket_base::max_listen_connections);
}

HttpServer::~HttpServer() = default;

tcp::endpoint HttpServer::local_endpoint() const { return impl_->acceptor_.local_endpoint(); }

void HttpServer::Start() { impl_->Accept(); }

void HttpServer::Shutdown() {
  net::dispatch(impl_->acceptor_.get_executor(), [impl = impl_] {
    beast::error_code ec;
    impl->acceptor_.close(ec);
    std::vector<std::shared_ptr<Session>> open;
    {
      std::lock_guard<std::mutex> lock(impl->registry_.mutex);
      impl->registry_.stopping = true;
      for (auto& w : impl->registry_.sessions) {
        if (auto s = w.lock()) open.push_back(s);
      }
    }
    for (auto& s : open) s->StopIfIdle();
  });
}

}  // namespace fabric::server
