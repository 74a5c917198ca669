// The PostgreSQL backend of catalog::Store, for a catalogue that several server processes
// share: a pool of connections, numbered schema migrations (fabric_schema), named prepared
// statements, one transaction per change with row locks where a change reads what it
// replaces, and the same immutability rules as the SQLite backend, as triggers.
#pragma once

#include <memory>
#include <string>

#include "fabric/catalog/store.h"
#include "fabric/common/result.h"

namespace fabric::catalog {

struct PostgresOptions {
  int connections = 4;  // the pool; a call waits for a free one
};

// Connects to `conninfo` (libpq's key=value pairs or a postgresql:// URI) and migrates the
// schema of its search_path.
Result<std::unique_ptr<Store>> OpenPostgresStore(const std::string& conninfo, const PostgresOptions& options = {});

// The schema version this build migrates to.
int PostgresSchemaVersion();

// Whether a --db argument names a PostgreSQL database rather than a SQLite file:
// a postgresql:// or postgres:// URI, or libpq key=value pairs with a host or dbname.
bool IsPostgresConninfo(const std::string& db);

}  // namespace fabric::catalog
