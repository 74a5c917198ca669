// Sessions, session results and token hashes of the SQLite Store.
#include "ids.h"
#include "sqlite_guard.h"
#include "sqlite_store_impl.h"
#include "store_sql.h"

namespace fabric::catalog {

const char* ToString(SessionKind kind) { return kind == SessionKind::kHaptic ? "haptic" : "headless"; }

const char* ToString(SessionState state) {
  switch (state) {
    case SessionState::kOpen: return "open";
    case SessionState::kQueued: return "queued";
    case SessionState::kRunning: return "running";
    case SessionState::kDone: return "done";
    case SessionState::kFailed: return "failed";
    case SessionState::kCancelled: return "cancelled";
  }
  return "?";
}

namespace sqlite {
namespace {

using store_sql::kResultColumns;
using store_sql::kSessionColumns;
using store_sql::ReadResult;
using store_sql::ReadSession;

std::optional<SessionRecord> FindSession(Connection& conn, const std::string& id) {
  Query q(conn, std::string("SELECT ") + kSessionColumns + " FROM sessions WHERE id = ?1");
  q.Bind(1, id);
  if (!q.Step()) return std::nullopt;
  return ReadSession(q);
}

}  // namespace

Outcome<SessionRecord> SqliteStore::CreateSession(const SessionRecord& session) {
  return Guard<SessionRecord>([&] {
    std::lock_guard<std::mutex> lock(write_mutex_);
    WriteTransaction txn(*writer_);
    SessionRecord s = session;
    if (s.id.empty()) s.id = "s-" + RandomHex(8);
    s.created_at = s.updated_at = NowUtc();
    Query(*writer_, "INSERT INTO sessions (" + std::string(kSessionColumns) +
                        ") VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)")
        .Bind(1, s.id).Bind(2, s.fabric_id).Bind(3, s.fabric_version)
        .Bind(4, std::string(ToString(s.kind))).Bind(5, s.probe)
        .Bind(6, std::string(ToString(s.state))).Bind(7, s.created_at).Bind(8, s.updated_at)
        .Bind(9, s.created_by).Bind(10, s.error)
        .Run();
    txn.Commit();
    return Outcome<SessionRecord>::Ok(std::move(s));
  });
}

Outcome<SessionRecord> SqliteStore::GetSession(const std::string& id) {
  return Guard<SessionRecord>([&] {
    ReaderLease conn(*this);
    auto s = FindSession(*conn, id);
    if (!s) return Outcome<SessionRecord>::Fail(StoreCode::kNotFound, "no session " + id);
    return Outcome<SessionRecord>::Ok(std::move(*s));
  });
}

Outcome<SessionRecord> SqliteStore::SetSessionState(const std::string& id,
                                                    const std::vector<SessionState>& from,
                                                    SessionState state, const std::string& error) {
  return Guard<SessionRecord>([&] {
    std::lock_guard<std::mutex> lock(write_mutex_);
    WriteTransaction txn(*writer_);
    auto s = FindSession(*writer_, id);
    if (!s) return Outcome<SessionRecord>::Fail(StoreCode::kNotFound, "no session " + id);
    bool allowed = false;
    for (auto f : from) allowed = allowed || f == s->state;
    if (!allowed) {
      return Outcome<SessionRecord>::Fail(StoreCode::kConflict, "session " + id + " is " +
                                                                    ToString(s->state));
    }
    s->state = state;
    s->error = error;
    s->updated_at = NowUtc();
    Query(*writer_, "UPDATE sessions SET state = ?2, error = ?3, updated_at = ?4 WHERE id = ?1")
        .Bind(1, id).Bind(2, std::string(ToString(state))).Bind(3, error).Bind(4, s->updated_at)
        .Run();
    txn.Commit();
    return Outcome<SessionRecord>::Ok(std::move(*s));
  });
}

Outcome<int> SqliteStore::FailInterruptedSessions(const std::string& reason) {
  return Guard<int>([&] {
    std::lock_guard<std::mutex> lock(write_mutex_);
    WriteTransaction txn(*writer_);
    Query(*writer_,
          "UPDATE sessions SET state = 'failed', error = ?1, updated_at = ?2 "
          "WHERE kind = 'headless' AND state IN ('queued', 'running')")
        .Bind(1, reason).Bind(2, NowUtc()).Run();
    const int changed = static_cast<int>(writer_->Changes());
    txn.Commit();
    return Outcome<int>::Ok(changed);
  });
}

Outcome<PutResultKind> SqliteStore::PutResult(const ResultRecord& result) {
  return Guard<PutResultKind>([&] {
    std::lock_guard<std::mutex> lock(write_mutex_);
    WriteTransaction txn(*writer_);
    auto s = FindSession(*writer_, result.session_id);
    if (!s) return Outcome<PutResultKind>::Fail(StoreCode::kNotFound, "no session " + result.session_id);
    {
      Query q(*writer_, "SELECT idempotency_key, body_sha256 FROM session_results WHERE session_id = ?1");
      q.Bind(1, result.session_id);
      if (q.Step()) {
        if (q.Text(0) == result.idempotency_key && q.Text(1) == result.body_sha256) {
          return Outcome<PutResultKind>::Ok(PutResultKind::kReplay);
        }
        return Outcome<PutResultKind>::Fail(StoreCode::kConflict, "session " + result.session_id +
                                                                      " already has a result");
      }
    }
    // a haptic session takes its client's upload; a headless one only the worker's
    const bool open = s->state == SessionState::kOpen || s->state == SessionState::kRunning;
    if (!open) {
      return Outcome<PutResultKind>::Fail(StoreCode::kConflict, "session " + result.session_id + " is " +
                                                                    ToString(s->state));
    }
    const std::string now = NowUtc();
    Query(*writer_,
          "INSERT INTO session_results (session_id, idempotency_key, body_sha256, result_json, "
          "created_at, uploaded_by) VALUES (?1, ?2, ?3, ?4, ?5, ?6)")
        .Bind(1, result.session_id).Bind(2, result.idempotency_key).Bind(3, result.body_sha256)
        .Bind(4, result.result.dump()).Bind(5, now).Bind(6, result.uploaded_by)
        .Run();
    Query(*writer_, "UPDATE sessions SET state = 'done', error = '', updated_at = ?2 WHERE id = ?1")
        .Bind(1, result.session_id).Bind(2, now).Run();
    txn.Commit();
    return Outcome<PutResultKind>::Ok(PutResultKind::kCreated);
  });
}

Outcome<ResultRecord> SqliteStore::GetResult(const std::string& session_id) {
  return Guard<ResultRecord>([&] {
    ReaderLease conn(*this);
    Query q(*conn, std::string("SELECT ") + kResultColumns + " FROM session_results r WHERE r.session_id = ?1");
    q.Bind(1, session_id);
    if (!q.Step()) return Outcome<ResultRecord>::Fail(StoreCode::kNotFound, "no result for session " + session_id);
    return Outcome<ResultRecord>::Ok(ReadResult(q));
  });
}

Outcome<std::vector<ResultRecord>> SqliteStore::ListResultsForFabric(const std::string& fabric_id) {
  return Guard<std::vector<ResultRecord>>([&] {
    ReaderLease conn(*this);
    Query q(*conn, std::string("SELECT ") + kResultColumns +
                       " FROM session_results r JOIN sessions s ON s.id = r.session_id "
                       "WHERE s.fabric_id = ?1 ORDER BY r.created_at, r.session_id");
    q.Bind(1, fabric_id);
    std::vector<ResultRecord> out;
    while (q.Step()) out.push_back(ReadResult(q));
    return Outcome<std::vector<ResultRecord>>::Ok(std::move(out));
  });
}

Outcome<TokenRecord> SqliteStore::CreateToken(const std::string& sha256_hex, const std::string& role,
                                              const std::string& label) {
  return Guard<TokenRecord>([&] {
    std::lock_guard<std::mutex> lock(write_mutex_);
    WriteTransaction txn(*writer_);
    TokenRecord t{0, role, label, NowUtc()};
    Query(*writer_, "INSERT INTO tokens (sha256, role, label, created_at) VALUES (?1, ?2, ?3, ?4)")
        .Bind(1, sha256_hex).Bind(2, role).Bind(3, label).Bind(4, t.created_at)
        .Run();
    t.id = sqlite3_last_insert_rowid(writer_->handle());
    txn.Commit();
    return Outcome<TokenRecord>::Ok(std::move(t));
  });
}

Outcome<TokenRecord> SqliteStore::FindToken(const std::string& sha256_hex) {
  return Guard<TokenRecord>([&] {
    ReaderLease conn(*this);
    Query q(*conn, "SELECT id, role, label, created_at FROM tokens WHERE sha256 = ?1");
    q.Bind(1, sha256_hex);
    if (!q.Step()) return Outcome<TokenRecord>::Fail(StoreCode::kNotFound, "unknown token");
    return Outcome<TokenRecord>::Ok(TokenRecord{q.Int(0), q.Text(1), q.Text(2), q.Text(3)});
  });
}

}  // namespace sqlite
}  // namespace fabric::catalog
