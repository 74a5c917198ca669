#include "server_process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <stdexcept>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <gtest/gtest.h>

#ifndef FABRIC_SERVER_BINARY
#error "FABRIC_SERVER_BINARY must name the fabric-server executable"
#endif

namespace fabric::server::testing {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;

constexpr auto kIoLimit = std::chrono::seconds(30);

}  // namespace

TempDir::TempDir() {
  std::string templ = (std::filesystem::temp_directory_path() / "fabric-server-test-XXXXXX").string();
  if (!mkdtemp(templ.data())) throw std::runtime_error("mkdtemp failed");
  path_ = templ;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::unique_ptr<ServerProcess> ServerProcess::Start(const std::string& db, const std::vector<std::string>& extra) {
  int fds[2];
  if (pipe(fds) != 0) return nullptr;
  std::vector<std::string> args = {FABRIC_SERVER_BINARY, "--db", db, "--listen", "127.0.0.1:0"};
  args.insert(args.end(), extra.begin(), extra.end());
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(fds[1], STDOUT_FILENO);
    close(fds[0]);
    close(fds[1]);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(fds[1]);
  auto p = std::unique_ptr<ServerProcess>(new ServerProcess());
  p->pid_ = pid;
  p->stdout_fd_ = fds[0];
  // read the first line: "fabric-server listening on http://127.0.0.1:PORT"
  std::string line;
  char c;
  while (read(fds[0], &c, 1) == 1 && c != '\n') line += c;
  const auto colon = line.rfind(':');
  if (line.find("listening on") == std::string::npos || colon == std::string::npos) {
    ADD_FAILURE() << "fabric-server did not start: '" << line << "'";
    return nullptr;
  }
  p->port_ = std::atoi(line.c_str() + colon + 1);
  return p;
}

ServerProcess::~ServerProcess() {
  if (!reaped_ && pid_ > 0) {
    kill(pid_, SIGTERM);
    Wait();
  }
  if (stdout_fd_ >= 0) close(stdout_fd_);
}

void ServerProcess::Signal(int sig) { kill(pid_, sig); }

int ServerProcess::Wait() {
  if (reaped_) return -1;
  int status = 0;
  waitpid(pid_, &status, 0);
  reaped_ = true;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

namespace {
// a word for sh -c: in single quotes, each ' in it as '\''
std::string ShellQuote(const std::string& word) {
  std::string out = "'";
  for (char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
}  // namespace

std::string CreateToken(const std::string& db, const std::string& role) {
  const std::string cmd = std::string(FABRIC_SERVER_BINARY) + " token create --role " + ShellQuote(role) + " --db " +
                          ShellQuote(db) + " 2>/dev/null";
  FILE* f = popen(cmd.c_str(), "r");
  if (!f) return "";
  std::array<char, 256> buf{};
  std::string out;
  while (fgets(buf.data(), buf.size(), f)) out += buf.data();
  pclose(f);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

// Async operations on a tcp_stream honour its expiry (sync ones would not), so a silent
// server fails the test after kIoLimit instead of hanging it.
HttpReply Http(int port, const std::string& method, const std::string& target, const std::string& body,
               const std::map<std::string, std::string>& headers) {
  HttpReply reply;
  net::io_context ioc;
  beast::tcp_stream stream(ioc);
  http::request<http::string_body> req{http::string_to_verb(method), target, 11};
  req.set(http::field::host, "127.0.0.1");
  for (const auto& [k, v] : headers) req.set(k, v);
  if (!body.empty() || method == "POST" || method == "PUT") {
    req.body() = body;
    req.prepare_payload();
  }
  beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.body_limit(64 << 20);
  stream.expires_after(kIoLimit);
  stream.async_connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)),
                       [&](beast::error_code ec) {
                         if (ec) return;
                         http::async_write(stream, req, [&](beast::error_code wec, size_t) {
                           if (wec) return;
                           http::async_read(stream, buffer, parser, [&](beast::error_code rec, size_t) {
                             if (rec) return;
                             auto res = parser.release();
                             reply.status = static_cast<int>(res.result_int());
                             reply.body = res.body();
                             for (const auto& field : res) {
                               std::string name(field.name_string());
                               for (auto& ch : name) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
                               reply.headers[name] = std::string(field.value());
                             }
                           });
                         });
                       });
  ioc.run();
  return reply;
}

std::string RawExchange(int port, const std::string& bytes) {
  std::string out;
  net::io_context ioc;
  beast::tcp_stream stream(ioc);
  std::array<char, 4096> buf{};
  std::function<void()> read_more = [&] {
    stream.async_read_some(net::buffer(buf), [&](beast::error_code ec, size_t n) {
      out.append(buf.data(), n);
      if (!ec) read_more();
    });
  };
  stream.expires_after(kIoLimit);
  stream.async_connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)),
                       [&](beast::error_code ec) {
                         if (ec) return;
                         net::async_write(stream, net::buffer(bytes), [&](beast::error_code wec, size_t) {
                           if (!wec) read_more();
                         });
                       });
  ioc.run();
  return out;
}

std::map<std::string, std::string> Auth(const std::string& token) {
  return {{"Authorization", "Bearer " + token}, {"Content-Type", "application/json"}};
}

}  // namespace fabric::server::testing
