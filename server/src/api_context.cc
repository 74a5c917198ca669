#include "api_context.h"

namespace fabric::server {

std::string Dump(const nlohmann::json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string ETagOf(const std::string& body) { return "\"" + Sha256Hex(body).substr(0, 32) + "\""; }

bool IfNoneMatchHits(const Request& req, const std::string& etag) {
  auto it = req.find(http::field::if_none_match);
  if (it == req.end()) return false;
  const std::string_view header = it->value();
  if (header == "*") return true;
  // a list of entity tags; weak comparison, so W/"x" matches "x"
  size_t start = 0;
  while (start < header.size()) {
    auto end = header.find(',', start);
    if (end == std::string_view::npos) end = header.size();
    std::string_view tag = header.substr(start, end - start);
    while (!tag.empty() && tag.front() == ' ') tag.remove_prefix(1);
    while (!tag.empty() && tag.back() == ' ') tag.remove_suffix(1);
    if (tag.substr(0, 2) == "W/") tag.remove_prefix(2);
    if (tag == etag) return true;
    start = end + 1;
  }
  return false;
}

Response JsonResponse(const Ctx& ctx, http::status status, const nlohmann::json& body, const char* content_type) {
  Response res{status, ctx.req.version()};
  res.set(http::field::content_type, content_type);
  res.keep_alive(ctx.req.keep_alive());
  res.body() = Dump(body);
  res.prepare_payload();
  return res;
}

Response CachedJson(const Ctx& ctx, const nlohmann::json& body, const char* cache_control) {
  Response res = JsonResponse(ctx, http::status::ok, body);
  const std::string etag = ETagOf(res.body());
  res.set(http::field::etag, etag);
  res.set(http::field::cache_control, ctx.services.config.public_portfolio ? cache_control : "private, no-cache");
  if (IfNoneMatchHits(ctx.req, etag)) {
    res.result(http::status::not_modified);
    res.body().clear();
    res.content_length(0);
  }
  return res;
}

Response Fail(const Ctx& ctx, http::status status, std::string title, std::string detail) {
  Problem p;
  p.status = status;
  p.title = std::move(title);
  p.detail = std::move(detail);
  return MakeProblemResponse(ctx.req, p);
}

Response FromStore(const Ctx& ctx, catalog::StoreCode code, const std::string& message) {
  switch (code) {
    case catalog::StoreCode::kNotFound: return Fail(ctx, http::status::not_found, "Not found", message);
    case catalog::StoreCode::kConflict: return Fail(ctx, http::status::conflict, "Conflict", message);
    case catalog::StoreCode::kInvalid: return Fail(ctx, http::status::unprocessable_entity, "Invalid", message);
    default: return Fail(ctx, http::status::service_unavailable, "Storage unavailable", message);
  }
}

std::optional<Response> RequireRead(const Ctx& ctx) {
  if (ctx.auth.outcome == AuthOutcome::kInvalid) {
    return Fail(ctx, http::status::unauthorized, "Invalid token", ctx.auth.error);
  }
  if (ctx.auth.outcome == AuthOutcome::kAnonymous && !ctx.services.config.public_portfolio) {
    return Fail(ctx, http::status::unauthorized, "Token required", "the portfolio is private: send a Bearer token");
  }
  return std::nullopt;
}

std::optional<Response> RequireCaller(const Ctx& ctx) {
  if (ctx.auth.outcome == AuthOutcome::kInvalid) {
    return Fail(ctx, http::status::unauthorized, "Invalid token", ctx.auth.error);
  }
  if (ctx.auth.outcome == AuthOutcome::kAnonymous) {
    return Fail(ctx, http::status::unauthorized, "Token required", "send 'Authorization: Bearer <token>'");
  }
  return std::nullopt;
}

std::optional<Response> RequireRole(const Ctx& ctx, bool (*allowed)(Role), const char* what) {
  if (auto denied = RequireCaller(ctx)) return denied;
  if (!allowed(ctx.auth.principal.role)) {
    return Fail(ctx, http::status::forbidden, "Forbidden",
                std::string("role ") + ToString(ctx.auth.principal.role) + " may not " + what);
  }
  return std::nullopt;
}

namespace {

// deeper nesting than any schema of ours allows is refused before parsing
bool NestingWithin(const std::string& text, int limit) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (char c : text) {
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    else if (c == '[' || c == '{') {
      if (++depth > limit) return false;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return true;
}

}  // namespace

Body ReadJsonBody(const Ctx& ctx, const schemas::Validator& schema) {
  Body b;
  const std::string_view type = ctx.req[http::field::content_type];
  if (type.substr(0, 16) != "application/json") {
    b.error = Fail(ctx, http::status::unsupported_media_type, "Unsupported media type",
                   "send the body as application/json");
    return b;
  }
  if (ctx.req.body().size() > ctx.services.config.body_limit) {
    b.error = Fail(ctx, http::status::payload_too_large, "Body too large",
                   "the body limit is " + std::to_string(ctx.services.config.body_limit) + " bytes");
    return b;
  }
  if (!NestingWithin(ctx.req.body(), 32)) {
    b.error = Fail(ctx, http::status::bad_request, "Malformed JSON", "nesting deeper than 32 levels");
    return b;
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ctx.req.body());
  } catch (const nlohmann::json::exception& e) {
    b.error = Fail(ctx, http::status::bad_request, "Malformed JSON", e.what());
    return b;
  }
  if (Status s = schema.Validate(j); !s) {
    b.error = Fail(ctx, http::status::unprocessable_entity, "Schema violation", s.error());
    return b;
  }
  b.json = std::move(j);
  return b;
}

}  // namespace fabric::server
