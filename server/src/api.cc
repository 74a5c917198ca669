#include "fabric/server/api.h"

#include <chrono>
#include <fstream>
#include <sstream>

#include "api_context.h"
#include "fabric/schemas/schemas.h"
#include "fabric/server/static_files.h"
#include "headless_runner.h"
#include "response_cache.h"

namespace fabric::server {
std::string_view openapi_json();  // embedded by CMake from server/openapi.json

namespace {

std::shared_ptr<const schemas::Validator> Compiled(std::string_view text, const char* name) {
  auto v = schemas::Validator::FromText(text);
  // the embedded schemas are part of the build: failing here is a programming error
  if (!v) throw std::logic_error(std::string("embedded schema ") + name + ": " + v.error());
  return v.value();
}

// /schemas/NAME.json
std::optional<std::string_view> SchemaText(const std::string& file) {
  if (file == "fabric.json") return schemas::fabric_schema();
  if (file == "scene.json") return schemas::scene_schema();
  if (file == "session.json") return schemas::session_schema();
  if (file == "session-result.json") return schemas::session_result_schema();
  if (file == "problem.json") return schemas::problem_schema();
  return std::nullopt;
}

Response Text(const Ctx& ctx, std::string_view body, const char* type) {
  Response res{http::status::ok, ctx.req.version()};
  res.set(http::field::content_type, type);
  res.keep_alive(ctx.req.keep_alive());
  res.body() = std::string(body);
  res.prepare_payload();
  const std::string etag = ETagOf(res.body());
  res.set(http::field::etag, etag);
  res.set(http::field::cache_control, "no-cache");
  if (IfNoneMatchHits(ctx.req, etag)) {
    res.result(http::status::not_modified);
    res.body().clear();
    res.content_length(0);
  }
  return res;
}

Response Static(Ctx& ctx) {
  ctx.route = "static";
  if (ctx.req.method() != http::verb::get) {
    Response res = Fail(ctx, http::status::method_not_allowed, "Method not allowed");
    res.set(http::field::allow, "GET");
    return res;
  }
  if (auto denied = RequireRead(ctx)) return *denied;
  const auto& root = ctx.services.config.web_root;
  auto file = root.empty() ? std::nullopt : ResolveStaticFile(root, ctx.target.segments);
  if (!file) return Fail(ctx, http::status::not_found, "Not found", "no such file");
  std::ifstream in(*file, std::ios::binary);
  std::ostringstream content;
  content << in.rdbuf();
  if (!in && !in.eof()) return Fail(ctx, http::status::internal_server_error, "Read failed");
  return Text(ctx, content.str(), ContentTypeFor(*file).c_str());
}

// GET of a fabric resource through the cache (see response_cache.h)
Response CachedFabricRead(Ctx& ctx, ResponseCache& cache) {
  ctx.route = "/api/v1/fabrics/*";
  if (auto denied = RequireRead(ctx)) return *denied;
  auto generation = ctx.services.store.CatalogGeneration();
  if (!generation.ok()) return HandleFabrics(ctx);
  const std::string key(ctx.req.target());
  Response res;
  if (auto hit = cache.Find(key, *generation.value)) {
    ctx.route = hit->route;
    res = Response{http::status::ok, ctx.req.version()};
    for (const auto& [name, value] : hit->headers) res.set(name, value);
    res.body() = std::move(hit->body);
    res.prepare_payload();
  } else {
    // render the full 200 for the cache, whatever this caller's If-None-Match says
    Request plain = ctx.req;
    plain.erase(http::field::if_none_match);
    Ctx inner{plain, ctx.target, ctx.auth, ctx.services, ctx.route};
    res = HandleFabrics(inner);
    ctx.route = inner.route;
    cache.Put(key, *generation.value, inner.route, res);
  }
  res.keep_alive(ctx.req.keep_alive());
  if (res.result() == http::status::ok && IfNoneMatchHits(ctx.req, std::string(res[http::field::etag]))) {
    res.result(http::status::not_modified);
    res.body().clear();
    res.content_length(0);
  }
  return res;
}

}  // namespace

struct Api::Impl {
  Impl(catalog::Store& store, JobPool& jobs, Metrics& metrics, const ApiConfig& config)
      : store_(store),
        validators_{Compiled(schemas::fabric_schema(), "fabric"), Compiled(schemas::session_schema(), "session"),
                    Compiled(schemas::session_result_schema(), "session-result")},
        headless_(store, jobs, metrics),
        services_{store, jobs, headless_, validators_, config} {}

