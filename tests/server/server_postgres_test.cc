// fabric-server on a PostgreSQL catalogue, the way to scale out: several server processes on
// one database, started at once, each seeing what the others write. Needs the test PostgreSQL
// server (tests/CMakeLists.txt starts it under ctest; skipped without one).
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "postgres_test_schema.h"
#include "server_fixture.h"

namespace fabric::server::testing {
namespace {

using fabric::testing::PostgresTestSchema;

int Total(int port) {
  auto r = Http(port, "GET", "/api/v1/fabrics?limit=1");
  EXPECT_EQ(r.status, 200) << r.body;
  return r.status == 200 ? nlohmann::json::parse(r.body)["total"].get<int>() : -1;
}

TEST(ServerOnPostgres, TwoServersStartedAtOnceShareOneCatalogue) {
  const std::string server = PostgresTestSchema::ServerConninfo();
  if (server.empty()) GTEST_SKIP() << "no PostgreSQL server: set FABRIC_TEST_POSTGRES or run under ctest";
  PostgresTestSchema schema(server, "server_two_servers");
  ASSERT_TRUE(schema.ok()) << schema.error();
  const std::string db = schema.conninfo();
  // both migrate and seed the same empty catalogue at the same time
  std::unique_ptr<ServerProcess> a, b;
  std::thread start_a([&] { a = ServerProcess::Start(db); }), start_b([&] { b = ServerProcess::Start(db); });
  start_a.join();
  start_b.join();
  ASSERT_TRUE(a && b);
  EXPECT_EQ(Total(a->port()), 15) << "the seed fabrics, once";
  EXPECT_EQ(Total(b->port()), 15);
  // a token made for the catalogue works on either server; an upload to one is read from the other
  const std::string designer = CreateToken(db, "designer");
  ASSERT_EQ(designer.size(), 67u) << "token create failed";
  auto created = Http(a->port(), "POST", "/api/v1/fabrics", TestFabricUpload("shared twill").dump(), Auth(designer));
  ASSERT_EQ(created.status, 201) << created.body;
  const std::string id = nlohmann::json::parse(created.body)["id"].get<std::string>();
  auto read = Http(b->port(), "GET", "/api/v1/fabrics/" + id);
  ASSERT_EQ(read.status, 200) << read.body;
  EXPECT_EQ(nlohmann::json::parse(read.body)["name"], "shared twill");
  EXPECT_EQ(Total(b->port()), 16);
  // an edit through the second server is the next version for both
  auto edited = Http(b->port(), "POST", "/api/v1/fabrics/" + id + "/versions",
                     TestFabricUpload("shared twill, washed").dump(), Auth(designer));
  ASSERT_EQ(edited.status, 201) << edited.body;
  auto latest = Http(a->port(), "GET", "/api/v1/fabrics/" + id);
  ASSERT_EQ(latest.status, 200);
  EXPECT_EQ(nlohmann::json::parse(latest.body)["version"], 2);
  EXPECT_EQ(nlohmann::json::parse(latest.body)["name"], "shared twill, washed");
}

}  // namespace
}  // namespace fabric::server::testing
