// /api/v1/sessions: haptic sessions issued to clients, headless sessions run here, and their
// results (uploaded once, with an Idempotency-Key).
#include "api_context.h"
#include "fabric/catalog/kes_to_material.h"
#include "fabric/scene/material_json.h"
#include "headless_runner.h"

namespace fabric::server {
namespace {

using nlohmann::json;
using catalog::SessionState;

std::string SessionUrl(const std::string& id) { return "/api/v1/sessions/" + id; }

json SessionJson(const catalog::SessionRecord& s) {
  return {{"id", s.id},
          {"fabric", {{"id", s.fabric_id}, {"version", s.fabric_version}}},
          {"kind", catalog::ToString(s.kind)},
          {"probe", s.probe.empty() ? json(nullptr) : json(s.probe)},
          {"state", catalog::ToString(s.state)},
          {"created_at", s.created_at},
          {"updated_at", s.updated_at},
          {"error", s.error.empty() ? json(nullptr) : json(s.error)},
          {"links", {{"self", SessionUrl(s.id)}, {"result", SessionUrl(s.id) + "/result"}}}};
}

bool IsCreatorOrAdmin(const Ctx& ctx, const catalog::SessionRecord& s) {
  return ctx.auth.principal.role == Role::kAdmin || ctx.auth.principal.token_id == s.created_by;
}

Response Create(Ctx& ctx) {
  if (auto denied = RequireCaller(ctx)) return *denied;
  auto body = ReadJsonBody(ctx, *ctx.services.validators.session);
  if (body.error) return *body.error;
  const json& j = *body.json;
  std::optional<int> version;
  if (j.contains("fabric_version")) version = j["fabric_version"].get<int>();
  auto fabric = ctx.services.store.GetFabric(j["fabric_id"].get<std::string>(), version);
  if (!fabric.ok()) return FromStore(ctx, fabric.code, fabric.message);
  // both kinds simulate the fabric, so both need its material
  const auto mapping = catalog::MapToMaterial(fabric.value->spec, ctx.services.config.mapping);
  if (!mapping.material) {
    Problem p;
    p.status = http::status::conflict;
    p.title = "Material unavailable";
    p.detail = "fabric " + fabric.value->fabric_id + " version " + std::to_string(fabric.value->version) +
               " cannot be simulated; no session was created";
    p.unavailable = mapping.unavailable;
    return MakeProblemResponse(ctx.req, p);
  }
  catalog::SessionRecord s;
  s.fabric_id = fabric.value->fabric_id;
  s.fabric_version = fabric.value->version;  // the exact version, even when none was named
  s.created_by = ctx.auth.principal.token_id;
  const bool headless = j["kind"] == "headless";
  std::optional<Probe> probe;
  if (headless) {
    auto p = ProbeFromString(j["probe"].get<std::string>());
    if (!p) return Fail(ctx, http::status::unprocessable_entity, "Schema violation", p.error());
    probe = *p;
    s.kind = catalog::SessionKind::kHeadless;
    s.probe = ToString(*p);
    s.state = SessionState::kQueued;
  } else {
    s.kind = catalog::SessionKind::kHaptic;
    s.state = SessionState::kOpen;
  }
  auto created = ctx.services.store.CreateSession(s);
  if (!created.ok()) return FromStore(ctx, created.code, created.message);
  if (headless && !ctx.services.headless.Start(*created.value, *mapping.material, *probe)) {
    ctx.services.store.SetSessionState(created.value->id, {SessionState::kQueued}, SessionState::kFailed,
                                       "the headless queue was full");
    Response res = Fail(ctx, http::status::service_unavailable, "Headless queue full",
                        "session " + created.value->id + " was not run; try again later");
    res.set(http::field::retry_after, "5");
    return res;
  }
  json out = SessionJson(*created.value);
  out["material"] = scene::MaterialToJson(*mapping.material);
  Response res = JsonResponse(ctx, headless ? http::status::accepted : http::status::created, out);
  res.set(http::field::location, SessionUrl(created.value->id));
  return res;
}

Response Get(Ctx& ctx, const std::string& id) {
  if (auto denied = RequireCaller(ctx)) return *denied;
  auto s = ctx.services.store.GetSession(id);
  if (!s.ok()) return FromStore(ctx, s.code, s.message);
  if (!IsCreatorOrAdmin(ctx, *s.value) && !CanReadAllResults(ctx.auth.principal.role)) {
    return Fail(ctx, http::status::forbidden, "Forbidden", "only its creator, reviewers and admins see a session");
  }
  return CachedJson(ctx, SessionJson(*s.value));
}

Response Cancel(Ctx& ctx, const std::string& id) {
  if (auto denied = RequireCaller(ctx)) return *denied;
  auto s = ctx.services.store.GetSession(id);
  if (!s.ok()) return FromStore(ctx, s.code, s.message);
  if (!IsCreatorOrAdmin(ctx, *s.value)) {
    return Fail(ctx, http::status::forbidden, "Forbidden", "only its creator or an admin cancels a session");
  }
  if (s.value->state == SessionState::kRunning) {
    ctx.services.headless.Cancel(id);  // the worker marks it cancelled when it stops
    return JsonResponse(ctx, http::status::accepted, SessionJson(*s.value));
  }
  auto changed = ctx.services.store.SetSessionState(id, {SessionState::kQueued, SessionState::kOpen},
                                                     SessionState::kCancelled, "cancelled by its creator");
  if (!changed.ok()) return FromStore(ctx, changed.code, changed.message);
  ctx.services.headless.Cancel(id);
  return JsonResponse(ctx, http::status::ok, SessionJson(*changed.value));
}

Response PutResult(Ctx& ctx, const std::string& id) {
  if (auto denied = RequireCaller(ctx)) return *denied;
  const std::string key(ctx.req["Idempotency-Key"]);
  if (key.empty() || key.size() > 200) {
    return Fail(ctx, http::status::bad_request, "Idempotency-Key required",
                "send an Idempotency-Key header (1 to 200 characters) so a retried upload is recognised");
  }
  auto s = ctx.services.store.GetSession(id);
  if (!s.ok()) return FromStore(ctx, s.code, s.message);
  if (!IsCreatorOrAdmin(ctx, *s.value)) {
    return Fail(ctx, http::status::forbidden, "Forbidden", "only the session's client or an admin uploads its result");
  }
  if (s.value->kind != catalog::SessionKind::kHaptic) {
    return Fail(ctx, http::status::conflict, "Conflict", "a headless session's result is written by the server");
  }
  auto body = ReadJsonBody(ctx, *ctx.services.validators.session_result);
  if (body.error) return *body.error;
  const json& r = *body.json;
  if (r["fabric"]["id"] != s.value->fabric_id || r["fabric"]["version"] != s.value->fabric_version) {
    return Fail(ctx, http::status::unprocessable_entity, "Wrong fabric",
                "the result names a different fabric or version than session " + id + " (" + s.value->fabric_id +
                    " version " + std::to_string(s.value->fabric_version) + ")");
  }
  catalog::ResultRecord record;
  record.session_id = id;
  record.idempotency_key = key;
  record.result = r;
  record.body_sha256 = Sha256Hex(Dump(r));
  record.uploaded_by = ctx.auth.principal.token_id;
  auto put = ctx.services.store.PutResult(record);
  if (!put.ok()) return FromStore(ctx, put.code, put.message);
  const bool created = *put.value == catalog::PutResultKind::kCreated;
  Response res = JsonResponse(ctx, created ? http::status::created : http::status::ok,
                              {{"session_id", id}, {"stored", created ? "created" : "replay"}});
  res.set(http::field::location, SessionUrl(id) + "/result");
  return res;
}

Response GetResult(Ctx& ctx, const std::string& id) {
  if (auto denied = RequireCaller(ctx)) return *denied;
  auto s = ctx.services.store.GetSession(id);
  if (!s.ok()) return FromStore(ctx, s.code, s.message);
  if (!IsCreatorOrAdmin(ctx, *s.value) && !CanReadAllResults(ctx.auth.principal.role)) {
    return Fail(ctx, http::status::forbidden, "Forbidden", "results are for reviewers, admins and the session's creator");
  }
  auto r = ctx.services.store.GetResult(id);
  if (!r.ok()) return FromStore(ctx, r.code, r.message);
  // a stored result never changes
  return CachedJson(ctx, {{"session_id", id}, {"created_at", r.value->created_at}, {"result", r.value->result}},
                    "private, max-age=31536000, immutable");
}

}  // namespace

Response HandleSessions(Ctx& ctx) {
  const auto& seg = ctx.target.segments;  // api v1 sessions ...
  const auto method = ctx.req.method();
  auto not_allowed = [&](const char* allow) {
    Response res = Fail(ctx, http::status::method_not_allowed, "Method not allowed");
    res.set(http::field::allow, allow);
    return res;
  };
  if (seg.size() == 3) {
    ctx.route = "/api/v1/sessions";
    return method == http::verb::post ? Create(ctx) : not_allowed("POST");
  }
  const std::string& id = seg[3];
  if (seg.size() == 4) {
    ctx.route = "/api/v1/sessions/{id}";
    if (method == http::verb::get) return Get(ctx, id);
    if (method == http::verb::delete_) return Cancel(ctx, id);
    return not_allowed("GET, DELETE");
  }
  if (seg.size() == 5 && seg[4] == "result") {
    ctx.route = "/api/v1/sessions/{id}/result";
    if (method == http::verb::get) return GetResult(ctx, id);
    if (method == http::verb::put) return PutResult(ctx, id);
    return not_allowed("GET, PUT");
  }
  ctx.route = "/api/v1/sessions/*";
  return Fail(ctx, http::status::not_found, "Not found", "no such resource");
}

}  // namespace fabric::server