  catalog::Store& store_;
  Validators validators_;
  HeadlessRunner headless_;
  Services services_;
  ResponseCache cache_;
};

Api::Api(catalog::Store& store, JobPool& jobs, Metrics& metrics, ApiConfig config)
    : config_(std::move(config)), metrics_(metrics) {
  impl_ = std::make_unique<Impl>(store, jobs, metrics, config_);
}

Api::~Api() = default;

Response Api::Route(const Request& req, std::string* route) {
  auto target = ParseTarget(req.target());
  if (!target) {
    if (route) *route = "invalid";
    Problem p{http::status::bad_request, "Bad request target", target.error(), {}, {}};
    return MakeProblemResponse(req, p);
  }
  const AuthResult auth = Authenticate(impl_->store_, req[http::field::authorization]);
  Ctx ctx{req, *target, auth, impl_->services_, "unknown"};
  const auto& seg = target->segments;
  Response res = [&]() -> Response {
    try {
      if (seg.size() >= 2 && seg[0] == "api" && seg[1] == "v1") {
        if (seg.size() == 3 && seg[2] == "openapi.json") {
          ctx.route = "/api/v1/openapi.json";
          if (auto denied = RequireRead(ctx)) return *denied;
          return Text(ctx, openapi_json(), "application/json");
        }
        if (seg.size() >= 3 && seg[2] == "fabrics") {
          // results depend on the caller's role; everything else under fabrics is cacheable
          const bool results = seg.size() == 5 && seg[4] == "results";
          if (req.method() == http::verb::get && !results) return CachedFabricRead(ctx, impl_->cache_);
          return HandleFabrics(ctx);
        }
        if (seg.size() >= 3 && seg[2] == "sessions") return HandleSessions(ctx);
        ctx.route = "/api/v1/*";
        return Fail(ctx, http::status::not_found, "Not found", "no such resource");
      }
      if (seg.size() == 1 && seg[0] == "healthz") {
        ctx.route = "/healthz";
        auto ping = impl_->store_.Ping();
        if (!ping.ok()) return Fail(ctx, http::status::service_unavailable, "Database unavailable", ping.message);
        return JsonResponse(ctx, http::status::ok, {{"status", "ok"}});
      }
      if (seg.size() == 1 && seg[0] == "metrics") {
        ctx.route = "/metrics";
        Response m{http::status::ok, req.version()};
        m.set(http::field::content_type, "text/plain; version=0.0.4");
        m.keep_alive(req.keep_alive());
        m.body() = metrics_.Render();
        m.prepare_payload();
        return m;
      }
      if (seg.size() == 2 && seg[0] == "schemas") {
        ctx.route = "/schemas/{name}";
        if (auto denied = RequireRead(ctx)) return *denied;
        auto text = SchemaText(seg[1]);
        if (!text) return Fail(ctx, http::status::not_found, "Not found", "no schema " + seg[1]);
        return Text(ctx, *text, "application/schema+json");
      }
      return Static(ctx);
    } catch (const std::exception&) {
      // a bug, not the caller's fault: say so without leaking internals
      return Fail(ctx, http::status::internal_server_error, "Internal error", "the request could not be handled");
    }
  }();
  if (route) *route = ctx.route;
  res.set(http::field::server, "fabric-server");
  return res;
}

Response Api::Handle(const Request& req) {
  const auto start = std::chrono::steady_clock::now();
  std::string route;
  Response res = Route(req, &route);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  metrics_.ObserveRequest(route, static_cast<int>(res.result_int()), seconds);
  return res;
}

}  // namespace fabric::server
