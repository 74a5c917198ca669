#include "store_sql.h"

namespace fabric::catalog::store_sql {

std::string ContainsPattern(const std::string& text) {
  std::string out = "%";
  for (char c : text) {
    if (c == '%' || c == '_' || c == '\\') out += '\\';
    out += c;
  }
  return out + "%";
}

std::optional<SessionState> SessionStateFromString(const std::string& name) {
  for (auto st : {SessionState::kOpen, SessionState::kQueued, SessionState::kRunning, SessionState::kDone,
                  SessionState::kFailed, SessionState::kCancelled}) {
    if (name == ToString(st)) return st;
  }
  return std::nullopt;
}

}  // namespace fabric::catalog::store_sql
