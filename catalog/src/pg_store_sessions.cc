// Sessions, session results and token hashes of the PostgreSQL Store.
#include "ids.h"
#include "pg_guard.h"
#include "pg_store_impl.h"
#include "store_sql.h"

namespace fabric::catalog::pg {
namespace {

using store_sql::kResultColumns;
using store_sql::kSessionColumns;
using store_sql::ReadResult;
using store_sql::ReadSession;

// `lock`: FOR UPDATE, so that a change that reads the session first holds it until it commits
std::optional<SessionRecord> FindSession(Connection& conn, const std::string& id, bool lock) {
  const Rows rows = conn.Exec(std::string("SELECT ") + kSessionColumns + " FROM sessions WHERE id = $1" +
                                  (lock ? " FOR UPDATE" : ""),
                              Params().Add(id));
  if (rows.empty()) return std::nullopt;
  return ReadSession(rows.at(0));
}

}  // namespace

Outcome<SessionRecord> PostgresStore::CreateSession(const SessionRecord& session) {
  return Guard<SessionRecord>([&] {
    Lease conn(*this);
    SessionRecord s = session;
    if (s.id.empty()) s.id = "s-" + RandomHex(8);
    s.created_at = s.updated_at = NowUtc();
    (*conn).Exec("INSERT INTO sessions (" + std::string(kSessionColumns) +
                     ") VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10)",
                 Params()
                     .Add(s.id)
                     .Add(s.fabric_id)
                     .Add(s.fabric_version)
                     .Add(ToString(s.kind))
                     .Add(s.probe)
                     .Add(ToString(s.state))
                     .Add(s.created_at)
                     .Add(s.updated_at)
                     .Add(s.created_by)
                     .Add(s.error));
    return Outcome<SessionRecord>::Ok(std::move(s));
  });
}

Outcome<SessionRecord> PostgresStore::GetSession(const std::string& id) {
  return GuardRead<SessionRecord>([&] {
    Lease conn(*this);
    auto s = FindSession(*conn, id, false);
    if (!s) return Outcome<SessionRecord>::Fail(StoreCode::kNotFound, "no session " + id);
    return Outcome<SessionRecord>::Ok(std::move(*s));
  });
}

Outcome<SessionRecord> PostgresStore::SetSessionState(const std::string& id, const std::vector<SessionState>& from,
                                                      SessionState state, const std::string& error) {
  return Guard<SessionRecord>([&] {
    Lease conn(*this);
    Transaction txn(*conn);
    auto s = FindSession(*conn, id, true);
    if (!s) return Outcome<SessionRecord>::Fail(StoreCode::kNotFound, "no session " + id);
    bool allowed = false;
    for (auto f : from) allowed = allowed || f == s->state;
    if (!allowed) return Outcome<SessionRecord>::Fail(StoreCode::kConflict, "session " + id + " is " + ToString(s->state));
    s->state = state;
    s->error = error;
    s->updated_at = NowUtc();
    (*conn).Exec("UPDATE sessions SET state = $2, error = $3, updated_at = $4 WHERE id = $1",
                 Params().Add(id).Add(ToString(state)).Add(error).Add(s->updated_at));
    txn.Commit();
    return Outcome<SessionRecord>::Ok(std::move(*s));
  });
}

Outcome<int> PostgresStore::FailInterruptedSessions(const std::string& reason) {
  return Guard<int>([&] {
    Lease conn(*this);
    const Rows changed = (*conn).Exec(
        "UPDATE sessions SET state = 'failed', error = $1, updated_at = $2 "
        "WHERE kind = 'headless' AND state IN ('queued', 'running')",
        Params().Add(reason).Add(NowUtc()));
    return Outcome<int>::Ok(static_cast<int>(changed.Affected()));
  });
}

Outcome<PutResultKind> PostgresStore::PutResult(const ResultRecord& result) {
  return Guard<PutResultKind>([&] {
    Lease conn(*this);
    Transaction txn(*conn);
    // the session's row lock orders two uploads of the same result
    auto s = FindSession(*conn, result.session_id, true);
    if (!s) return Outcome<PutResultKind>::Fail(StoreCode::kNotFound, "no session " + result.session_id);
    const Rows existing = (*conn).Exec("SELECT idempotency_key, body_sha256 FROM session_results WHERE session_id = $1",
                                       Params().Add(result.session_id));
    if (!existing.empty()) {
      if (existing.Text(0, 0) == result.idempotency_key && existing.Text(0, 1) == result.body_sha256) {
        return Outcome<PutResultKind>::Ok(PutResultKind::kReplay);
      }
      return Outcome<PutResultKind>::Fail(StoreCode::kConflict, "session " + result.session_id + " already has a result");
    }
    // a haptic session takes its client's upload; a headless one only the worker's
    const bool open = s->state == SessionState::kOpen || s->state == SessionState::kRunning;
    if (!open) {
      return Outcome<PutResultKind>::Fail(StoreCode::kConflict, "session " + result.session_id + " is " +
                                                                    ToString(s->state));
    }
    const std::string now = NowUtc();
    (*conn).Exec(
        "INSERT INTO session_results (session_id, idempotency_key, body_sha256, result_json, created_at, uploaded_by) "
        "VALUES ($1, $2, $3, $4, $5, $6)",
        Params()
            .Add(result.session_id)
            .Add(result.idempotency_key)
            .Add(result.body_sha256)
            .Add(result.result.dump())
            .Add(now)
            .Add(result.uploaded_by));
    (*conn).Exec("UPDATE sessions SET state = 'done', error = '', updated_at = $2 WHERE id = $1",
                 Params().Add(result.session_id).Add(now));
    txn.Commit();
    return Outcome<PutResultKind>::Ok(PutResultKind::kCreated);
  });
}

Outcome<ResultRecord> PostgresStore::GetResult(const std::string& session_id) {
  return GuardRead<ResultRecord>([&] {
    Lease conn(*this);
    const Rows rows = (*conn).Exec(
        std::string("SELECT ") + kResultColumns + " FROM session_results r WHERE r.session_id = $1",
        Params().Add(session_id));
    if (rows.empty()) return Outcome<ResultRecord>::Fail(StoreCode::kNotFound, "no result for session " + session_id);
    return Outcome<ResultRecord>::Ok(ReadResult(rows.at(0)));
  });
}

Outcome<std::vector<ResultRecord>> PostgresStore::ListResultsForFabric(const std::string& fabric_id) {
  return GuardRead<std::vector<ResultRecord>>([&] {
    Lease conn(*this);
    const Rows rows = (*conn).Exec(std::string("SELECT ") + kResultColumns +
                                       " FROM session_results r JOIN sessions s ON s.id = r.session_id "
                                       "WHERE s.fabric_id = $1 ORDER BY r.created_at COLLATE \"C\", "
                                       "r.session_id COLLATE \"C\"",
                                   Params().Add(fabric_id));
    std::vector<ResultRecord> out;
    for (int i = 0; i < rows.size(); ++i) out.push_back(ReadResult(rows.at(i)));
    return Outcome<std::vector<ResultRecord>>::Ok(std::move(out));
  });
}

Outcome<TokenRecord> PostgresStore::CreateToken(const std::string& sha256_hex, const std::string& role,
                                                const std::string& label) {
  return Guard<TokenRecord>([&] {
    Lease conn(*this);
    TokenRecord t{0, role, label, NowUtc()};
    const Rows rows =
        (*conn).Exec("INSERT INTO tokens (sha256, role, label, created_at) VALUES ($1, $2, $3, $4) RETURNING id",
                     Params().Add(sha256_hex).Add(role).Add(label).Add(t.created_at));
    t.id = rows.Int(0, 0);
    return Outcome<TokenRecord>::Ok(std::move(t));
  });
}

Outcome<TokenRecord> PostgresStore::FindToken(const std::string& sha256_hex) {
  return GuardRead<TokenRecord>([&] {
    Lease conn(*this);
    const Rows rows =
        (*conn).Exec("SELECT id, role, label, created_at FROM tokens WHERE sha256 = $1", Params().Add(sha256_hex));
    if (rows.empty()) return Outcome<TokenRecord>::Fail(StoreCode::kNotFound, "unknown token");
    return Outcome<TokenRecord>::Ok(TokenRecord{rows.Int(0, 0), rows.Text(0, 1), rows.Text(0, 2), rows.Text(0, 3)});
  });
}

}  // namespace fabric::catalog::pg
