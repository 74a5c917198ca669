// Test fixture helpers: a real fabric-server process on a free loopback port with its own
// database, a blocking HTTP client (Boost.Beast) and a raw-bytes client for malformed input.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace fabric::server::testing {

// A temporary directory removed at destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

class ServerProcess {
 public:
  // Starts build/bin/fabric-server --db DB --listen 127.0.0.1:0 EXTRA... and waits for its
  // "listening on" line. Fails the test (returns nullptr) when it does not start.
  static std::unique_ptr<ServerProcess> Start(const std::string& db, const std::vector<std::string>& extra = {});
  ~ServerProcess();  // SIGTERM, then wait

  int port() const { return port_; }
  pid_t pid() const { return pid_; }
  void Signal(int sig);
  // Waits for the process to end; returns its exit status (or 128 + signal).
  int Wait();

 private:
  pid_t pid_ = -1;
  int port_ = 0;
  int stdout_fd_ = -1;
  bool reaped_ = false;
};

// Runs `fabric-server token create --role ROLE --db DB` and returns the token it prints.
std::string CreateToken(const std::string& db, const std::string& role);

struct HttpReply {
  int status = 0;  // 0: the connection failed or was closed without a response
  std::string body;
  std::map<std::string, std::string> headers;  // lower-case names
  std::string header(const std::string& name) const {
    auto it = headers.find(name);
    return it == headers.end() ? "" : it->second;
  }
};

// One request on a fresh connection (30 s I/O limit, so a broken server fails the test
// instead of hanging it).
HttpReply Http(int port, const std::string& method, const std::string& target, const std::string& body = "",
               const std::map<std::string, std::string>& headers = {});

// Sends raw bytes, then reads until the server closes (or 30 s pass). Returns what came back.
std::string RawExchange(int port, const std::string& bytes);

// Bearer header map for a token, with JSON content type.
std::map<std::string, std::string> Auth(const std::string& token);

}  // namespace fabric::server::testing
