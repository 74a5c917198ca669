// The PostgreSQL backend under the store contract (store_contract_test.cc), and what only it
// has: a schema version table, several server processes on one database, a server that goes
// away. Each test gets a schema of its own on the server that FABRIC_TEST_POSTGRES names (libpq
// key=value pairs) or that the file FABRIC_TEST_POSTGRES_FILE holds (ctest starts one with
// postgres_test_server.sh); without either, the tests are skipped.
#include "fabric/catalog/postgres_store.h"

#include <thread>

#include <gtest/gtest.h>

#include "postgres_test_schema.h"
#include "store_backend.h"
#include "test_fabrics.h"

namespace fabric::catalog {
namespace testing {
namespace {

using fabric::testing::PostgresTestSchema;

class PostgresBackend final : public TestBackend {
 public:
  PostgresBackend(std::string server, const std::string& name) : schema_(std::move(server), name) {}
  bool ok() const { return schema_.ok(); }
  const std::string& error() const { return schema_.error(); }
  const PostgresTestSchema& schema() const { return schema_; }
  Result<std::unique_ptr<Store>> Open() override { return OpenPostgresStore(schema_.conninfo()); }
  bool RawExec(const std::string& sql, std::string* error) override { return schema_.Exec(sql, error); }

 private:
  PostgresTestSchema schema_;
};

}  // namespace

std::unique_ptr<TestBackend> MakeTestBackend(const std::string& name, std::string* skip) {
  const std::string server = PostgresTestSchema::ServerConninfo();
  if (server.empty()) {
    *skip = "no PostgreSQL server: set FABRIC_TEST_POSTGRES or run under ctest";
    return nullptr;
  }
  auto backend = std::make_unique<PostgresBackend>(server, name);
  if (!backend->ok()) {
    ADD_FAILURE() << "cannot make a schema on " << server << ": " << backend->error();
    *skip = "no schema";
    return nullptr;
  }
  return backend;
}

}  // namespace testing

namespace {

class PostgresStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string server = testing::PostgresTestSchema::ServerConninfo();
    if (server.empty()) GTEST_SKIP() << "no PostgreSQL server: set FABRIC_TEST_POSTGRES or run under ctest";
    backend_ = std::make_unique<testing::PostgresBackend>(
        server, std::string("pg_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    ASSERT_TRUE(backend_->ok()) << backend_->error();
  }
  std::unique_ptr<Store> Open() {
    auto s = backend_->Open();
    EXPECT_TRUE(s) << s.error();
    return s ? std::move(s.value()) : nullptr;
  }

  std::unique_ptr<testing::PostgresBackend> backend_;
};

TEST_F(PostgresStoreTest, SchemaVersionIsRecordedOnceAndANewerDatabaseIsRefused) {
  ASSERT_NE(Open(), nullptr);
  ASSERT_NE(Open(), nullptr);  // a second open migrates nothing
  std::string error;
  // one row per applied migration, the last the build's version
  EXPECT_TRUE(backend_->RawExec("DO $$ BEGIN IF (SELECT count(*) FROM fabric_schema) <> " +
                                    std::to_string(PostgresSchemaVersion()) +
                                    " OR (SELECT max(version) FROM fabric_schema) <> " +
                                    std::to_string(PostgresSchemaVersion()) +
                                    " THEN RAISE EXCEPTION 'wrong schema version'; END IF; END $$",
                                &error))
      << error;
  ASSERT_TRUE(backend_->RawExec("INSERT INTO fabric_schema VALUES (999)", nullptr));
  auto s = backend_->Open();
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find("newer"), std::string::npos) << s.error();
}

TEST_F(PostgresStoreTest, TruncateIsRefusedToo) {
  auto store = Open();
  ASSERT_NE(store, nullptr);
  ASSERT_TRUE(store->CreateFabric(testing::CompleteKesFabric(), "alice", "x", false).ok());
  std::string error;
  EXPECT_FALSE(backend_->RawExec("TRUNCATE fabric_versions CASCADE", &error));
  EXPECT_NE(error.find("never deleted"), std::string::npos) << error;
  EXPECT_EQ(*store->CountFabrics().value, 1);
}

// two server processes on one catalogue: two Stores, each with its own connections
TEST_F(PostgresStoreTest, TwoStoresOnOneDatabaseInterleaveWithoutLosingAVersion) {
  auto a = Open(), b = Open();
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  auto f = a->CreateFabric(testing::CompleteKesFabric(), "alice", "x", false);
  ASSERT_TRUE(f.ok()) << f.message;
  const std::string id = f.value->fabric_id;
  const auto g0 = *b->CatalogGeneration().value;
  auto writer = [&](Store* s, const std::string& who) {
    for (int i = 0; i < 20; ++i) ASSERT_TRUE(s->AddVersion(id, testing::CompleteKesFabric(), who, std::nullopt).ok());
  };
  std::thread ta(writer, a.get(), "a"), tb(writer, b.get(), "b");
  ta.join();
  tb.join();
  auto versions = b->ListVersions(id);
  ASSERT_EQ(versions.value->size(), 41u);
  for (int i = 0; i < 41; ++i) EXPECT_EQ((*versions.value)[static_cast<size_t>(i)].version, i + 1);
  EXPECT_EQ(*a->CatalogGeneration().value, g0 + 40) << "each version bumps the generation once";
  // the same exact id from both: one wins
  const auto seed_a = a->CreateFabric(testing::CompleteKesFabric(), "alice", "shared-id", true);
  const auto seed_b = b->CreateFabric(testing::CompleteKesFabric(), "bob", "shared-id", true);
  EXPECT_TRUE(seed_a.ok());
  EXPECT_EQ(seed_b.code, StoreCode::kConflict);
}

TEST_F(PostgresStoreTest, AServerThatIsNotThereIsAnErrorNotACrash) {
  auto s = OpenPostgresStore("host=/nonexistent-fabric-socket-dir dbname=postgres connect_timeout=2");
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find("cannot connect"), std::string::npos) << s.error();
}

