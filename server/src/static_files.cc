#include "fabric/server/static_files.h"

#include <map>

namespace fabric::server {

std::optional<std::filesystem::path> ResolveStaticFile(const std::filesystem::path& root,
                                                       const std::vector<std::string>& segments) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path base = fs::canonical(root, ec);
  if (ec) return std::nullopt;
  fs::path candidate = base;
  for (const auto& seg : segments) {
    // ParseTarget already refused these; checked again because this function is the guard
    if (seg.empty() || seg == "." || seg == ".." || seg.find_first_of(std::string("/\\\0", 3)) != std::string::npos) {
      return std::nullopt;
    }
    candidate /= seg;
  }
  if (segments.empty()) candidate /= "index.html";
  const fs::path real = fs::canonical(candidate, ec);
  if (ec) return std::nullopt;
  // the resolved file must still lie under the root (a symlink could point anywhere)
  auto [root_end, _] = std::mismatch(base.begin(), base.end(), real.begin(), real.end());
  if (root_end != base.end()) return std::nullopt;
  if (!fs::is_regular_file(real, ec)) return std::nullopt;
  return real;
}

std::string ContentTypeFor(const std::filesystem::path& file) {
  static const std::map<std::string, std::string> kTypes = {
      {".html", "text/html; charset=utf-8"}, {".css", "text/css; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"}, {".json", "application/json"},
      {".svg", "image/svg+xml"}, {".png", "image/png"}, {".jpg", "image/jpeg"},
      {".jpeg", "image/jpeg"}, {".txt", "text/plain; charset=utf-8"}, {".ico", "image/x-icon"}};
  auto it = kTypes.find(file.extension().string());
  return it == kTypes.end() ? "application/octet-stream" : it->second;
}

}  // namespace fabric::server
