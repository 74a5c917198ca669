#include "sqlite_db.h"

namespace fabric::catalog::sqlite {
namespace {

[[noreturn]] void Throw(sqlite3* db, const std::string& what, int code) {
  throw SqliteError(what + ": " + (db ? sqlite3_errmsg(db) : sqlite3_errstr(code)), code);
}

}  // namespace

std::unique_ptr<Connection> Connection::Open(const std::string& path, int busy_timeout_ms) {
  sqlite3* db = nullptr;
  const int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX;
  const int rc = sqlite3_open_v2(path.c_str(), &db, flags, nullptr);
  if (rc != SQLITE_OK) {
    std::string msg = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    sqlite3_close(db);
    throw SqliteError("cannot open database " + path + ": " + msg, rc);
  }
  std::unique_ptr<Connection> conn(new Connection(db));
  sqlite3_busy_timeout(db, busy_timeout_ms);
  sqlite3_extended_result_codes(db, 1);
  conn->Exec("PRAGMA foreign_keys = ON");
  conn->Exec("PRAGMA journal_mode = WAL");
  // FULL: the WAL is synced at every commit, so an acknowledged write survives power loss,
  // not only a process crash
  conn->Exec("PRAGMA synchronous = FULL");
  return conn;
}

Connection::~Connection() {
  for (auto& [sql, stmt] : cache_) sqlite3_finalize(stmt);
  sqlite3_close(db_);
}

void Connection::Exec(const char* sql) {
  char* err = nullptr;
  const int rc = sqlite3_exec(db_, sql, nullptr, nullptr, &err);
  if (rc != SQLITE_OK) {
    std::string msg = err ? err : sqlite3_errstr(rc);
    sqlite3_free(err);
    throw SqliteError(std::string("sql failed (") + sql + "): " + msg, rc);
  }
}

sqlite3_stmt* Connection::Prepare(const std::string& sql) {
  if (auto it = cache_.find(sql); it != cache_.end()) return it->second;
  sqlite3_stmt* stmt = nullptr;
  const int rc = sqlite3_prepare_v3(db_, sql.c_str(), -1, SQLITE_PREPARE_PERSISTENT, &stmt, nullptr);
  if (rc != SQLITE_OK) Throw(db_, "prepare", rc);
  cache_.emplace(sql, stmt);
  return stmt;
}

sqlite3_stmt* Connection::PrepareOnce(const std::string& sql) {
  sqlite3_stmt* stmt = nullptr;
  const int rc = sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt, nullptr);
  if (rc != SQLITE_OK) Throw(db_, "prepare", rc);
  return stmt;
}

Query::Query(Connection& conn, const std::string& sql, bool cached)
    : conn_(conn), stmt_(cached ? conn.Prepare(sql) : conn.PrepareOnce(sql)), cached_(cached) {}

Query::~Query() {
  if (!cached_) {
    sqlite3_finalize(stmt_);
    return;
  }
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

Query& Query::Bind(int index, const std::string& text) {
  const int rc = sqlite3_bind_text(stmt_, index, text.data(), static_cast<int>(text.size()),
                                   SQLITE_TRANSIENT);
  if (rc != SQLITE_OK) Throw(conn_.handle(), "bind", rc);
  return *this;
}

Query& Query::Bind(int index, std::int64_t value) {
  const int rc = sqlite3_bind_int64(stmt_, index, value);
  if (rc != SQLITE_OK) Throw(conn_.handle(), "bind", rc);
  return *this;
}

Query& Query::Bind(int index, double value) {
  const int rc = sqlite3_bind_double(stmt_, index, value);
  if (rc != SQLITE_OK) Throw(conn_.handle(), "bind", rc);
  return *this;
}

bool Query::Step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  Throw(conn_.handle(), "step", rc);
}

void Query::Run() {
  while (Step()) {
  }
}

std::string Query::Text(int column) const {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, column));
  return p ? std::string(p, static_cast<size_t>(sqlite3_column_bytes(stmt_, column))) : std::string();
}

std::int64_t Query::Int(int column) const { return sqlite3_column_int64(stmt_, column); }
double Query::Real(int column) const { return sqlite3_column_double(stmt_, column); }
bool Query::IsNull(int column) const { return sqlite3_column_type(stmt_, column) == SQLITE_NULL; }

WriteTransaction::WriteTransaction(Connection& conn) : conn_(conn) { conn_.Exec("BEGIN IMMEDIATE"); }

WriteTransaction::~WriteTransaction() {
  if (!done_) sqlite3_exec(conn_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
}

void WriteTransaction::Commit() {
  conn_.Exec("COMMIT");
  done_ = true;
}

ReadTransaction::ReadTransaction(Connection& conn) : conn_(conn) { conn_.Exec("BEGIN"); }
ReadTransaction::~ReadTransaction() { sqlite3_exec(conn_.handle(), "COMMIT", nullptr, nullptr, nullptr); }

}  // namespace fabric::catalog::sqlite
