#include "postgres_test_schema.h"

#include <unistd.h>

#include <cctype>
#include <cstdlib>
#include <fstream>

#include <libpq-fe.h>

namespace fabric::testing {
namespace {

bool ExecOn(const std::string& conninfo, const std::string& sql, std::string* error) {
  PGconn* conn = PQconnectdb(conninfo.c_str());
  bool ok = PQstatus(conn) == CONNECTION_OK;
  if (ok) {
    PGresult* r = PQexec(conn, sql.c_str());
    ok = PQresultStatus(r) == PGRES_COMMAND_OK || PQresultStatus(r) == PGRES_TUPLES_OK;
    if (!ok && error) *error = PQresultErrorMessage(r);
    PQclear(r);
  } else if (error) {
    *error = PQerrorMessage(conn);
  }
  PQfinish(conn);
  return ok;
}

}  // namespace

std::string PostgresTestSchema::ServerConninfo() {
  if (const char* c = std::getenv("FABRIC_TEST_POSTGRES"); c && *c) return c;
  if (const char* f = std::getenv("FABRIC_TEST_POSTGRES_FILE"); f && *f) {
    std::ifstream in(f);
    std::string line;
    if (std::getline(in, line)) return line;
  }
  return "";
}

PostgresTestSchema::PostgresTestSchema(std::string server, const std::string& test_name) : server_(std::move(server)) {
  schema_ = "t_" + std::to_string(::getpid()) + "_";
  for (char c : test_name) {
    schema_ += std::isalnum(static_cast<unsigned char>(c)) ? static_cast<char>(std::tolower(static_cast<unsigned char>(c))) : '_';
  }
  schema_ = schema_.substr(0, 60);  // PostgreSQL names are at most 63 bytes
  ok_ = ExecOn(server_, "SET client_min_messages = warning; DROP SCHEMA IF EXISTS " + schema_ + " CASCADE; CREATE SCHEMA " + schema_, &error_);
}

PostgresTestSchema::~PostgresTestSchema() {
  ExecOn(server_, "SET client_min_messages = warning; DROP SCHEMA IF EXISTS " + schema_ + " CASCADE", nullptr);
}

std::string PostgresTestSchema::conninfo() const {
  return server_ + " application_name=" + schema_ + " options='-c search_path=" + schema_ + "'";
}

bool PostgresTestSchema::Exec(const std::string& sql, std::string* error) const { return ExecOn(conninfo(), sql, error); }

}  // namespace fabric::testing
