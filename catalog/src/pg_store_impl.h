// The PostgreSQL Store: a pool of connections, each lent to one call at a time. The server
// orders concurrent writers itself (row locks), so unlike the SQLite Store no writer mutex is
// needed, and several processes may share the database.
#pragma once

#include <condition_variable>
#include <memory>
#include <mutex>
#include <vector>

#include "fabric/catalog/postgres_store.h"
#include "pg_db.h"

namespace fabric::catalog::pg {

class PostgresStore final : public Store {
 public:
  PostgresStore(const std::string& conninfo, const PostgresOptions& options);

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
  // a connection of the pool for the lifetime of one call, reconnected if the server had
  // closed it
  class Lease {
   public:
    explicit Lease(PostgresStore& store);
    ~Lease();
    Connection& operator*() { return *conn_; }

   private:
    PostgresStore& store_;
    std::unique_ptr<Connection> conn_;
  };

  std::mutex pool_mutex_;
  std::condition_variable pool_cv_;
  std::vector<std::unique_ptr<Connection>> pool_;
};

}  // namespace fabric::catalog::pg
