#include "sqlite_store_impl.h"

#include "fabric/catalog/fabric_json.h"
#include "ids.h"
#include "sqlite_guard.h"
#include "sqlite_migrations.h"
#include "store_sql.h"

namespace fabric::catalog {

int SqliteSchemaVersion() { return sqlite::LatestSchemaVersion(); }

Result<std::unique_ptr<Store>> OpenSqliteStore(const std::string& path, const SqliteOptions& options) {
  try {
    return std::unique_ptr<Store>(new sqlite::SqliteStore(path, options));
  } catch (const std::exception& e) {
    return Error{e.what()};
  }
}

namespace sqlite {
namespace {

using store_sql::ContainsPattern;
using store_sql::kVersionColumns;
using store_sql::ReadVersion;

}  // namespace

SqliteStore::SqliteStore(const std::string& path, const SqliteOptions& options) {
  writer_ = Connection::Open(path, options.busy_timeout_ms);
  Migrate(*writer_);
  for (int i = 0; i < std::max(1, options.reader_connections); ++i) {
    auto reader = Connection::Open(path, options.busy_timeout_ms);
    reader->Exec("PRAGMA query_only = ON");
    readers_.push_back(std::move(reader));
  }
}

SqliteStore::ReaderLease::ReaderLease(SqliteStore& store) : store_(store) {
  std::unique_lock<std::mutex> lock(store_.readers_mutex_);
  store_.readers_cv_.wait(lock, [&] { return !store_.readers_.empty(); });
  conn_ = std::move(store_.readers_.back());
  store_.readers_.pop_back();
}

SqliteStore::ReaderLease::~ReaderLease() {
  {
    std::lock_guard<std::mutex> lock(store_.readers_mutex_);
    store_.readers_.push_back(std::move(conn_));
  }
  store_.readers_cv_.notify_one();
}

void SqliteStore::InsertVersion(Connection& conn, const FabricVersion& v) {
  Query(conn,
        "INSERT INTO fabric_versions (fabric_id, version, created_at, uploaded_by, name, composition, "
        "weave, measurement, spec_json) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)")
      .Bind(1, v.fabric_id).Bind(2, v.version).Bind(3, v.created_at).Bind(4, v.uploaded_by)
      .Bind(5, v.spec.name).Bind(6, v.spec.composition).Bind(7, v.spec.weave)
      .Bind(8, std::string(ToString(v.spec.measurement)))
      .Bind(9, FabricSpecToJson(v.spec).dump())
      .Run();
  store_sql::ForEachKesReading(v.spec, [&](const char* key, const char* direction, double value, const char* origin) {
    Query(conn,
          "INSERT INTO kes_values (fabric_id, version, quantity, direction, value, origin) "
          "VALUES (?1, ?2, ?3, ?4, ?5, ?6)")
        .Bind(1, v.fabric_id).Bind(2, v.version).Bind(3, std::string(key))
        .Bind(4, std::string(direction)).Bind(5, value)
        .Bind(6, std::string(origin))
        .Run();
  });
}

Outcome<FabricVersion> SqliteStore::CreateFabric(const FabricSpec& spec, const std::string& uploaded_by,
                                                 const std::string& id_hint, bool exact_id) {
  return Guard<FabricVersion>([&] {
    std::lock_guard<std::mutex> lock(write_mutex_);
    WriteTransaction txn(*writer_);
    FabricVersion v;
    v.fabric_id = exact_id ? id_hint : Slugify(id_hint) + "-" + RandomHex(4);
    v.version = 1;
    v.created_at = NowUtc();
    v.uploaded_by = uploaded_by;
    v.spec = spec;
    {
      Query exists(*writer_, "SELECT 1 FROM fabrics WHERE id = ?1");
      exists.Bind(1, v.fabric_id);
      if (exists.Step()) {
        return Outcome<FabricVersion>::Fail(StoreCode::kConflict, "fabric " + v.fabric_id + " exists");
      }
    }
    Query(*writer_, "INSERT INTO fabrics (id, created_at, latest_version) VALUES (?1, ?2, 1)")
        .Bind(1, v.fabric_id).Bind(2, v.created_at).Run();
    InsertVersion(*writer_, v);
    txn.Commit();
    return Outcome<FabricVersion>::Ok(std::move(v));
  });
}

Outcome<FabricVersion> SqliteStore::AddVersion(const std::string& fabric_id, const FabricSpec& spec,
                                               const std::string& uploaded_by,
                                               std::optional<int> expected_latest) {
  return Guard<FabricVersion>([&] {
    std::lock_guard<std::mutex> lock(write_mutex_);
    WriteTransaction txn(*writer_);
    int latest = 0;
    {
      Query q(*writer_, "SELECT latest_version FROM fabrics WHERE id = ?1");
      q.Bind(1, fabric_id);
      if (!q.Step()) return Outcome<FabricVersion>::Fail(StoreCode::kNotFound, "no fabric " + fabric_id);
      latest = static_cast<int>(q.Int(0));
    }
    if (expected_latest && *expected_latest != latest) {
      return Outcome<FabricVersion>::Fail(
          StoreCode::kConflict, "fabric " + fabric_id + " is at version " + std::to_string(latest) +
                                    ", not " + std::to_string(*expected_latest));
    }
    FabricVersion v{fabric_id, latest + 1, NowUtc(), uploaded_by, spec};
    InsertVersion(*writer_, v);
    Query(*writer_, "UPDATE fabrics SET latest_version = ?2 WHERE id = ?1")
        .Bind(1, fabric_id).Bind(2, v.version).Run();
    txn.Commit();
    return Outcome<FabricVersion>::Ok(std::move(v));
  });
}

Outcome<FabricVersion> SqliteStore::GetFabric(const std::string& fabric_id, std::optional<int> version) {
  return Guard<FabricVersion>([&] {
    ReaderLease conn(*this);
    const std::string sql =
        std::string("SELECT ") + kVersionColumns +
        " FROM fabric_versions v JOIN fabrics f ON f.id = v.fabric_id WHERE v.fabric_id = ?1 AND "
        "v.version = COALESCE(?2, f.latest_version)";
    Query q(*conn, sql);
    q.Bind(1, fabric_id);
    if (version) q.Bind(2, *version);
    if (!q.Step()) {
      return Outcome<FabricVersion>::Fail(
          StoreCode::kNotFound, "no fabric " + fabric_id + (version ? " version " + std::to_string(*version) : ""));
    }
    return Outcome<FabricVersion>::Ok(ReadVersion(q));
  });
}

Outcome<std::vector<FabricVersion>> SqliteStore::ListVersions(const std::string& fabric_id) {
  return Guard<std::vector<FabricVersion>>([&] {
    ReaderLease conn(*this);
    Query q(*conn, std::string("SELECT ") + kVersionColumns +
                       " FROM fabric_versions v WHERE v.fabric_id = ?1 ORDER BY v.version");
    q.Bind(1, fabric_id);
    std::vector<FabricVersion> out;
    while (q.Step()) out.push_back(ReadVersion(q));
    if (out.empty()) return Outcome<std::vector<FabricVersion>>::Fail(StoreCode::kNotFound, "no fabric " + fabric_id);
    return Outcome<std::vector<FabricVersion>>::Ok(std::move(out));
  });
}

Outcome<FabricPage> SqliteStore::ListFabrics(const FabricQuery& query) {
  return Guard<FabricPage>([&] {
    // the SQL is assembled from fixed fragments only; every user value is a bound parameter
    std::string where = " WHERE 1 = 1";
    int next = 1;
    std::vector<std::pair<int, std::string>> texts;
    std::vector<std::pair<int, double>> reals;
    if (!query.composition.empty()) {
      where += " AND v.composition LIKE ?" + std::to_string(next) + " ESCAPE '\\'";
      texts.emplace_back(next++, ContainsPattern(query.composition));
    }
    if (!query.weave.empty()) {
      where += " AND v.weave LIKE ?" + std::to_string(next) + " ESCAPE '\\'";
      texts.emplace_back(next++, ContainsPattern(query.weave));
    }
    if (query.measurement) {
      where += " AND v.measurement = ?" + std::to_string(next);
      texts.emplace_back(next++, ToString(*query.measurement));
    }
    for (const KesRange& r : query.ranges) {
      where += " AND EXISTS (SELECT 1 FROM kes_values k WHERE k.fabric_id = v.fabric_id AND "
               "k.version = v.version AND k.quantity = ?" + std::to_string(next);
      texts.emplace_back(next++, Info(r.quantity).key);
      where += " AND k.direction = ?" + std::to_string(next);
      texts.emplace_back(next++, ToString(r.direction));
      if (r.min) {
        where += " AND k.value >= ?" + std::to_string(next);
        reals.emplace_back(next++, *r.min);
      }
      if (r.max) {
        where += " AND k.value <= ?" + std::to_string(next);
        reals.emplace_back(next++, *r.max);
      }
      where += ")";
    }
    const std::string from =
        " FROM fabrics f JOIN fabric_versions v ON v.fabric_id = f.id AND v.version = f.latest_version";
    const char* order = query.sort == FabricSort::kName      ? "v.name COLLATE NOCASE"
                        : query.sort == FabricSort::kCreated ? "f.created_at"
                                                             : "f.id";
    const std::string dir = query.descending ? " DESC" : " ASC";
    const std::string page_sql = std::string("SELECT ") + kVersionColumns + from + where + " ORDER BY " +
                                 order + dir + ", f.id" + dir + " LIMIT ?" + std::to_string(next) +
                                 " OFFSET ?" + std::to_string(next + 1);
    const std::string count_sql = "SELECT count(*)" + from + where;
    auto bind = [&](Query& q) {
      for (auto& [i, t] : texts) q.Bind(i, t);
      for (auto& [i, r] : reals) q.Bind(i, r);
    };
    ReaderLease conn(*this);
    ReadTransaction snapshot(*conn);
    FabricPage page;
    {
      Query q(*conn, count_sql, texts.empty() && reals.empty());
      bind(q);
      if (q.Step()) page.total = static_cast<int>(q.Int(0));
    }
    Query q(*conn, page_sql, texts.empty() && reals.empty());
    bind(q);
    q.Bind(next, query.limit).Bind(next + 1, query.offset);
    while (q.Step()) page.items.push_back(ReadVersion(q));
    return Outcome<FabricPage>::Ok(std::move(page));
  });
}

Outcome<int> SqliteStore::CountFabrics() {
  return Guard<int>([&] {
    ReaderLease conn(*this);
    Query q(*conn, "SELECT count(*) FROM fabrics");
    q.Step();
    return Outcome<int>::Ok(static_cast<int>(q.Int(0)));
  });
}

Outcome<std::int64_t> SqliteStore::CatalogGeneration() {
  return Guard<std::int64_t>([&] {
    ReaderLease conn(*this);
    Query q(*conn, "SELECT value FROM catalog_generation WHERE id = 1");
    if (!q.Step()) throw SqliteError("catalog_generation is empty", SQLITE_CORRUPT);
    return Outcome<std::int64_t>::Ok(q.Int(0));
  });
}

Outcome<bool> SqliteStore::Ping() {
  return Guard<bool>([&] {
    ReaderLease conn(*this);
    Query q(*conn, "SELECT 1");
    return Outcome<bool>::Ok(q.Step());
  });
}

}  // namespace sqlite
}  // namespace fabric::catalog
