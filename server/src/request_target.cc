#include "fabric/server/request_target.h"

namespace fabric::server {
namespace {

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

std::optional<std::string> PercentDecode(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '%') {
      if (i + 2 >= text.size()) return std::nullopt;  // needs two hex digits
      const int hi = HexValue(text[i + 1]);
      const int lo = HexValue(text[i + 2]);
      if (hi < 0 || lo < 0) return std::nullopt;
      out += static_cast<char>(hi * 16 + lo);
      i += 2;
    } else if (c == '+') {
      out += ' ';  // form encoding in queries; paths never carry a literal '+' of ours
    } else {
      out += c;
    }
  }
  return out;
}

Result<Target> ParseTarget(std::string_view target) {
  if (target.empty() || target.front() != '/') return Error{"the request target must start with '/'"};
  if (target.size() > 2048) return Error{"the request target is longer than 2048 bytes"};
  Target t;
  const auto q = target.find('?');
  const std::string_view path = target.substr(0, q);
  t.path = std::string(path);
  size_t start = 1;
  while (start <= path.size()) {
    const auto end = std::min(path.find('/', start), path.size());
    const std::string_view raw = path.substr(start, end - start);
    if (!raw.empty()) {
      auto seg = PercentDecode(raw);
      if (!seg) return Error{"bad percent-encoding in the path"};
      if (*seg == "." || *seg == "..") return Error{"'.' and '..' are not allowed in paths"};
      if (seg->find_first_of(std::string("/\\\0", 3)) != std::string::npos) {
        return Error{"an encoded '/', '\\' or NUL is not allowed in a path segment"};
      }
      t.segments.push_back(std::move(*seg));
    }
    start = end + 1;
  }
  if (q != std::string_view::npos) {
    std::string_view query = target.substr(q + 1);
    while (!query.empty()) {
      const auto amp = query.find('&');
      const std::string_view pair = query.substr(0, amp);
      if (!pair.empty()) {
        const auto eq = pair.find('=');
        auto key = PercentDecode(pair.substr(0, eq));
        auto value = PercentDecode(eq == std::string_view::npos ? std::string_view() : pair.substr(eq + 1));
        if (!key || !value) return Error{"bad percent-encoding in the query"};
        t.query[*key] = *value;
      }
      if (amp == std::string_view::npos) break;
      query = query.substr(amp + 1);
    }
  }
  return t;
}

}  // namespace fabric::server
