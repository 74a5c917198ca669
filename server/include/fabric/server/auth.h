// API tokens with roles. A token is 32 random bytes (hex, "fh_" prefix) shown once at creation;
// the server stores only its SHA-256.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "fabric/catalog/store.h"
#include "fabric/common/result.h"

namespace fabric::server {

enum class Role { kViewer, kDesigner, kReviewer, kAdmin };
const char* ToString(Role role);
Result<Role> RoleFromString(std::string_view name);

struct Principal {
  std::int64_t token_id = 0;
  Role role = Role::kViewer;
  std::string label;
};

std::string Sha256Hex(std::string_view data);
std::string GenerateToken();  // from the OS's CSPRNG (OpenSSL RAND_bytes)

// Creates a token in the store and returns the secret (the only time it exists in clear).
Result<std::string> CreateToken(catalog::Store& store, Role role, const std::string& label);

enum class AuthOutcome { kAnonymous, kAuthenticated, kInvalid };

struct AuthResult {
  AuthOutcome outcome = AuthOutcome::kAnonymous;
  Principal principal;
  std::string error;  // for kInvalid
};

// Reads "Authorization: Bearer <token>" (empty header: anonymous).
AuthResult Authenticate(catalog::Store& store, std::string_view authorization_header);

// What each role may do.
bool CanWriteFabrics(Role role);  // designer, admin
bool CanReadAllResults(Role role);  // reviewer, admin

}  // namespace fabric::server
