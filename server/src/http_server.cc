#include "fabric/server/http_server.h"

#include <iostream>
#include <mutex>
#include <set>

#include <boost/asio/dispatch.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include "fabric/server/problem.h"

namespace fabric::server {
namespace {

namespace beast = boost::beast;
namespace net = boost::asio;
using tcp = net::ip::tcp;

class Session;

// every open session, so Shutdown can reach the idle ones
struct Registry {
  std::mutex mutex;
  std::set<std::weak_ptr<Session>, std::owner_less<std::weak_ptr<Session>>> sessions;
  bool stopping = false;
};

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket&& socket, const Handler& handler, const HttpLimits& limits, Registry& registry,
          Metrics& metrics)
      : stream_(std::move(socket)), handler_(handler), limits_(limits), registry_(registry), metrics_(metrics) {}

  void Run() {
    net::dispatch(stream_.get_executor(), beast::bind_front_handler(&Session::DoRead, shared_from_this()));
  }

  // on the session's strand: close now if no request has started arriving
  void StopIfIdle() {
    net::dispatch(stream_.get_executor(), [self = shared_from_this()] {
      self->stopping_ = true;
      if (self->reading_ && !(self->parser_ && self->parser_->got_some()) && self->buffer_.size() == 0) {
        beast::error_code ec;
        self->stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
        self->stream_.socket().close(ec);
      }
    });
  }

 private:
  void DoRead() {
    parser_.emplace();
    parser_->body_limit(limits_.body_limit);
    parser_->header_limit(static_cast<std::uint32_t>(limits_.header_limit));
    stream_.expires_after(limits_.read_timeout);
    reading_ = true;
    http::async_read(stream_, buffer_, *parser_, beast::bind_front_handler(&Session::OnRead, shared_from_this()));
  }

  void OnRead(beast::error_code ec, std::size_t) {
    reading_ = false;
    if (ec == http::error::end_of_stream || ec == net::error::operation_aborted || ec == beast::error::timeout ||
        ec == net::error::connection_reset || ec == net::error::bad_descriptor) {
      return Close();
    }
    if (ec == http::error::body_limit) return Reject(http::status::payload_too_large, "Body too large");
    if (ec == http::error::header_limit) {
      return Reject(http::status::request_header_fields_too_large, "Headers too large");
    }
    if (ec) return Reject(http::status::bad_request, "Malformed HTTP request");
    Request req = parser_->release();
    Response res = handler_(req);
    if (stopping_) res.keep_alive(false);
    Write(std::move(res));
  }

  // answers a request that could not be read, then closes (the stream is out of sync)
  void Reject(http::status status, const char* title) {
    Request req;
    req.version(11);
    req.keep_alive(false);
    Problem p;
    p.status = status;
    p.title = title;
    Response res = MakeProblemResponse(req, p);
    res.keep_alive(false);
    Write(std::move(res));
  }

  void Write(Response res) {
    auto sp = std::make_shared<Response>(std::move(res));
    stream_.expires_after(limits_.write_timeout);
    http::async_write(stream_, *sp, [self = shared_from_this(), sp](beast::error_code ec, std::size_t) {
      if (ec || !sp->keep_alive() || self->stopping_) return self->Close();
      self->DoRead();
    });
  }

  void Close() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
    stream_.socket().close(ec);
  }

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  const Handler& handler_;
  const HttpLimits& limits_;
  Registry& registry_;
  Metrics& metrics_;
  bool reading_ = false;
  bool stopping_ = false;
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
      auto session = std::make_shared<Session>(std::move(socket), self->handler_, self->limits_, self->registry_,
                                               self->metrics_);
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
