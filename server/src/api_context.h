// What every handler of the API shares: the parsed request, its caller, the store and helpers
// for JSON responses, ETags, authorization and request bodies.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "fabric/catalog/store.h"
#include "fabric/schemas/validator.h"
#include "fabric/server/api.h"
#include "fabric/server/auth.h"
#include "fabric/server/problem.h"
#include "fabric/server/request_target.h"

namespace fabric::server {

class HeadlessRunner;

struct Validators {
  std::shared_ptr<const schemas::Validator> fabric, session, session_result;
};

struct Services {
  catalog::Store& store;
  JobPool& jobs;
  HeadlessRunner& headless;
  const Validators& validators;
  const ApiConfig& config;
};

struct Ctx {
  const Request& req;
  const Target& target;
  const AuthResult& auth;
  Services& services;
  std::string route;  // template for metrics, set by the dispatcher
};

// JSON without throwing on invalid UTF-8 that came in with a request
std::string Dump(const nlohmann::json& j);

Response JsonResponse(const Ctx& ctx, http::status status, const nlohmann::json& body,
                      const char* content_type = "application/json");
// 200 with a strong ETag of the body, or 304 when If-None-Match already has it.
Response CachedJson(const Ctx& ctx, const nlohmann::json& body, const char* cache_control = "no-cache");
std::string ETagOf(const std::string& body);
bool IfNoneMatchHits(const Request& req, const std::string& etag);

Response Fail(const Ctx& ctx, http::status status, std::string title, std::string detail = {});
Response FromStore(const Ctx& ctx, catalog::StoreCode code, const std::string& message);

// Authorization: nullopt when allowed, else the 401/403 response.
std::optional<Response> RequireRead(const Ctx& ctx);
std::optional<Response> RequireCaller(const Ctx& ctx);
std::optional<Response> RequireRole(const Ctx& ctx, bool (*allowed)(Role), const char* what);

// A JSON body checked for media type, nesting depth, syntax and a schema.
struct Body {
  std::optional<nlohmann::json> json;
  std::optional<Response> error;
};
Body ReadJsonBody(const Ctx& ctx, const schemas::Validator& schema);

// Handlers, by resource.
Response HandleFabrics(Ctx& ctx);   // /api/v1/fabrics...
Response HandleSessions(Ctx& ctx);  // /api/v1/sessions...

}  // namespace fabric::server
