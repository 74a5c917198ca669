#include "fabric/server/auth.h"

#include <openssl/evp.h>
#include <openssl/rand.h>

#include <array>
#include <stdexcept>

namespace fabric::server {
namespace {

std::string Hex(const unsigned char* data, size_t n) {
  static const char* kHex = "0123456789abcdef";
  std::string out;
  out.reserve(2 * n);
  for (size_t i = 0; i < n; ++i) {
    out += kHex[data[i] >> 4];
    out += kHex[data[i] & 0xf];
  }
  return out;
}

}  // namespace

const char* ToString(Role role) {
  switch (role) {
    case Role::kViewer: return "viewer";
    case Role::kDesigner: return "designer";
    case Role::kReviewer: return "reviewer";
    case Role::kAdmin: return "admin";
  }
  return "?";
}

Result<Role> RoleFromString(std::string_view name) {
  for (Role r : {Role::kViewer, Role::kDesigner, Role::kReviewer, Role::kAdmin}) {
    if (name == ToString(r)) return r;
  }
  return Error{"unknown role '" + std::string(name) + "' (expected viewer, designer, reviewer or admin)"};
}

std::string Sha256Hex(std::string_view data) {
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int len = 0;
  if (EVP_Digest(data.data(), data.size(), digest.data(), &len, EVP_sha256(), nullptr) != 1) {
    throw std::runtime_error("SHA-256 failed");
  }
  return Hex(digest.data(), len);
}

std::string GenerateToken() {
  std::array<unsigned char, 32> bytes{};
  if (RAND_bytes(bytes.data(), static_cast<int>(bytes.size())) != 1) {
    throw std::runtime_error("the random number generator failed");
  }
  return "fh_" + Hex(bytes.data(), bytes.size());
}

Result<std::string> CreateToken(catalog::Store& store, Role role, const std::string& label) {
  const std::string token = GenerateToken();
  auto created = store.CreateToken(Sha256Hex(token), ToString(role), label);
  if (!created.ok()) return Error{created.message};
  return token;
}

AuthResult Authenticate(catalog::Store& store, std::string_view header) {
  AuthResult r;
  if (header.empty()) return r;
  constexpr std::string_view kBearer = "Bearer ";
  if (header.substr(0, kBearer.size()) != kBearer) {
    r.outcome = AuthOutcome::kInvalid;
    r.error = "the Authorization header must be 'Bearer <token>'";
    return r;
  }
  const std::string_view token = header.substr(kBearer.size());
  // a well-formed token is "fh_" and 64 hex digits; anything else cannot match a stored hash
  if (token.size() != 67 || token.substr(0, 3) != "fh_") {
    r.outcome = AuthOutcome::kInvalid;
    r.error = "unknown token";
    return r;
  }
  auto found = store.FindToken(Sha256Hex(token));
  if (!found.ok()) {
    r.outcome = AuthOutcome::kInvalid;
    r.error = found.code == catalog::StoreCode::kNotFound ? "unknown token" : found.message;
    return r;
  }
  auto role = RoleFromString(found.value->role);
  if (!role) {
    r.outcome = AuthOutcome::kInvalid;
    r.error = role.error();
    return r;
  }
  r.outcome = AuthOutcome::kAuthenticated;
  r.principal = {found.value->id, *role, found.value->label};
  return r;
}

bool CanWriteFabrics(Role role) { return role == Role::kDesigner || role == Role::kAdmin; }
bool CanReadAllResults(Role role) { return role == Role::kReviewer || role == Role::kAdmin; }

}  // namespace fabric::server
