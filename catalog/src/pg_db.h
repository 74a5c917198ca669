// Thin RAII wrappers over libpq: a connection with a cache of named prepared statements, the
// rows of a result, the text parameters of a statement, and a transaction scope. Errors are
// thrown as PgError (with the server's SQLSTATE) inside the backend and turned into Outcomes
// at the Store boundary (pg_guard.h).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <libpq-fe.h>

namespace fabric::catalog::pg {

class PgError : public std::runtime_error {
 public:
  PgError(const std::string& what, std::string sqlstate) : std::runtime_error(what), sqlstate_(std::move(sqlstate)) {}
  const std::string& sqlstate() const { return sqlstate_; }
  // class 23: a unique key, a foreign key, a check or one of the immutability triggers
  bool IsConstraint() const { return sqlstate_.rfind("23", 0) == 0; }
  // the connection is gone: class 08, or the server shutting this session down (57P01-57P03)
  bool IsConnectionLost() const { return sqlstate_.rfind("08", 0) == 0 || sqlstate_.rfind("57P0", 0) == 0; }

 private:
  std::string sqlstate_;
};

// The parameters of one statement, $1, $2, ... in order, sent as text apart from the SQL.
class Params {
 public:
  Params& Add(const std::string& text);
  Params& Add(const char* text) { return Add(std::string(text)); }
  Params& Add(std::int64_t value);
  Params& Add(int value) { return Add(static_cast<std::int64_t>(value)); }
  Params& Add(double value);  // 17 significant digits: the double comes back to the bit
  Params& AddNull();
  int size() const { return static_cast<int>(values_.size()); }
  const std::vector<std::optional<std::string>>& values() const { return values_; }

 private:
  std::vector<std::optional<std::string>> values_;
};

class Rows;

// One row of a result, read by column (the shape store_sql.h's readers take).
class Row {
 public:
  Row(const Rows& rows, int row) : rows_(rows), row_(row) {}
  std::string Text(int column) const;
  std::int64_t Int(int column) const;

 private:
  const Rows& rows_;
  int row_;
};

// The rows of one statement's result.
class Rows {
 public:
  explicit Rows(PGresult* result) : result_(result, PQclear) {}
  int size() const { return PQntuples(result_.get()); }
  bool empty() const { return size() == 0; }
  std::string Text(int row, int column) const;
  std::int64_t Int(int row, int column) const;
  bool Null(int row, int column) const { return PQgetisnull(result_.get(), row, column) != 0; }
  Row at(int row) const { return Row(*this, row); }
  // rows an INSERT, UPDATE or DELETE touched
  std::int64_t Affected() const;

 private:
  std::unique_ptr<PGresult, void (*)(PGresult*)> result_;
};

class Connection {
 public:
  // Connects with `conninfo` (key=value pairs or a postgresql:// URI); throws PgError.
  static std::unique_ptr<Connection> Open(const std::string& conninfo);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  // Runs `sql` with `params`. Cached: prepared once under a name of its own and executed by
  // name after that; uncached (SQL assembled per request) runs as an unnamed statement.
  Rows Exec(const std::string& sql, const Params& params = {}, bool cached = true);
  // Runs fixed SQL without parameters, several statements at once (migrations, BEGIN, COMMIT).
  void ExecScript(const std::string& sql);
  // Reconnects if the server closed the connection (its prepared statements go with it).
  void EnsureConnected();

 private:
  Connection(PGconn* conn, std::string conninfo) : conn_(conn), conninfo_(std::move(conninfo)) {}
  Rows Check(PGresult* result);
  PGconn* conn_;
  std::string conninfo_;
  std::map<std::string, std::string> prepared_;  // SQL -> statement name
};

// BEGIN on construction; ROLLBACK on destruction unless committed.
class Transaction {
 public:
  explicit Transaction(Connection& conn);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void Commit();

 private:
  Connection& conn_;
  bool done_ = false;
};

}  // namespace fabric::catalog::pg
