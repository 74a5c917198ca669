#include "sqlite_migrations.h"

#include <array>
#include <string>

namespace fabric::catalog::sqlite {
namespace {

// Append only: a released migration is never edited.
constexpr std::array<const char*, 2> kMigrations = {
    // 1: fabrics with immutable versions, KES readings for range filters, tokens, sessions
    R"sql(
CREATE TABLE fabrics (
  id TEXT PRIMARY KEY,
  created_at TEXT NOT NULL,
  latest_version INTEGER NOT NULL CHECK (latest_version >= 1)
);
CREATE TABLE fabric_versions (
  fabric_id TEXT NOT NULL REFERENCES fabrics(id),
  version INTEGER NOT NULL CHECK (version >= 1),
  created_at TEXT NOT NULL,
  uploaded_by TEXT NOT NULL,
  name TEXT NOT NULL,
  composition TEXT NOT NULL,
  weave TEXT NOT NULL,
  measurement TEXT NOT NULL,
  spec_json TEXT NOT NULL,
  PRIMARY KEY (fabric_id, version)
);
CREATE TABLE kes_values (
  fabric_id TEXT NOT NULL,
  version INTEGER NOT NULL,
  quantity TEXT NOT NULL,
  direction TEXT NOT NULL CHECK (direction IN ('warp', 'weft', 'value')),
  value REAL NOT NULL,
  origin TEXT NOT NULL,
  PRIMARY KEY (fabric_id, version, quantity, direction),
  FOREIGN KEY (fabric_id, version) REFERENCES fabric_versions(fabric_id, version)
);
CREATE INDEX kes_values_by_quantity ON kes_values(quantity, direction, value);
CREATE TRIGGER fabric_versions_no_update BEFORE UPDATE ON fabric_versions
  BEGIN SELECT RAISE(ABORT, 'fabric versions are immutable'); END;
CREATE TRIGGER fabric_versions_no_delete BEFORE DELETE ON fabric_versions
  BEGIN SELECT RAISE(ABORT, 'fabric versions are never deleted'); END;
CREATE TRIGGER kes_values_no_update BEFORE UPDATE ON kes_values
  BEGIN SELECT RAISE(ABORT, 'KES readings are immutable'); END;
CREATE TRIGGER kes_values_no_delete BEFORE DELETE ON kes_values
  BEGIN SELECT RAISE(ABORT, 'KES readings are never deleted'); END;
CREATE TABLE tokens (
  id INTEGER PRIMARY KEY,
  sha256 TEXT NOT NULL UNIQUE,
  role TEXT NOT NULL CHECK (role IN ('viewer', 'designer', 'reviewer', 'admin')),
  label TEXT NOT NULL,
  created_at TEXT NOT NULL
);
CREATE TABLE sessions (
  id TEXT PRIMARY KEY,
  fabric_id TEXT NOT NULL,
  fabric_version INTEGER NOT NULL,
  kind TEXT NOT NULL CHECK (kind IN ('haptic', 'headless')),
  probe TEXT NOT NULL,
  state TEXT NOT NULL,
  created_at TEXT NOT NULL,
  updated_at TEXT NOT NULL,
  created_by INTEGER NOT NULL REFERENCES tokens(id),
  error TEXT NOT NULL DEFAULT '',
  FOREIGN KEY (fabric_id, fabric_version) REFERENCES fabric_versions(fabric_id, version)
);
CREATE INDEX sessions_by_fabric ON sessions(fabric_id);
CREATE TABLE session_results (
  session_id TEXT PRIMARY KEY REFERENCES sessions(id),
  idempotency_key TEXT NOT NULL,
  body_sha256 TEXT NOT NULL,
  result_json TEXT NOT NULL,
  created_at TEXT NOT NULL,
  uploaded_by INTEGER NOT NULL REFERENCES tokens(id)
);
CREATE TRIGGER session_results_no_update BEFORE UPDATE ON session_results
  BEGIN SELECT RAISE(ABORT, 'session results are uploaded once'); END;
CREATE TRIGGER session_results_no_delete BEFORE DELETE ON session_results
  BEGIN SELECT RAISE(ABORT, 'session results are never deleted'); END;
)sql",
    // 2: a catalogue generation, bumped by every new fabric version in the same transaction,
    // so any process can tell cheaply whether its cached fabric responses are still current
    R"sql(
CREATE TABLE catalog_generation (
  id INTEGER PRIMARY KEY CHECK (id = 1),
  value INTEGER NOT NULL
);
INSERT INTO catalog_generation (id, value) VALUES (1, 0);
CREATE TRIGGER fabric_versions_bump_generation AFTER INSERT ON fabric_versions
  BEGIN UPDATE catalog_generation SET value = value + 1 WHERE id = 1; END;
)sql",
};

int UserVersion(Connection& conn) {
  Query q(conn, "PRAGMA user_version");
  return q.Step() ? static_cast<int>(q.Int(0)) : 0;
}

}  // namespace

int LatestSchemaVersion() { return static_cast<int>(kMigrations.size()); }

void Migrate(Connection& conn) {
  const int current = UserVersion(conn);
  if (current > LatestSchemaVersion()) {
    throw SqliteError("database schema version " + std::to_string(current) +
                          " is newer than this build (" + std::to_string(LatestSchemaVersion()) + ")",
                      SQLITE_MISMATCH);
  }
  for (int v = current; v < LatestSchemaVersion(); ++v) {
    WriteTransaction txn(conn);
    conn.Exec(kMigrations[static_cast<size_t>(v)]);
    // user_version cannot be bound; the number is ours, not input
    conn.Exec(("PRAGMA user_version = " + std::to_string(v + 1)).c_str());
    txn.Commit();
  }
}

}  // namespace fabric::catalog::sqlite
