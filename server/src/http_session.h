// One HTTP connection: reads a request within the read deadline and the size limits, hands it
// to the handler, writes the answer, and reads the next one while the client keeps the
// connection alive. A template over the stream so that tests can run it on Beast's
// test::stream (with fail_count) instead of a socket; the server uses beast::tcp_stream.
#pragma once

#include <chrono>
#include <memory>
#include <optional>

#include <boost/asio/dispatch.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include "fabric/server/http_server.h"
#include "fabric/server/problem.h"

namespace fabric::server {

namespace beast = boost::beast;
namespace net = boost::asio;

// deadlines exist on tcp_stream; a test stream has none
inline void ArmDeadline(beast::tcp_stream& s, std::chrono::milliseconds d) { s.expires_after(d); }
template <class Stream>
void ArmDeadline(Stream&, std::chrono::milliseconds) {}

inline void CloseStream(beast::tcp_stream& s) {
  beast::error_code ec;
  s.socket().shutdown(net::ip::tcp::socket::shutdown_send, ec);
  s.socket().close(ec);
}
template <class Stream>
void CloseStream(Stream& s) {
  s.close();
}

template <class Stream>
class BasicSession : public std::enable_shared_from_this<BasicSession<Stream>> {
 public:
  // `handler` and `limits` must outlive the session (the server owns them).
  BasicSession(Stream&& stream, const Handler& handler, const HttpLimits& limits)
      : stream_(std::move(stream)), handler_(handler), limits_(limits) {}

  void Run() {
    net::dispatch(stream_.get_executor(), beast::bind_front_handler(&BasicSession::DoRead, this->shared_from_this()));
  }

  // On the session's executor: close now if no request has started arriving; otherwise the
  // request in flight is answered with Connection: close.
  void StopIfIdle() {
    net::dispatch(stream_.get_executor(), [self = this->shared_from_this()] {
      self->stopping_ = true;
      if (self->reading_ && !(self->parser_ && self->parser_->got_some()) && self->buffer_.size() == 0) {
        CloseStream(self->stream_);
      }
    });
  }

 private:
  void DoRead() {
    parser_.emplace();
    parser_->body_limit(limits_.body_limit);
    parser_->header_limit(static_cast<std::uint32_t>(limits_.header_limit));
    ArmDeadline(stream_, limits_.read_timeout);
    reading_ = true;
    http::async_read(stream_, buffer_, *parser_,
                     beast::bind_front_handler(&BasicSession::OnRead, this->shared_from_this()));
  }

  void OnRead(beast::error_code ec, std::size_t) {
    reading_ = false;
    if (ec == http::error::end_of_stream || ec == net::error::operation_aborted || ec == beast::error::timeout ||
        ec == net::error::connection_reset || ec == net::error::bad_descriptor || ec == net::error::eof) {
      return CloseStream(stream_);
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
    ArmDeadline(stream_, limits_.write_timeout);
    http::async_write(stream_, *sp, [self = this->shared_from_this(), sp](beast::error_code ec, std::size_t) {
      if (ec || !sp->keep_alive() || self->stopping_) return CloseStream(self->stream_);
      self->DoRead();
    });
  }

  Stream stream_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  const Handler& handler_;
  const HttpLimits& limits_;
  bool reading_ = false;
  bool stopping_ = false;
};

}  // namespace fabric::server
