// The SQLite backend under the store contract (store_contract_test.cc), and what only SQLite
// has: its file's schema version and journal mode.
#include "fabric/catalog/sqlite_store.h"

#include <filesystem>

#include <gtest/gtest.h>
#include <sqlite3.h>

#include "store_backend.h"

namespace fabric::catalog {
namespace testing {
namespace {

std::filesystem::path TestDirectory(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("fabric-store-" + std::to_string(::getpid()) + "-" + name);
}

class SqliteBackend final : public TestBackend {
 public:
  explicit SqliteBackend(const std::string& name) : dir_(TestDirectory(name)) {
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  ~SqliteBackend() override { std::filesystem::remove_all(dir_); }
  std::string path() const { return (dir_ / "catalog.db").string(); }
  Result<std::unique_ptr<Store>> Open() override { return OpenSqliteStore(path()); }
  bool RawExec(const std::string& sql, std::string* error) override {
    sqlite3* db = nullptr;
    sqlite3_open(path().c_str(), &db);
    char* err = nullptr;
    // foreign keys on, as the store's own connections have them
    const int rc = sqlite3_exec(db, ("PRAGMA foreign_keys = ON; " + sql).c_str(), nullptr, nullptr, &err);
    if (error && err) *error = err;
    sqlite3_free(err);
    sqlite3_close(db);
    return rc == SQLITE_OK;
  }

 private:
  std::filesystem::path dir_;
};

}  // namespace

std::unique_ptr<TestBackend> MakeTestBackend(const std::string& name, std::string*) {
  return std::make_unique<SqliteBackend>(name);
}

}  // namespace testing

namespace {

class SqliteStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    backend_ = std::make_unique<testing::SqliteBackend>(
        std::string("sqlite-") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    path_ = backend_->path();
    Reopen();
  }
  void Reopen() {
    store_.reset();
    auto s = OpenSqliteStore(path_);
    ASSERT_TRUE(s) << s.error();
    store_ = std::move(s.value());
  }
  int RawExec(const std::string& sql) { return backend_->RawExec(sql, nullptr) ? SQLITE_OK : SQLITE_ERROR; }

  std::unique_ptr<testing::SqliteBackend> backend_;
  std::string path_;
  std::unique_ptr<Store> store_;
};

TEST_F(SqliteStoreTest, SchemaVersionIsRecordedAndTheJournalIsWal) {
  Reopen();
  sqlite3* db = nullptr;
  sqlite3_open(path_.c_str(), &db);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, "PRAGMA user_version", -1, &st, nullptr);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(st, 0), SqliteSchemaVersion());
  sqlite3_finalize(st);
  sqlite3_prepare_v2(db, "PRAGMA journal_mode", -1, &st, nullptr);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)), "wal");
  sqlite3_finalize(st);
  sqlite3_close(db);
}

TEST_F(SqliteStoreTest, NewerDatabaseIsRefused) {
  store_.reset();
  ASSERT_EQ(RawExec("PRAGMA user_version = 999"), SQLITE_OK);
  auto s = OpenSqliteStore(path_);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find("newer"), std::string::npos);
}

}  // namespace
}  // namespace fabric::catalog
