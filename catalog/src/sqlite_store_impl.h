// The SQLite Store: one writer connection behind a mutex, a small pool of reader connections
// (WAL lets them read while the writer commits).
#pragma once

#include <condition_variable>
#include <memory>
#include <mutex>
#include <vector>

#include "fabric/catalog/sqlite_store.h"
#include "sqlite_db.h"

namespace fabric::catalog::sqlite {

class SqliteStore final : public Store {
 public:
  SqliteStore(const std::string& path, const SqliteOptions& options);

  Outcome<FabricVersion> CreateFabric(const FabricSpec& spec, const std::string& uploaded_by,
                                      const std::string& id_hint, bool exact_id) override;
  Outcome<FabricVersion> AddVersion(const std::string& fabric_id, const FabricSpec& spec,
                                    const std::string& uploaded_by,
                                    std::optional<int> expected_latest) override;
  Outcome<FabricVersion> GetFabric(const std::string& fabric_id, std::optional<int> version) override;
  Outcome<std::vector<FabricVersion>> ListVersions(const std::string& fabric_id) override;
  Outcome<FabricPage> ListFabrics(const FabricQuery& query) override;
  Outcome<int> CountFabrics() override;
  Outcome<std::int64_t> CatalogGeneration() override;

  Outcome<SessionRecord> CreateSession(const SessionRecord& session) override;
  Outcome<SessionRecord> GetSession(const std::string& id) override;
  Outcome<SessionRecord> SetSessionState(const std::string& id, const std::vector<SessionState>& from,
                                         SessionState state, const std::string& error) override;
  Outcome<int> FailInterruptedSessions(const std::string& reason) override;

  Outcome<PutResultKind> PutResult(const ResultRecord& result) override;
  Outcome<ResultRecord> GetResult(const std::string& session_id) override;
  Outcome<std::vector<ResultRecord>> ListResultsForFabric(const std::string& fabric_id) override;

  Outcome<TokenRecord> CreateToken(const std::string& sha256_hex, const std::string& role,
                                   const std::string& label) override;
  Outcome<TokenRecord> FindToken(const std::string& sha256_hex) override;
  Outcome<bool> Ping() override;

 private:
  // a reader connection for the lifetime of one call
  class ReaderLease {
   public:
    explicit ReaderLease(SqliteStore& store);
    ~ReaderLease();
    Connection& operator*() { return *conn_; }

   private:
    SqliteStore& store_;
    std::unique_ptr<Connection> conn_;
  };

  void InsertVersion(Connection& conn, const FabricVersion& v);

  std::mutex write_mutex_;
  std::unique_ptr<Connection> writer_;
  std::mutex readers_mutex_;
  std::condition_variable readers_cv_;
  std::vector<std::unique_ptr<Connection>> readers_;
};

}  // namespace fabric::catalog::sqlite
