// The catalogue's storage interface: fabrics with immutable versions, sessions, session
// results and API token hashes. SQLite implements it (sqlite_store.h), and PostgreSQL for a
// catalogue several servers share (postgres_store.h); tests/catalog/store_contract_test.cc holds
// both to the same contract. Every change is one transaction.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fabric/catalog/fabric.h"

namespace fabric::catalog {

// What went wrong, so the API can pick a status without parsing messages.
enum class StoreCode { kOk, kNotFound, kConflict, kInvalid, kUnavailable };

template <typename T>
struct Outcome {
  StoreCode code = StoreCode::kOk;
  std::string message;
  std::optional<T> value;

  static Outcome Ok(T v) { return {StoreCode::kOk, {}, std::move(v)}; }
  static Outcome Fail(StoreCode c, std::string m) { return {c, std::move(m), std::nullopt}; }
  bool ok() const { return code == StoreCode::kOk; }
};

// A numeric filter on one KES reading of the latest version, in instrument units.
struct KesRange {
  KesQuantity quantity = KesQuantity::kB;
  Direction direction = Direction::kWarp;
  std::optional<double> min, max;
};

enum class FabricSort { kName, kCreated, kId };

struct FabricQuery {
  std::string composition;  // case-insensitive substring; "" = any
  std::string weave;        // case-insensitive substring; "" = any
  std::optional<MeasurementKind> measurement;
  std::vector<KesRange> ranges;  // all must hold; a missing reading fails a range
  FabricSort sort = FabricSort::kName;
  bool descending = false;
  int limit = 50;  // 1..200
  int offset = 0;
};

struct FabricPage {
  std::vector<FabricVersion> items;  // latest versions
  int total = 0;                     // matches before limit/offset
};

enum class SessionKind { kHaptic, kHeadless };
const char* ToString(SessionKind kind);
enum class SessionState { kOpen, kQueued, kRunning, kDone, kFailed, kCancelled };
const char* ToString(SessionState state);

struct SessionRecord {
  std::string id;
  std::string fabric_id;
  int fabric_version = 0;  // always the exact version used
  SessionKind kind = SessionKind::kHaptic;
  std::string probe;  // headless: "press", "stroke" or "pinch"; haptic: ""
  SessionState state = SessionState::kOpen;
  std::string created_at, updated_at;
  std::int64_t created_by = 0;  // token id
  std::string error;            // why it failed or was cancelled
};

struct ResultRecord {
  std::string session_id;
  std::string idempotency_key;
  std::string body_sha256;  // of the canonical JSON, to tell a replay from a different upload
  nlohmann::json result;
  std::string created_at;
  std::int64_t uploaded_by = 0;
};

enum class PutResultKind { kCreated, kReplay };

struct TokenRecord {
  std::int64_t id = 0;
  std::string role;
  std::string label;
  std::string created_at;
};

class Store {
 public:
  virtual ~Store() = default;

  // A new fabric at version 1 under a fresh id derived from `id_hint` (slug + suffix);
  // `exact_id` keeps the hint as the id (seed data) and fails with kConflict when taken.
  virtual Outcome<FabricVersion> CreateFabric(const FabricSpec& spec, const std::string& uploaded_by,
                                              const std::string& id_hint, bool exact_id) = 0;
  // The next version. With `expected_latest`, fails with kConflict unless it is the latest.
  virtual Outcome<FabricVersion> AddVersion(const std::string& fabric_id, const FabricSpec& spec,
                                            const std::string& uploaded_by,
                                            std::optional<int> expected_latest) = 0;
  // The latest version, or the given one.
  virtual Outcome<FabricVersion> GetFabric(const std::string& fabric_id,
                                           std::optional<int> version) = 0;
  virtual Outcome<std::vector<FabricVersion>> ListVersions(const std::string& fabric_id) = 0;
  virtual Outcome<FabricPage> ListFabrics(const FabricQuery& query) = 0;
  virtual Outcome<int> CountFabrics() = 0;
  // A number that changes whenever any fabric or version is added, by any process: the key
  // for caches of fabric reads.
  virtual Outcome<std::int64_t> CatalogGeneration() = 0;

  virtual Outcome<SessionRecord> CreateSession(const SessionRecord& session) = 0;
  virtual Outcome<SessionRecord> GetSession(const std::string& id) = 0;
  // Moves a session to `state` only from one of `from` (kConflict otherwise).
  virtual Outcome<SessionRecord> SetSessionState(const std::string& id,
                                                 const std::vector<SessionState>& from,
                                                 SessionState state, const std::string& error) = 0;
  // Queued or running sessions of an earlier process: marked failed at start-up.
  virtual Outcome<int> FailInterruptedSessions(const std::string& reason) = 0;

  // Stores a session's result once and marks the session done. The same key with the same
  // body is a replay (kReplay); anything else after the first upload is kConflict.
  virtual Outcome<PutResultKind> PutResult(const ResultRecord& result) = 0;
  virtual Outcome<ResultRecord> GetResult(const std::string& session_id) = 0;
  virtual Outcome<std::vector<ResultRecord>> ListResultsForFabric(const std::string& fabric_id) = 0;

  virtual Outcome<TokenRecord> CreateToken(const std::string& sha256_hex, const std::string& role,
                                           const std::string& label) = 0;
  virtual Outcome<TokenRecord> FindToken(const std::string& sha256_hex) = 0;

  // A cheap query that proves the database answers.
  virtual Outcome<bool> Ping() = 0;
};

}  // namespace fabric::catalog
