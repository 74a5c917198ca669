// Fabrics and their versions in the PostgreSQL Store.
#include "pg_store_impl.h"

#include <algorithm>

#include "fabric/catalog/fabric_json.h"
#include "ids.h"
#include "pg_guard.h"
#include "pg_migrations.h"
#include "store_sql.h"

namespace fabric::catalog {

int PostgresSchemaVersion() { return pg::LatestSchemaVersion(); }

bool IsPostgresConninfo(const std::string& db) {
  if (db.rfind("postgresql://", 0) == 0 || db.rfind("postgres://", 0) == 0) return true;
  // key=value pairs: a SQLite path may hold '=' too, but not these keys at its start
  for (const char* key : {"host=", "hostaddr=", "dbname=", "service="}) {
    if (db.rfind(key, 0) == 0 || db.find(std::string(" ") + key) != std::string::npos) return true;
  }
  return false;
}

Result<std::unique_ptr<Store>> OpenPostgresStore(const std::string& conninfo, const PostgresOptions& options) {
  try {
    return std::unique_ptr<Store>(new pg::PostgresStore(conninfo, options));
  } catch (const std::exception& e) {
    return Error{e.what()};
  }
}

namespace pg {
namespace {

using store_sql::ContainsPattern;
using store_sql::kVersionColumns;
using store_sql::ReadVersion;

void InsertVersion(Connection& conn, const FabricVersion& v) {
  conn.Exec(
      "INSERT INTO fabric_versions (fabric_id, version, created_at, uploaded_by, name, composition, weave, "
      "measurement, spec_json) VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9)",
      Params()
          .Add(v.fabric_id)
          .Add(v.version)
          .Add(v.created_at)
          .Add(v.uploaded_by)
          .Add(v.spec.name)
          .Add(v.spec.composition)
          .Add(v.spec.weave)
          .Add(ToString(v.spec.measurement))
          .Add(FabricSpecToJson(v.spec).dump()));
  store_sql::ForEachKesReading(v.spec, [&](const char* key, const char* direction, double value, const char* origin) {
    conn.Exec(
        "INSERT INTO kes_values (fabric_id, version, quantity, direction, value, origin) "
        "VALUES ($1, $2, $3, $4, $5, $6)",
        Params().Add(v.fabric_id).Add(v.version).Add(key).Add(direction).Add(value).Add(origin));
  });
}

}  // namespace

PostgresStore::PostgresStore(const std::string& conninfo, const PostgresOptions& options) {
  for (int i = 0; i < std::max(1, options.connections); ++i) pool_.push_back(Connection::Open(conninfo));
  Migrate(*pool_.front());
}

PostgresStore::Lease::Lease(PostgresStore& store) : store_(store) {
  {
    std::unique_lock<std::mutex> lock(store_.pool_mutex_);
    store_.pool_cv_.wait(lock, [&] { return !store_.pool_.empty(); });
    conn_ = std::move(store_.pool_.back());
    store_.pool_.pop_back();
  }
  try {
    conn_->EnsureConnected();
  } catch (...) {
    // the connection goes back to the pool, to be reconnected by the next call
    std::lock_guard<std::mutex> lock(store_.pool_mutex_);
    store_.pool_.push_back(std::move(conn_));
    store_.pool_cv_.notify_one();
    throw;
  }
}

PostgresStore::Lease::~Lease() {
  if (!conn_) return;
  {
    std::lock_guard<std::mutex> lock(store_.pool_mutex_);
    store_.pool_.push_back(std::move(conn_));
  }
  store_.pool_cv_.notify_one();
}

Outcome<FabricVersion> PostgresStore::CreateFabric(const FabricSpec& spec, const std::string& uploaded_by,
                                                   const std::string& id_hint, bool exact_id) {
  return Guard<FabricVersion>([&] {
    Lease conn(*this);
    Transaction txn(*conn);
    FabricVersion v;
    v.fabric_id = exact_id ? id_hint : Slugify(id_hint) + "-" + RandomHex(4);
    v.version = 1;
    v.created_at = NowUtc();
    v.uploaded_by = uploaded_by;
    v.spec = spec;
    // the key decides between two processes creating the same id at once
    const Rows inserted = (*conn).Exec(
        "INSERT INTO fabrics (id, created_at, latest_version) VALUES ($1, $2, 1) ON CONFLICT (id) DO NOTHING",
        Params().Add(v.fabric_id).Add(v.created_at));
    if (inserted.Affected() == 0) {
      return Outcome<FabricVersion>::Fail(StoreCode::kConflict, "fabric " + v.fabric_id + " exists");
    }
    InsertVersion(*conn, v);
    txn.Commit();
    return Outcome<FabricVersion>::Ok(std::move(v));
  });
}

Outcome<FabricVersion> PostgresStore::AddVersion(const std::string& fabric_id, const FabricSpec& spec,
                                                 const std::string& uploaded_by,
                                                 std::optional<int> expected_latest) {
  return Guard<FabricVersion>([&] {
    Lease conn(*this);
    Transaction txn(*conn);
    // the row lock makes a second writer of this fabric wait and then read the new latest
    const Rows latest_row =
        (*conn).Exec("SELECT latest_version FROM fabrics WHERE id = $1 FOR UPDATE", Params().Add(fabric_id));
    if (latest_row.empty()) return Outcome<FabricVersion>::Fail(StoreCode::kNotFound, "no fabric " + fabric_id);
    const int latest = static_cast<int>(latest_row.Int(0, 0));
    if (expected_latest && *expected_latest != latest) {
      return Outcome<FabricVersion>::Fail(StoreCode::kConflict, "fabric " + fabric_id + " is at version " +
                                                                    std::to_string(latest) + ", not " +
                                                                    std::to_string(*expected_latest));
    }
    FabricVersion v{fabric_id, latest + 1, NowUtc(), uploaded_by, spec};
    InsertVersion(*conn, v);
    (*conn).Exec("UPDATE fabrics SET latest_version = $2 WHERE id = $1", Params().Add(fabric_id).Add(v.version));
    txn.Commit();
    return Outcome<FabricVersion>::Ok(std::move(v));
  });
}

Outcome<FabricVersion> PostgresStore::GetFabric(const std::string& fabric_id, std::optional<int> version) {
  return GuardRead<FabricVersion>([&] {
    Lease conn(*this);
    Params p;
    p.Add(fabric_id);
    if (version) {
      p.Add(*version);
    } else {
      p.AddNull();
    }
    const Rows rows = (*conn).Exec(std::string("SELECT ") + kVersionColumns +
                                       " FROM fabric_versions v JOIN fabrics f ON f.id = v.fabric_id "
                                       "WHERE v.fabric_id = $1 AND v.version = COALESCE($2::integer, f.latest_version)",
                                   p);
    if (rows.empty()) {
      return Outcome<FabricVersion>::Fail(
          StoreCode::kNotFound, "no fabric " + fabric_id + (version ? " version " + std::to_string(*version) : ""));
    }
    return Outcome<FabricVersion>::Ok(ReadVersion(rows.at(0)));
  });
}

Outcome<std::vector<FabricVersion>> PostgresStore::ListVersions(const std::string& fabric_id) {
  return GuardRead<std::vector<FabricVersion>>([&] {
    Lease conn(*this);
    const Rows rows = (*conn).Exec(
        std::string("SELECT ") + kVersionColumns + " FROM fabric_versions v WHERE v.fabric_id = $1 ORDER BY v.version",
        Params().Add(fabric_id));
    std::vector<FabricVersion> out;
    for (int i = 0; i < rows.size(); ++i) out.push_back(ReadVersion(rows.at(i)));
    if (out.empty()) return Outcome<std::vector<FabricVersion>>::Fail(StoreCode::kNotFound, "no fabric " + fabric_id);
    return Outcome<std::vector<FabricVersion>>::Ok(std::move(out));
  });
}

Outcome<FabricPage> PostgresStore::ListFabrics(const FabricQuery& query) {
  return GuardRead<FabricPage>([&] {
    // the SQL is assembled from fixed fragments only; every user value is a parameter
    std::string where = " WHERE 1 = 1";
    Params p;
    auto next = [&] { return "$" + std::to_string(p.size() + 1); };
    if (!query.composition.empty()) {
      where += " AND v.composition ILIKE " + next() + " ESCAPE '\\'";
      p.Add(ContainsPattern(query.composition));
    }
    if (!query.weave.empty()) {
      where += " AND v.weave ILIKE " + next() + " ESCAPE '\\'";
      p.Add(ContainsPattern(query.weave));
    }
    if (query.measurement) {
      where += " AND v.measurement = " + next();
      p.Add(ToString(*query.measurement));
    }
    for (const KesRange& r : query.ranges) {
      where += " AND EXISTS (SELECT 1 FROM kes_values k WHERE k.fabric_id = v.fabric_id AND k.version = v.version"
               " AND k.quantity = " + next();
      p.Add(Info(r.quantity).key);
      where += " AND k.direction = " + next();
      p.Add(ToString(r.direction));
      if (r.min) {
        where += " AND k.value >= " + next() + "::double precision";
        p.Add(*r.min);
      }
      if (r.max) {
        where += " AND k.value <= " + next() + "::double precision";
        p.Add(*r.max);
      }
      where += ")";
    }
    const std::string from =
        " FROM fabrics f JOIN fabric_versions v ON v.fabric_id = f.id AND v.version = f.latest_version";
    // byte order ("C"), as SQLite's: the same page whatever the database's locale
    const char* order = query.sort == FabricSort::kName      ? "lower(v.name) COLLATE \"C\""
                        : query.sort == FabricSort::kCreated ? "f.created_at COLLATE \"C\""
                                                             : "f.id COLLATE \"C\"";
    const std::string dir = query.descending ? " DESC" : " ASC";
    const std::string count_sql = "SELECT count(*)" + from + where;
    Params page_params = p;
    const std::string limit = next(), offset = "$" + std::to_string(p.size() + 2);
    page_params.Add(query.limit).Add(query.offset);
    const std::string page_sql = std::string("SELECT ") + kVersionColumns + from + where + " ORDER BY " + order + dir +
                                 ", f.id COLLATE \"C\"" + dir + " LIMIT " + limit + " OFFSET " + offset;
    const bool fixed = p.size() == 0;  // the unfiltered SQL is worth a prepared statement
    Lease conn(*this);
    // the count and the page from one snapshot
    Transaction snapshot(*conn);
    (*conn).ExecScript("SET TRANSACTION ISOLATION LEVEL REPEATABLE READ READ ONLY");
    FabricPage page;
    page.total = static_cast<int>((*conn).Exec(count_sql, p, fixed).Int(0, 0));
    const Rows rows = (*conn).Exec(page_sql, page_params, fixed);
    for (int i = 0; i < rows.size(); ++i) page.items.push_back(ReadVersion(rows.at(i)));
    snapshot.Commit();
    return Outcome<FabricPage>::Ok(std::move(page));
  });
}

Outcome<int> PostgresStore::CountFabrics() {
  return GuardRead<int>([&] {
    Lease conn(*this);
    return Outcome<int>::Ok(static_cast<int>((*conn).Exec("SELECT count(*) FROM fabrics").Int(0, 0)));
  });
}

Outcome<std::int64_t> PostgresStore::CatalogGeneration() {
  return GuardRead<std::int64_t>([&] {
    Lease conn(*this);
    const Rows rows = (*conn).Exec("SELECT value FROM catalog_generation WHERE id = 1");
    if (rows.empty()) throw PgError("catalog_generation is empty", "XX001");
    return Outcome<std::int64_t>::Ok(rows.Int(0, 0));
  });
}

Outcome<bool> PostgresStore::Ping() {
  return GuardRead<bool>([&] {
    Lease conn(*this);
    return Outcome<bool>::Ok((*conn).Exec("SELECT 1").Int(0, 0) == 1);
  });
}

}  // namespace pg
}  // namespace fabric::catalog
