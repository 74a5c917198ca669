// What the SQLite and the PostgreSQL Store share: the columns they read records by (the same
// tables in both), the records read back from such a row, the KES readings a version stores
// for the range filters, the LIKE pattern of a substring filter, and the session state names.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "fabric/catalog/fabric_json.h"
#include "fabric/catalog/store.h"

namespace fabric::catalog::store_sql {

inline constexpr const char* kVersionColumns = "v.fabric_id, v.version, v.created_at, v.uploaded_by, v.spec_json";
inline constexpr const char* kSessionColumns =
    "id, fabric_id, fabric_version, kind, probe, state, created_at, updated_at, created_by, error";
inline constexpr const char* kResultColumns =
    "r.session_id, r.idempotency_key, r.body_sha256, r.result_json, r.created_at, r.uploaded_by";

// A pattern for LIKE ... ESCAPE '\' that matches `text` anywhere, its % and _ taken literally.
std::string ContainsPattern(const std::string& text);

// The state ToString(SessionState) named; nullopt for a name no build wrote.
std::optional<SessionState> SessionStateFromString(const std::string& name);

// The records of one row in the column orders above. Row: either backend's row, with
// Text(column) and Int(column). A stored value no build wrote throws std::runtime_error (the
// Stores' guards answer kUnavailable, as for any broken database).
template <typename Row>
FabricVersion ReadVersion(const Row& row) {
  FabricVersion v;
  v.fabric_id = row.Text(0);
  v.version = static_cast<int>(row.Int(1));
  v.created_at = row.Text(2);
  v.uploaded_by = row.Text(3);
  auto spec = FabricSpecFromJson(nlohmann::json::parse(row.Text(4)));
  if (!spec) throw std::runtime_error("stored fabric " + v.fabric_id + " is unreadable: " + spec.error());
  v.spec = std::move(spec.value());
  return v;
}

template <typename Row>
SessionRecord ReadSession(const Row& row) {
  SessionRecord s;
  s.id = row.Text(0);
  s.fabric_id = row.Text(1);
  s.fabric_version = static_cast<int>(row.Int(2));
  s.kind = row.Text(3) == "haptic" ? SessionKind::kHaptic : SessionKind::kHeadless;
  s.probe = row.Text(4);
  const std::string state = row.Text(5);
  const auto known = SessionStateFromString(state);
  if (!known) throw std::runtime_error("stored session state '" + state + "' is unknown");
  s.state = *known;
  s.created_at = row.Text(6);
  s.updated_at = row.Text(7);
  s.created_by = row.Int(8);
  s.error = row.Text(9);
  return s;
}

template <typename Row>
ResultRecord ReadResult(const Row& row) {
  ResultRecord r;
  r.session_id = row.Text(0);
  r.idempotency_key = row.Text(1);
  r.body_sha256 = row.Text(2);
  r.result = nlohmann::json::parse(row.Text(3));
  r.created_at = row.Text(4);
  r.uploaded_by = row.Int(5);
  return r;
}

// f(quantity key, direction name, value, origin name) for each KES reading `spec` holds: the
// rows of kes_values that the range filters search
template <typename F>
void ForEachKesReading(const FabricSpec& spec, F&& f) {
  for (const auto& info : KesQuantities()) {
    const KesValue& kv = spec.kes[info.quantity];
    for (Direction d : {Direction::kWarp, Direction::kWeft, Direction::kValue}) {
      if (kv.at(d)) f(info.key, ToString(d), *kv.at(d), ToString(kv.origin));
    }
  }
}

}  // namespace fabric::catalog::store_sql
