// /api/v1/fabrics: list (filters, sorting, pagination), one fabric, its versions, its solver
// material and its session results; designers create fabrics and new versions.
#include <charconv>
#include <set>

#include "api_context.h"
#include "fabric/catalog/fabric_json.h"
#include "fabric/catalog/fabric_validation.h"
#include "fabric/scene/material_json.h"

namespace fabric::server {
namespace {

using nlohmann::json;
using catalog::Direction;

std::string FabricUrl(const std::string& id) { return "/api/v1/fabrics/" + id; }

json Summary(const catalog::FabricVersion& v) {
  json kes = json::object();
  for (const auto& info : catalog::KesQuantities()) {
    const auto& kv = v.spec.kes[info.quantity];
    auto opt = [](const std::optional<double>& x) { return x ? json(*x) : json(nullptr); };
    kes[info.key] = {{"warp", opt(kv.warp)}, {"weft", opt(kv.weft)}, {"value", opt(kv.value)}};
  }
  return {{"id", v.fabric_id}, {"version", v.version}, {"name", v.spec.name},
          {"composition", v.spec.composition}, {"weave", v.spec.weave}, {"supplier", v.spec.supplier},
          {"measurement", catalog::ToString(v.spec.measurement)}, {"tags", v.spec.tags},
          {"swatch_image", v.spec.swatch_image ? json(*v.spec.swatch_image) : json(nullptr)},
          {"created_at", v.created_at}, {"kes", kes},
          {"links", {{"self", FabricUrl(v.fabric_id)}, {"material", FabricUrl(v.fabric_id) + "/material"}}}};
}

json Full(const catalog::FabricVersion& v) {
  json j = catalog::FabricVersionToJson(v);
  j["links"] = {{"self", FabricUrl(v.fabric_id) + "/versions/" + std::to_string(v.version)},
                {"versions", FabricUrl(v.fabric_id) + "/versions"},
                {"material", FabricUrl(v.fabric_id) + "/material?version=" + std::to_string(v.version)}};
  return j;
}

std::optional<long> ParseInt(const std::string& s, long lo, long hi) {
  long v = 0;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || v < lo || v > hi) return std::nullopt;
  return v;
}

std::optional<double> ParseDouble(const std::string& s) {
  try {
    size_t used = 0;
    const double v = std::stod(s, &used);
    if (used != s.size() || !std::isfinite(v)) return std::nullopt;
    return v;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// ?composition=&weave=&measurement=&sort=&limit=&offset=&B.warp.min=&B.warp.max=...
Response List(Ctx& ctx) {
  catalog::FabricQuery q;
  std::map<std::pair<catalog::KesQuantity, Direction>, catalog::KesRange> ranges;
  for (const auto& [key, value] : ctx.target.query) {
    auto bad = [&](const std::string& why) {
      return Fail(ctx, http::status::bad_request, "Bad query parameter", key + ": " + why);
    };
    if (key == "composition") {
      q.composition = value;
    } else if (key == "weave") {
      q.weave = value;
    } else if (key == "measurement") {
      auto m = catalog::MeasurementKindFromString(value);
      if (!m) return bad(m.error());
      q.measurement = *m;
    } else if (key == "sort") {
      std::string field = value;
      q.descending = !field.empty() && field[0] == '-';
      if (q.descending) field.erase(0, 1);
      if (field == "name") q.sort = catalog::FabricSort::kName;
      else if (field == "created") q.sort = catalog::FabricSort::kCreated;
      else if (field == "id") q.sort = catalog::FabricSort::kId;
      else return bad("sort by name, created or id (prefix '-' for descending)");
    } else if (key == "limit") {
      auto v = ParseInt(value, 1, 200);
      if (!v) return bad("an integer from 1 to 200");
      q.limit = static_cast<int>(*v);
    } else if (key == "offset") {
      auto v = ParseInt(value, 0, 1000000);
      if (!v) return bad("an integer from 0 to 1000000");
      q.offset = static_cast<int>(*v);
    } else {
      // a KES range: QUANTITY.DIRECTION.min|max, in instrument units
      const auto d1 = key.find('.');
      const auto d2 = key.rfind('.');
      if (d1 == std::string::npos || d1 == d2) return bad("unknown parameter");
      const auto* info = catalog::FindKesQuantity(key.substr(0, d1));
      auto dir = catalog::DirectionFromString(key.substr(d1 + 1, d2 - d1 - 1));
      const std::string bound = key.substr(d2 + 1);
      if (!info || !dir || (bound != "min" && bound != "max")) {
        return bad("unknown parameter (KES ranges are QUANTITY.warp|weft|value.min|max, e.g. B.warp.min)");
      }
      auto number = ParseDouble(value);
      if (!number) return bad("a finite number");
      auto& r = ranges[{info->quantity, *dir}];
      r.quantity = info->quantity;
      r.direction = *dir;
      (bound == "min" ? r.min : r.max) = *number;
    }
  }
  if (ranges.size() > 8) return Fail(ctx, http::status::bad_request, "Bad query parameter", "at most 8 KES ranges");
  for (auto& [key, r] : ranges) q.ranges.push_back(r);
  auto page = ctx.services.store.ListFabrics(q);
  if (!page.ok()) return FromStore(ctx, page.code, page.message);
  json items = json::array();
  for (const auto& v : page.value->items) items.push_back(Summary(v));
  json body = {{"items", items}, {"total", page.value->total}, {"limit", q.limit}, {"offset", q.offset}};
  return CachedJson(ctx, body);
}

catalog::FabricSpec* CheckedSpec(Ctx& ctx, std::optional<Response>& error, catalog::FabricSpec& out) {
  auto body = ReadJsonBody(ctx, *ctx.services.validators.fabric);
  if (body.error) {
    error = std::move(body.error);
    return nullptr;
  }
  auto spec = catalog::FabricSpecFromUpload(*body.json);
  if (!spec) {
    error = Fail(ctx, http::status::unprocessable_entity, "Invalid fabric", spec.error());
    return nullptr;
  }
  auto errors = catalog::ValidateFabric(*spec, catalog::Completeness::kFullKes);
  if (!errors.empty()) {
    Problem p;
    p.status = http::status::unprocessable_entity;
    p.title = "Fabric values make no physical sense";
    p.detail = catalog::JoinFieldErrors(errors);
    p.errors = std::move(errors);
    error = MakeProblemResponse(ctx.req, p);
    return nullptr;
  }
  out = std::move(spec.value());
  return &out;
}

// who uploaded: the token's label, role and id (labels need not be unique)
std::string Uploader(const Ctx& ctx) {
  const Principal& p = ctx.auth.principal;
  return p.label + " (" + ToString(p.role) + " token " + std::to_string(p.token_id) + ")";
}

Response Created(Ctx& ctx, const catalog::FabricVersion& v) {
  Response res = JsonResponse(ctx, http::status::created, Full(v));
  res.set(http::field::location, FabricUrl(v.fabric_id) + "/versions/" + std::to_string(v.version));
  res.set(http::field::etag, ETagOf(res.body()));
  return res;
}

Response Create(Ctx& ctx) {
  if (auto denied = RequireRole(ctx, CanWriteFabrics, "write fabrics")) return *denied;
  std::optional<Response> error;
  catalog::FabricSpec spec;
  if (!CheckedSpec(ctx, error, spec)) return *error;
  auto v = ctx.services.store.CreateFabric(spec, Uploader(ctx), spec.name, false);
  if (!v.ok()) return FromStore(ctx, v.code, v.message);
  return Created(ctx, *v.value);
}

// a new version; with If-Match it is made only if the caller saw the latest one
Response AddVersion(Ctx& ctx, const std::string& id) {
  if (auto denied = RequireRole(ctx, CanWriteFabrics, "write fabrics")) return *denied;
  std::optional<Response> error;
  catalog::FabricSpec spec;
  if (!CheckedSpec(ctx, error, spec)) return *error;
  std::optional<int> expected;
  if (auto it = ctx.req.find(http::field::if_match); it != ctx.req.end()) {
    auto latest = ctx.services.store.GetFabric(id, std::nullopt);
    if (!latest.ok()) return FromStore(ctx, latest.code, latest.message);
    Request probe = ctx.req;
    probe.set(http::field::if_none_match, it->value());
    if (!IfNoneMatchHits(probe, ETagOf(Dump(Full(*latest.value))))) {
      return Fail(ctx, http::status::precondition_failed, "Precondition failed",
                  "fabric " + id + " has changed: it is at version " + std::to_string(latest.value->version));
    }
    expected = latest.value->version;
  }
  auto v = ctx.services.store.AddVersion(id, spec, Uploader(ctx), expected);
  if (!v.ok()) {
    if (v.code == catalog::StoreCode::kConflict && expected) {
      return Fail(ctx, http::status::precondition_failed, "Precondition failed", v.message);
    }
    return FromStore(ctx, v.code, v.message);
  }
  return Created(ctx, *v.value);
}

std::optional<int> VersionParam(Ctx& ctx, std::optional<Response>& error) {
  auto it = ctx.target.query.find("version");
  if (it == ctx.target.query.end()) return std::nullopt;
  auto v = ParseInt(it->second, 1, 1000000000);
  if (!v) error = Fail(ctx, http::status::bad_request, "Bad query parameter", "version: a positive integer");
  return v ? std::optional<int>(static_cast<int>(*v)) : std::nullopt;
}

Response Material(Ctx& ctx, const std::string& id) {
  std::optional<Response> error;
  auto version = VersionParam(ctx, error);
  if (error) return *error;
  auto v = ctx.services.store.GetFabric(id, version);
  if (!v.ok()) return FromStore(ctx, v.code, v.message);
  const auto mapping = catalog::MapToMaterial(v.value->spec, ctx.services.config.mapping);
  if (!mapping.material) {
    Problem p;
    p.status = http::status::conflict;
    p.title = "Material unavailable";
    p.detail = "fabric " + id + " version " + std::to_string(v.value->version) +
               " does not carry the measurements the solver material needs; nothing is guessed";
    p.unavailable = mapping.unavailable;
    return MakeProblemResponse(ctx.req, p);
  }
  Response res = CachedJson(ctx, scene::MaterialToJson(*mapping.material),
                            version ? "public, max-age=31536000, immutable" : "no-cache");
  res.set("Fabric-Version", std::to_string(v.value->version));
  res.set("Material-Mapping", mapping.method);
  return res;
}

Response Results(Ctx& ctx, const std::string& id) {
  if (auto denied = RequireRole(ctx, CanReadAllResults, "read session results")) return *denied;
  auto f = ctx.services.store.GetFabric(id, std::nullopt);
  if (!f.ok()) return FromStore(ctx, f.code, f.message);
  auto results = ctx.services.store.ListResultsForFabric(id);
  if (!results.ok()) return FromStore(ctx, results.code, results.message);
  json items = json::array();
  for (const auto& r : *results.value) {
    items.push_back({{"session_id", r.session_id}, {"created_at", r.created_at},
                     {"fabric", r.result.value("fabric", json::object())},
                     {"origin", r.result.value("origin", "")}, {"probe", r.result.value("probe", json())},
                     {"summary", r.result.value("summary", json::object())},
                     {"links", {{"result", "/api/v1/sessions/" + r.session_id + "/result"}}}});
  }
  return CachedJson(ctx, {{"items", items}});
}

Response MethodNotAllowed(Ctx& ctx, const char* allow) {
  Response res = Fail(ctx, http::status::method_not_allowed, "Method not allowed");
  res.set(http::field::allow, allow);
  return res;
}

}  // namespace

Response HandleFabrics(Ctx& ctx) {
  const auto& seg = ctx.target.segments;  // api v1 fabrics ...
  const auto method = ctx.req.method();
  const bool get = method == http::verb::get;
  if (seg.size() == 3) {
    ctx.route = "/api/v1/fabrics";
    if (get) {
      if (auto denied = RequireRead(ctx)) return *denied;
      return List(ctx);
    }
    if (method == http::verb::post) return Create(ctx);
    return MethodNotAllowed(ctx, "GET, POST");
  }
  const std::string& id = seg[3];
  if (seg.size() == 4) {
    ctx.route = "/api/v1/fabrics/{id}";
    if (!get) return MethodNotAllowed(ctx, "GET");
    if (auto denied = RequireRead(ctx)) return *denied;
    auto v = ctx.services.store.GetFabric(id, std::nullopt);
    if (!v.ok()) return FromStore(ctx, v.code, v.message);
    return CachedJson(ctx, Full(*v.value));
  }
  const std::string& sub = seg[4];
  if (sub == "versions" && seg.size() == 5) {
    ctx.route = "/api/v1/fabrics/{id}/versions";
    if (method == http::verb::post) return AddVersion(ctx, id);
    if (!get) return MethodNotAllowed(ctx, "GET, POST");
    if (auto denied = RequireRead(ctx)) return *denied;
    auto versions = ctx.services.store.ListVersions(id);
    if (!versions.ok()) return FromStore(ctx, versions.code, versions.message);
    json items = json::array();
    for (const auto& v : *versions.value) items.push_back(Full(v));
    return CachedJson(ctx, {{"items", items}});
  }
  if (sub == "versions" && seg.size() == 6) {
    ctx.route = "/api/v1/fabrics/{id}/versions/{n}";
    if (!get) return MethodNotAllowed(ctx, "GET");
    if (auto denied = RequireRead(ctx)) return *denied;
    auto n = ParseInt(seg[5], 1, 1000000000);
    if (!n) return Fail(ctx, http::status::not_found, "Not found", "versions are positive integers");
    auto v = ctx.services.store.GetFabric(id, static_cast<int>(*n));
    if (!v.ok()) return FromStore(ctx, v.code, v.message);
    // a version never changes
    return CachedJson(ctx, Full(*v.value), "public, max-age=31536000, immutable");
  }
  if (sub == "material" && seg.size() == 5) {
    ctx.route = "/api/v1/fabrics/{id}/material";
    if (!get) return MethodNotAllowed(ctx, "GET");
    if (auto denied = RequireRead(ctx)) return *denied;
    return Material(ctx, id);
  }
  if (sub == "results" && seg.size() == 5) {
    ctx.route = "/api/v1/fabrics/{id}/results";
    if (!get) return MethodNotAllowed(ctx, "GET");
    return Results(ctx, id);
  }
  ctx.route = "/api/v1/fabrics/*";
  return Fail(ctx, http::status::not_found, "Not found", "no such resource");
}

}  // namespace fabric::server
