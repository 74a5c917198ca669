// A storage backend under the store contract tests (store_contract_test.cc): each test binary
// (SQLite, PostgreSQL) defines MakeTestBackend, and the same tests run against each.
#pragma once

#include <memory>
#include <string>

#include "fabric/catalog/store.h"
#include "fabric/common/result.h"

namespace fabric::catalog::testing {

class TestBackend {
 public:
  virtual ~TestBackend() = default;
  // Opens a Store on this test's database (empty at the first open, kept across reopens).
  virtual Result<std::unique_ptr<Store>> Open() = 0;
  // Runs SQL on the database directly, as an attacker or a careless admin would: true if it
  // succeeded, else false with the database's message in `error`.
  virtual bool RawExec(const std::string& sql, std::string* error = nullptr) = 0;
};

// A fresh database for the test `name`; nullptr, with the reason in `skip`, where this backend
// cannot run here.
std::unique_ptr<TestBackend> MakeTestBackend(const std::string& name, std::string* skip);

}  // namespace fabric::catalog::testing
