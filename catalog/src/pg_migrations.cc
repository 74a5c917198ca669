#include "pg_migrations.h"

#include <array>
#include <string>

namespace fabric::catalog::pg {
namespace {

// Append only: a released migration is never edited. The same tables, keys and checks as the
// SQLite schema (sqlite_migrations.cc), in PostgreSQL's types; the immutability rules are
// triggers here too, TRUNCATE included.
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
  value DOUBLE PRECISION NOT NULL,
  origin TEXT NOT NULL,
  PRIMARY KEY (fabric_id, version, quantity, direction),
  FOREIGN KEY (fabric_id, version) REFERENCES fabric_versions(fabric_id, version)
);
CREATE INDEX kes_values_by_quantity ON kes_values(quantity, direction, value);
CREATE FUNCTION fabric_refuse_change() RETURNS trigger LANGUAGE plpgsql AS $$
BEGIN
  RAISE EXCEPTION '%', TG_ARGV[0] USING ERRCODE = 'integrity_constraint_violation';
END $$;
CREATE TRIGGER fabric_versions_no_update BEFORE UPDATE ON fabric_versions
  FOR EACH ROW EXECUTE FUNCTION fabric_refuse_change('fabric versions are immutable');
CREATE TRIGGER fabric_versions_no_delete BEFORE DELETE ON fabric_versions
  FOR EACH ROW EXECUTE FUNCTION fabric_refuse_change('fabric versions are never deleted');
CREATE TRIGGER fabric_versions_no_truncate BEFORE TRUNCATE ON fabric_versions
  FOR EACH STATEMENT EXECUTE FUNCTION fabric_refuse_change('fabric versions are never deleted');
CREATE TRIGGER kes_values_no_update BEFORE UPDATE ON kes_values
  FOR EACH ROW EXECUTE FUNCTION fabric_refuse_change('KES readings are immutable');
CREATE TRIGGER kes_values_no_delete BEFORE DELETE ON kes_values
  FOR EACH ROW EXECUTE FUNCTION fabric_refuse_change('KES readings are never deleted');
CREATE TRIGGER kes_values_no_truncate BEFORE TRUNCATE ON kes_values
  FOR EACH STATEMENT EXECUTE FUNCTION fabric_refuse_change('KES readings are never deleted');
CREATE TABLE tokens (
  id BIGINT GENERATED ALWAYS AS IDENTITY PRIMARY KEY,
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
  created_by BIGINT NOT NULL REFERENCES tokens(id),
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
  uploaded_by BIGINT NOT NULL REFERENCES tokens(id)
);
CREATE TRIGGER session_results_no_update BEFORE UPDATE ON session_results
  FOR EACH ROW EXECUTE FUNCTION fabric_refuse_change('session results are uploaded once');
CREATE TRIGGER session_results_no_delete BEFORE DELETE ON session_results
  FOR EACH ROW EXECUTE FUNCTION fabric_refuse_change('session results are never deleted');
CREATE TRIGGER session_results_no_truncate BEFORE TRUNCATE ON session_results
  FOR EACH STATEMENT EXECUTE FUNCTION fabric_refuse_change('session results are never deleted');
)sql",
    // 2: a catalogue generation, bumped by every new fabric version in the same transaction,
    // so any process can tell cheaply whether its cached fabric responses are still current
    R"sql(
CREATE TABLE catalog_generation (
  id INTEGER PRIMARY KEY CHECK (id = 1),
  value BIGINT NOT NULL
);
INSERT INTO catalog_generation (id, value) VALUES (1, 0);
CREATE FUNCTION fabric_bump_generation() RETURNS trigger LANGUAGE plpgsql AS $$
BEGIN
  UPDATE catalog_generation SET value = value + 1 WHERE id = 1;
  RETURN NULL;
END $$;
CREATE TRIGGER fabric_versions_bump_generation AFTER INSERT ON fabric_versions
  FOR EACH ROW EXECUTE FUNCTION fabric_bump_generation();
)sql",
};

// any fixed number, the same in every build: the lock two starting servers queue on
constexpr const char* kMigrationLock = "SELECT pg_advisory_xact_lock(7412389021)";

}  // namespace

int LatestSchemaVersion() { return static_cast<int>(kMigrations.size()); }

void Migrate(Connection& conn) {
  Transaction txn(conn);
  conn.ExecScript(kMigrationLock);
  conn.ExecScript("CREATE TABLE IF NOT EXISTS fabric_schema (version INTEGER NOT NULL)");
  Rows r = conn.Exec("SELECT coalesce(max(version), 0) FROM fabric_schema", {}, false);
  const int current = static_cast<int>(r.Int(0, 0));
  if (current > LatestSchemaVersion()) {
    throw PgError("database schema version " + std::to_string(current) + " is newer than this build (" +
                      std::to_string(LatestSchemaVersion()) + ")",
                  "XX000");
  }
  for (int v = current; v < LatestSchemaVersion(); ++v) {
    conn.ExecScript(kMigrations[static_cast<size_t>(v)]);
    conn.Exec("INSERT INTO fabric_schema (version) VALUES ($1)", Params().Add(v + 1), false);
  }
  txn.Commit();
}

}  // namespace fabric::catalog::pg
