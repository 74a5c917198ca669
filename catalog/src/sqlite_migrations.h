// Numbered schema migrations. The database's PRAGMA user_version is the number of
// migrations applied; each runs in its own transaction, so a crash leaves a whole version.
#pragma once

#include "sqlite_db.h"

namespace fabric::catalog::sqlite {

int LatestSchemaVersion();
// Applies the missing migrations; fails on a database newer than this build.
void Migrate(Connection& conn);

}  // namespace fabric::catalog::sqlite