TEST_F(PostgresStoreTest, AConnectionTheServerClosedIsReopened) {
  auto store = Open();
  ASSERT_NE(store, nullptr);
  ASSERT_TRUE(store->Ping().ok());
  // the server ends every connection of this test's store (an administrator, a failover)
  auto end_connections = [&] {
    std::string error;
    ASSERT_TRUE(backend_->RawExec(
        "DO $$ BEGIN IF (SELECT count(*) FILTER (WHERE pg_terminate_backend(pid)) FROM pg_stat_activity "
        "WHERE pid <> pg_backend_pid() AND application_name = '" + backend_->schema().schema() +
            "') = 0 THEN RAISE EXCEPTION 'no connection of the store was ended'; END IF; END $$",
        &error))
        << error;
  };
  end_connections();
  // a read that meets a closed connection runs again on a reopened one
  for (int i = 0; i < 8; ++i) {
    const auto ping = store->Ping();
    EXPECT_TRUE(ping.ok()) << ping.message;
    EXPECT_EQ(*store->CountFabrics().value, 0);
  }
  end_connections();
  // a change is not run twice: it may fail once, cleanly, and the next one goes through
  const auto first = store->CreateFabric(testing::CompleteKesFabric(), "alice", "x", false);
  if (!first.ok()) {
    EXPECT_EQ(first.code, StoreCode::kUnavailable) << first.message;
  }
  EXPECT_TRUE(store->CreateFabric(testing::CompleteKesFabric(), "alice", "y", false).ok());
  EXPECT_EQ(*store->CountFabrics().value, first.ok() ? 2 : 1);
}

TEST(PostgresConninfo, TellsPostgresFromSqlitePaths) {
  EXPECT_TRUE(IsPostgresConninfo("postgresql://fabric@db.example/catalog"));
  EXPECT_TRUE(IsPostgresConninfo("postgres://localhost/catalog"));
  EXPECT_TRUE(IsPostgresConninfo("host=/run/postgresql dbname=catalog"));
  EXPECT_TRUE(IsPostgresConninfo("user=fabric dbname=catalog"));
  EXPECT_FALSE(IsPostgresConninfo("/var/lib/fabrichand/catalog.db"));
  EXPECT_FALSE(IsPostgresConninfo("catalog.db"));
  EXPECT_FALSE(IsPostgresConninfo("./data/host=1.db"));
}

}  // namespace
}  // namespace fabric::catalog
