// The SQLite backend of catalog::Store: WAL journal (readers never wait for the writer),
// foreign keys on, synchronous=FULL (an acknowledged write survives a crash), numbered schema
// migrations in PRAGMA user_version, prepared statements only, one transaction per change.
#pragma once

#include <memory>
#include <string>

#include "fabric/catalog/store.h"
#include "fabric/common/result.h"

namespace fabric::catalog {

struct SqliteOptions {
  int reader_connections = 4;  // concurrent readers beside the one writer
  int busy_timeout_ms = 5000;  // another process holding the write lock
};

// Opens (creating if needed) and migrates the database at `path`.
Result<std::unique_ptr<Store>> OpenSqliteStore(const std::string& path, const SqliteOptions& options = {});

// The schema version this build migrates to.
int SqliteSchemaVersion();

}  // namespace fabric::catalog
