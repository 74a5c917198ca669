#include "response_cache.h"

namespace fabric::server {

std::optional<ResponseCache::Entry> ResponseCache::Find(const std::string& target, std::int64_t generation) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = entries_.find(target);
  if (it == entries_.end() || it->second.generation != generation) return std::nullopt;
  return it->second;
}

void ResponseCache::Put(const std::string& target, std::int64_t generation, const std::string& route,
                        const Response& res) {
  if (res.result() != http::status::ok) return;
  Entry e{generation, route, res.body(), {}};
  for (const auto& field : res) {
    if (field.name() == http::field::content_length || field.name() == http::field::server) continue;
    e.headers.emplace_back(std::string(field.name_string()), std::string(field.value()));
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (entries_.size() >= max_entries_) entries_.clear();  // crude, but bounded and correct
  entries_[target] = std::move(e);
}

}  // namespace fabric::server
