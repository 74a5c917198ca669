// Parsing and checking request targets before anything touches the store or the file system.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fabric/common/result.h"

namespace fabric::server {

struct Target {
  std::vector<std::string> segments;  // decoded path segments, "/a/b" -> {"a", "b"}
  std::map<std::string, std::string> query;  // decoded; a repeated key keeps the last value
  std::string path;  // the raw path (before '?')
};

// Fails on targets that are not origin-form, too long (> 2048 bytes), badly percent-encoded,
// or that decode to a NUL, a '/' or '\' inside a segment, or a "." / ".." segment.
Result<Target> ParseTarget(std::string_view target);

std::optional<std::string> PercentDecode(std::string_view text);

}  // namespace fabric::server
