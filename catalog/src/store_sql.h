// What the SQLite and the PostgreSQL Store share: the columns they read records by (the same
// tables in both), the LIKE pattern of a substring filter, and the names of session states.
#pragma once

#include <optional>
#include <string>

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

}  // namespace fabric::catalog::store_sql
