// The PostgreSQL catalogue's schema: numbered migrations, applied in order under an advisory
// lock (two servers starting at once migrate once), their number kept in fabric_schema.
#pragma once

#include "pg_db.h"

namespace fabric::catalog::pg {

int LatestSchemaVersion();
// Brings the schema (in the connection's search_path) to LatestSchemaVersion(); throws
// PgError if the database was made by a newer build.
void Migrate(Connection& conn);

}  // namespace fabric::catalog::pg
