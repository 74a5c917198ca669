// The HTTP session on Beast's test::stream: no sockets. fail_count fails the n-th operation
// for n = 0, 1, 2, ... (Beast's test/beast/http/read.cpp idea) and the session must neither
// crash nor hang at any of them, and answer once the failure comes late enough.
#include "http_session.h"

#include <boost/beast/_experimental/test/stream.hpp>
#include <gtest/gtest.h>

namespace fabric::server {
namespace {

using TestStream = beast::test::stream;

Response Echo(const Request& req) {
  Response res{http::status::ok, req.version()};
  res.set(http::field::content_type, "text/plain");
  res.body() = "target " + std::string(req.target());
  res.keep_alive(req.keep_alive());
  res.prepare_payload();
  return res;
}

// runs one session with the client's bytes already waiting on the server side; the last request
// says Connection: close (or is refused), so the session ends by itself. Returns what the client
// received.
std::string Exchange(const std::string& request, const HttpLimits& limits,
                     std::optional<beast::test::fail_count> fail = std::nullopt) {
  net::io_context ioc;
  TestStream server = fail ? TestStream(ioc, *fail) : TestStream(ioc);
  TestStream client(ioc);
  server.connect(client);
  server.append(request);
  const Handler handler = Echo;
  auto session = std::make_shared<BasicSession<TestStream>>(std::move(server), handler, limits);
  session->Run();
  ioc.run();
  return std::string(client.str());
}

TEST(HttpSession, AnswersEachRequestOnAKeptAliveConnection) {
  const std::string out = Exchange("GET /a HTTP/1.1\r\nHost: x\r\n\r\nGET /b HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n", {});
  EXPECT_EQ(out.rfind("HTTP/1.1 200 OK", 0), 0u) << out;
  EXPECT_NE(out.find("target /a"), std::string::npos);
  EXPECT_NE(out.find("target /b"), std::string::npos);
}

TEST(HttpSession, BodyOverTheLimitIs413) {
  HttpLimits limits;
  limits.body_limit = 10;
  const std::string out = Exchange("POST / HTTP/1.1\r\nHost: x\r\nContent-Length: 11\r\n\r\n01234567890", limits);
  EXPECT_EQ(out.rfind("HTTP/1.1 413", 0), 0u) << out;
  EXPECT_NE(out.find("application/problem+json"), std::string::npos);
}

TEST(HttpSession, HeadersOverTheLimitAre431AndGarbageIs400) {
  HttpLimits limits;
  limits.header_limit = 64;
  EXPECT_EQ(Exchange("GET / HTTP/1.1\r\nX: " + std::string(200, 'a') + "\r\n\r\n", limits).rfind("HTTP/1.1 431", 0), 0u);
  EXPECT_EQ(Exchange("NOT HTTP\r\n\r\n", {}).rfind("HTTP/1.1 400", 0), 0u);
}

TEST(HttpSession, SurvivesAFailureAtEveryOperation) {
  const std::string request = "GET /x HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n";
  bool answered = false;
  for (std::size_t n = 0; n < 50 && !answered; ++n) {
    const std::string out = Exchange(request, {}, beast::test::fail_count(n));
    // nothing, or a whole HTTP answer: never a torn one
    EXPECT_TRUE(out.empty() || (out.rfind("HTTP/1.1 ", 0) == 0 && out.find("\r\n\r\n") != std::string::npos)) << n;
    answered = out.rfind("HTTP/1.1 200 OK", 0) == 0;
  }
  EXPECT_TRUE(answered);
}

}  // namespace
}  // namespace fabric::server
