// Thin RAII wrappers over the SQLite C API: a connection with a cache of prepared
// statements, a statement scope that binds and resets, and a write transaction. Errors are
// thrown as SqliteError inside the backend and turned into Outcomes at the Store boundary.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <sqlite3.h>

namespace fabric::catalog::sqlite {

class SqliteError : public std::runtime_error {
 public:
  SqliteError(const std::string& what, int code) : std::runtime_error(what), code_(code) {}
  int code() const { return code_; }

 private:
  int code_;
};

class Connection {
 public:
  // Opens with foreign keys on, WAL journal, synchronous=FULL and a busy timeout.
  static std::unique_ptr<Connection> Open(const std::string& path, int busy_timeout_ms);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  // Runs fixed SQL with no parameters (pragmas, BEGIN/COMMIT, migration DDL).
  void Exec(const char* sql);
  // The cached prepared statement for `sql` (prepared on first use).
  sqlite3_stmt* Prepare(const std::string& sql);
  // A statement the caller finalizes (not cached).
  sqlite3_stmt* PrepareOnce(const std::string& sql);
  sqlite3* handle() { return db_; }
  std::int64_t Changes() const { return sqlite3_changes64(db_); }

 private:
  explicit Connection(sqlite3* db) : db_(db) {}
  sqlite3* db_;
  std::map<std::string, sqlite3_stmt*> cache_;
};

// One use of a cached statement: bind, step, read columns; reset and unbind on destruction.
class Query {
 public:
  // `cached` = false for SQL assembled per request (filters), so the cache stays bounded
  Query(Connection& conn, const std::string& sql, bool cached = true);
  ~Query();
  Query(const Query&) = delete;
  Query& operator=(const Query&) = delete;

  Query& Bind(int index, const std::string& text);
  Query& Bind(int index, std::int64_t value);
  Query& Bind(int index, int value) { return Bind(index, static_cast<std::int64_t>(value)); }
  Query& Bind(int index, double value);
  // true while a row is available; throws on errors (constraint violations included)
  bool Step();
  void Run();  // steps to completion, expecting no rows

  std::string Text(int column) const;
  std::int64_t Int(int column) const;
  double Real(int column) const;
  bool IsNull(int column) const;

 private:
  Connection& conn_;
  sqlite3_stmt* stmt_;
  bool cached_;
};

// BEGIN IMMEDIATE ... COMMIT; rolls back unless committed.
class WriteTransaction {
 public:
  explicit WriteTransaction(Connection& conn);
  ~WriteTransaction();
  void Commit();

 private:
  Connection& conn_;
  bool done_ = false;
};

// BEGIN (deferred) ... COMMIT: one consistent snapshot for a multi-query read.
class ReadTransaction {
 public:
  explicit ReadTransaction(Connection& conn);
  ~ReadTransaction();

 private:
  Connection& conn_;
};

}  // namespace fabric::catalog::sqlite
