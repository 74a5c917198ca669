// A schema of its own on the test PostgreSQL server for one test, dropped at the end: the
// server named by FABRIC_TEST_POSTGRES (libpq key=value pairs) or by the file that
// FABRIC_TEST_POSTGRES_FILE names (ctest starts one with tests/support/postgres_test_server.sh).
#pragma once

#include <string>

namespace fabric::testing {

class PostgresTestSchema {
 public:
  // "" where no test server is configured
  static std::string ServerConninfo();

  PostgresTestSchema(std::string server, const std::string& test_name);
  ~PostgresTestSchema();
  PostgresTestSchema(const PostgresTestSchema&) = delete;
  PostgresTestSchema& operator=(const PostgresTestSchema&) = delete;

  bool ok() const { return ok_; }
  const std::string& error() const { return error_; }
  const std::string& schema() const { return schema_; }
  // libpq conninfo whose search_path is this schema; the schema is its application_name too,
  // so that a test can find its own connections in pg_stat_activity
  std::string conninfo() const;
  // one statement (or several) on a connection of its own: false with the server's message
  bool Exec(const std::string& sql, std::string* error = nullptr) const;

 private:
  std::string server_, schema_, error_;
  bool ok_ = false;
};

}  // namespace fabric::testing
