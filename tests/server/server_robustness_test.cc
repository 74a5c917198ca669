// The server under hostile or unlucky conditions, through real sockets: path traversal,
// oversized bodies and headers, slow clients, SIGTERM in the middle of a request, kill -9 in
// the middle of a burst of writes, and a private portfolio.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>
#include <sqlite3.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "server_fixture.h"

namespace fabric::server::testing {
namespace {

using nlohmann::json;

class StaticFilesTest : public ServerTest {
 protected:
  std::vector<std::string> ServerArgs() override {
    web_ = dir_.path() + "/web";
    std::filesystem::create_directories(web_ + "/css");
    std::ofstream(web_ + "/index.html") << "<h1>portfolio</h1>";
    std::ofstream(web_ + "/css/site.css") << "h1 {}";
    std::ofstream(dir_.path() + "/secret.txt") << "the secret";
    std::filesystem::create_symlink(dir_.path() + "/secret.txt", web_ + "/leak.txt");
    return {"--web-root", web_};
  }
  std::string web_;
};

TEST_F(StaticFilesTest, ServesWebFilesAndNothingOutside) {
  auto index = Get("/");
  ASSERT_EQ(index.status, 200);
  EXPECT_EQ(index.body, "<h1>portfolio</h1>");
  EXPECT_EQ(index.header("content-type"), "text/html; charset=utf-8");
  EXPECT_EQ(Get("/css/site.css").status, 200);
  for (const char* target :
       {"/../secret.txt", "/css/../../secret.txt", "/%2e%2e/secret.txt", "/css/%2e%2e/%2e%2e/secret.txt",
        "/..%2fsecret.txt", "/..%5csecret.txt", "/leak.txt", "/%00index.html", "/css/..", "//etc/passwd",
        "/../../../../etc/passwd", "/%252e%252e/secret.txt"}) {
    const std::string raw = RawExchange(server_->port(), std::string("GET ") + target + " HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
    EXPECT_EQ(raw.find("the secret"), std::string::npos) << target;
    EXPECT_EQ(raw.find("root:"), std::string::npos) << target;
    const bool refused = raw.rfind("HTTP/1.1 404", 0) == 0 || raw.rfind("HTTP/1.1 400", 0) == 0;
    EXPECT_TRUE(refused) << target << ": " << raw.substr(0, 40);
  }
}

class LimitsTest : public ServerTest {
 protected:
  std::vector<std::string> ServerArgs() override { return {"--body-limit", "65536", "--read-timeout", "1000"}; }
};

TEST_F(LimitsTest, OversizedBodyIs413AndNothingIsWritten) {
  json big = TestFabricUpload();
  big["source"] = std::string(70000, 'x');
  EXPECT_EQ(Send("POST", "/api/v1/fabrics", "designer", big.dump()).status, 413);
  // a body that claims to be huge is refused before it is sent
  const std::string raw = RawExchange(server_->port(),
                                      "POST /api/v1/fabrics HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                                      "Authorization: Bearer " + tokens_["designer"] +
                                          "\r\nContent-Length: 100000000\r\n\r\n{");
  EXPECT_EQ(raw.rfind("HTTP/1.1 413", 0), 0u) << raw.substr(0, 60);
  EXPECT_EQ(FabricCount(), 15);
}

TEST_F(LimitsTest, OversizedHeadersAndGarbageAreRefused) {
  const std::string huge = RawExchange(server_->port(), "GET / HTTP/1.1\r\nHost: x\r\nX-Big: " + std::string(20000, 'a') + "\r\n\r\n");
  EXPECT_EQ(huge.rfind("HTTP/1.1 431", 0), 0u) << huge.substr(0, 60);
  const std::string garbage = RawExchange(server_->port(), "THIS IS NOT HTTP\r\n\r\n");
  EXPECT_EQ(garbage.rfind("HTTP/1.1 400", 0), 0u) << garbage.substr(0, 60);
}

TEST_F(LimitsTest, SlowClientIsDisconnectedAndOthersAreServed) {
  // half a request line, then silence: the read timeout closes the connection (RawExchange
  // returns when the server closes it; its own 30 s limit only guards against a hang)
  std::thread slow([&] {
    const std::string reply = RawExchange(server_->port(), "GET /api/v1/fabrics HTTP/1.1\r\nHost:");
    EXPECT_EQ(reply.find("200 OK"), std::string::npos);
  });
  EXPECT_EQ(Get("/healthz").status, 200);  // served while the slow client waits
  slow.join();
  EXPECT_EQ(Get("/healthz").status, 200);
}

TEST_F(ServerTest, SigtermFinishesTheRequestInFlight) {
  const std::string body = TestFabricUpload("in flight").dump();
  const std::string head = "POST /api/v1/fabrics HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                           "Authorization: Bearer " + tokens_["designer"] + "\r\nContent-Length: " +
                           std::to_string(body.size()) + "\r\n\r\n";
  // a plain POSIX socket with a receive timeout, so a broken server fails instead of hanging
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  timeval limit{30, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &limit, sizeof(limit));
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(server_->port()));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
  auto send_all = [&](const std::string& data) {
    size_t sent = 0;
    while (sent < data.size()) {
      const ssize_t n = ::send(fd, data.data() + sent, data.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) return false;
      sent += static_cast<size_t>(n);
    }
    return true;
  };
  ASSERT_TRUE(send_all(head + body.substr(0, body.size() / 2)));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // let the server start reading it
  server_->Signal(SIGTERM);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_TRUE(send_all(body.substr(body.size() / 2)));
  std::string reply;
  std::array<char, 4096> buf{};
  for (;;) {
    const ssize_t n = ::recv(fd, buf.data(), buf.size(), 0);
    if (n <= 0) break;
    reply.append(buf.data(), static_cast<size_t>(n));
  }
  ::close(fd);
  EXPECT_EQ(reply.rfind("HTTP/1.1 201", 0), 0u) << reply.substr(0, 80);
  EXPECT_NE(reply.find("Connection: close"), std::string::npos);
  EXPECT_EQ(server_->Wait(), 0);
  // the write was kept
  StartServer();
  auto list = json::parse(Get("/api/v1/fabrics?composition=polyester%2035%25").body);
  ASSERT_EQ(list["total"], 1);
  EXPECT_EQ(list["items"][0]["name"], "in flight");
}

TEST_F(ServerTest, KillNineMidBurstLosesNoAcknowledgedWrite) {
  std::mutex mutex;
  std::vector<std::pair<std::string, std::string>> acked;  // id, name
  std::atomic<bool> stop{false};
  std::atomic<int> count{0};
  std::atomic<int> writing{2};
  auto writer = [&](const std::string& role) {
    struct Done {
      std::atomic<int>& n;
      ~Done() { --n; }
    } done{writing};
    for (int i = 0; !stop; ++i) {
      const std::string name = role + "-" + std::to_string(i);
      auto r = Send("POST", "/api/v1/fabrics", role, TestFabricUpload(name).dump());
      if (r.status != 201) return;  // the server is gone
      std::lock_guard<std::mutex> lock(mutex);
      acked.emplace_back(json::parse(r.body)["id"], name);
      ++count;
    }
  };
  std::thread a(writer, "designer"), b(writer, "admin");
  while (count < 40 && writing > 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const bool both_writing = writing.load() == 2;
  server_->Signal(SIGKILL);  // while both writers have requests in flight
  EXPECT_EQ(server_->Wait(), 128 + SIGKILL);
  stop = true;
  a.join();
  b.join();
  ASSERT_TRUE(both_writing) << "a writer stopped before the kill";

  StartServer();
  for (const auto& [id, name] : acked) {
    auto r = Get("/api/v1/fabrics/" + id);
    ASSERT_EQ(r.status, 200) << id;
    EXPECT_EQ(json::parse(r.body)["name"], name);
  }
  EXPECT_GE(FabricCount(), 15 + static_cast<int>(acked.size()));
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(db_.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  for (const char* check : {"PRAGMA integrity_check", "PRAGMA foreign_key_check"}) {
    sqlite3_stmt* st = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(db, check, -1, &st, nullptr), SQLITE_OK);
    std::vector<std::string> rows;
    while (sqlite3_step(st) == SQLITE_ROW) rows.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)));
    sqlite3_finalize(st);
    if (std::string(check) == "PRAGMA integrity_check") {
      ASSERT_EQ(rows.size(), 1u);
      EXPECT_EQ(rows[0], "ok");
    } else {
      EXPECT_TRUE(rows.empty()) << rows.size() << " foreign key violations";
    }
  }
  sqlite3_close(db);
}

class PrivateTest : public ServerTest {
 protected:
  std::vector<std::string> ServerArgs() override { return {"--private"}; }
};

TEST_F(PrivateTest, EveryReadNeedsAToken) {
  EXPECT_EQ(Get("/api/v1/fabrics").status, 401);
  EXPECT_EQ(Get("/api/v1/fabrics/matsudaira2015-a").status, 401);
  EXPECT_EQ(Get("/schemas/fabric.json").status, 401);
  EXPECT_EQ(Get("/api/v1/fabrics", "viewer").status, 200);
  EXPECT_EQ(Get("/healthz").status, 200);
}

TEST(ServerCommandLine, HelpAndBadOptions) {
  const std::string help = std::string(FABRIC_SERVER_BINARY) + " --help > /dev/null";
  EXPECT_EQ(std::system(help.c_str()), 0);
  const std::string bad = std::string(FABRIC_SERVER_BINARY) + " --frobnicate 2> /dev/null";
  EXPECT_NE(std::system(bad.c_str()), 0);
  TempDir dir;
  EXPECT_TRUE(CreateToken(dir.path() + "/db", "emperor").empty());
}

}  // namespace
}  // namespace fabric::server::testing
