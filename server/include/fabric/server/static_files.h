// Serving the plain files of web/ without letting a request leave that folder.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fabric::server {

// The file for already-decoded, already-checked path segments (see ParseTarget), or nothing
// when it does not exist, is not a regular file, or resolves (through a symlink) outside
// `root`. An empty segment list means index.html.
std::optional<std::filesystem::path> ResolveStaticFile(const std::filesystem::path& root,
                                                       const std::vector<std::string>& segments);

// Content-Type by extension; application/octet-stream when unknown.
std::string ContentTypeFor(const std::filesystem::path& file);

}  // namespace fabric::server
