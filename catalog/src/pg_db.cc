#include "pg_db.h"

#include <cstdio>
#include <cstdlib>

namespace fabric::catalog::pg {
namespace {

std::string ConnectionMessage(PGconn* conn) {
  std::string m = PQerrorMessage(conn);
  while (!m.empty() && (m.back() == '\n' || m.back() == ' ')) m.pop_back();
  return m;
}

// a lost connection has no SQLSTATE from the server: class 08 (connection exception)
constexpr const char* kConnectionFailure = "08006";

// each session's settings: the catalogue's text is UTF-8 JSON and ISO timestamps; the server's
// notices are not ours to print
constexpr const char* kSessionSettings = "SET client_encoding = 'UTF8'; SET client_min_messages = warning";

}  // namespace

Params& Params::Add(const std::string& text) {
  values_.emplace_back(text);
  return *this;
}

Params& Params::Add(std::int64_t value) {
  values_.emplace_back(std::to_string(value));
  return *this;
}

Params& Params::Add(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  values_.emplace_back(buffer);
  return *this;
}

Params& Params::AddNull() {
  values_.emplace_back(std::nullopt);
  return *this;
}

std::string Rows::Text(int row, int column) const {
  return std::string(PQgetvalue(result_.get(), row, column),
                     static_cast<size_t>(PQgetlength(result_.get(), row, column)));
}

std::int64_t Rows::Int(int row, int column) const {
  const std::string text = Text(row, column);
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0') throw PgError("column " + std::to_string(column) + " is not an integer: '" + text + "'", "XX000");
  return v;
}

std::string Row::Text(int column) const { return rows_.Text(row_, column); }
std::int64_t Row::Int(int column) const { return rows_.Int(row_, column); }

std::int64_t Rows::Affected() const {
  const char* n = PQcmdTuples(result_.get());
  return n && *n ? std::strtoll(n, nullptr, 10) : 0;
}

std::unique_ptr<Connection> Connection::Open(const std::string& conninfo) {
  PGconn* conn = PQconnectdb(conninfo.c_str());
  if (!conn) throw PgError("postgresql: out of memory", kConnectionFailure);
  if (PQstatus(conn) != CONNECTION_OK) {
    const std::string m = ConnectionMessage(conn);
    PQfinish(conn);
    throw PgError("postgresql: cannot connect: " + m, kConnectionFailure);
  }
  auto c = std::unique_ptr<Connection>(new Connection(conn, conninfo));
  c->ExecScript(kSessionSettings);
  return c;
}

Connection::~Connection() { PQfinish(conn_); }

void Connection::EnsureConnected() {
  if (PQstatus(conn_) == CONNECTION_OK) return;
  PQreset(conn_);
  prepared_.clear();
  if (PQstatus(conn_) != CONNECTION_OK) {
    throw PgError("postgresql: connection lost: " + ConnectionMessage(conn_), kConnectionFailure);
  }
  ExecScript(kSessionSettings);
}

Rows Connection::Check(PGresult* result) {
  if (!result) throw PgError("postgresql: " + ConnectionMessage(conn_), kConnectionFailure);
  const ExecStatusType status = PQresultStatus(result);
  if (status == PGRES_COMMAND_OK || status == PGRES_TUPLES_OK) return Rows(result);
  const char* state = PQresultErrorField(result, PG_DIAG_SQLSTATE);
  std::string message = PQresultErrorMessage(result);
  while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
  const std::string sqlstate = state ? state : kConnectionFailure;
  PQclear(result);
  // the message reaches API clients (as SQLite's does): the server's words, not the statement
  throw PgError("postgresql: " + message, sqlstate);
}

Rows Connection::Exec(const std::string& sql, const Params& params, bool cached) {
  std::vector<const char*> values;
  values.reserve(params.values().size());
  for (const auto& v : params.values()) values.push_back(v ? v->c_str() : nullptr);
  if (!cached) {
    return Check(PQexecParams(conn_, sql.c_str(), params.size(), nullptr, values.data(), nullptr, nullptr, 0));
  }
  auto it = prepared_.find(sql);
  if (it == prepared_.end()) {
    const std::string name = "fabric_" + std::to_string(prepared_.size() + 1);
    Check(PQprepare(conn_, name.c_str(), sql.c_str(), params.size(), nullptr));
    it = prepared_.emplace(sql, name).first;
  }
  return Check(PQexecPrepared(conn_, it->second.c_str(), params.size(), values.data(), nullptr, nullptr, 0));
}

void Connection::ExecScript(const std::string& sql) { Check(PQexec(conn_, sql.c_str())); }

Transaction::Transaction(Connection& conn) : conn_(conn) { conn_.ExecScript("BEGIN"); }

Transaction::~Transaction() {
  if (done_) return;
  try {
    conn_.ExecScript("ROLLBACK");
  } catch (const PgError&) {
    // a lost connection rolls back on the server by itself
  }
}

void Transaction::Commit() {
  conn_.ExecScript("COMMIT");
  done_ = true;
}

}  // namespace fabric::catalog::pg
