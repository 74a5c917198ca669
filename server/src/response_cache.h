// Rendered fabric reads (list, fabric, versions, material), keyed by request target and valid
// for one catalogue generation (Store::CatalogGeneration, bumped in the database by every new
// version, whichever process wrote it). A hit skips the queries and the JSON rendering; the
// caller still authorizes the request first. Bounded: it is emptied when full.
#pragma once

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "fabric/server/http.h"

namespace fabric::server {

class ResponseCache {
 public:
  explicit ResponseCache(size_t max_entries = 512) : max_entries_(max_entries) {}

  struct Entry {
    std::int64_t generation = 0;
    std::string route;  // for metrics
    std::string body;
    std::vector<std::pair<std::string, std::string>> headers;  // content type, ETag, ...
  };

  std::optional<Entry> Find(const std::string& target, std::int64_t generation) const;
  // Keeps a 200 response (others are not cached).
  void Put(const std::string& target, std::int64_t generation, const std::string& route, const Response& res);

 private:
  const size_t max_entries_;
  mutable std::mutex mutex_;
  std::unordered_map<std::string, Entry> entries_;
};

}  // namespace fabric::server
