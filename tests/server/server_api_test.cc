// The API through real HTTP against a real fabric-server process: every resource and role,
// and bad input answered with the right status with nothing written.
#include <thread>

#include "fabric/schemas/validator.h"
#include "server_fixture.h"

namespace fabric::server::testing {
namespace {

using nlohmann::json;

TEST_F(ServerTest, HealthOpenApiSchemasAndMetrics) {
  EXPECT_EQ(Get("/healthz").status, 200);
  auto openapi = Get("/api/v1/openapi.json");
  ASSERT_EQ(openapi.status, 200);
  EXPECT_EQ(json::parse(openapi.body)["openapi"], "3.1.0");
  for (const char* name : {"fabric", "scene", "session", "session-result", "problem"}) {
    auto s = Get(std::string("/schemas/") + name + ".json");
    ASSERT_EQ(s.status, 200) << name;
    EXPECT_TRUE(schemas::Validator::FromText(s.body)) << name;
  }
  EXPECT_EQ(Get("/schemas/nope.json").status, 404);
  auto metrics = Get("/metrics");
  ASSERT_EQ(metrics.status, 200);
  EXPECT_NE(metrics.body.find("fabric_http_requests_total{route=\"/healthz\",code=\"200\"} 1"), std::string::npos)
      << metrics.body;
}

TEST_F(ServerTest, SeededCatalogueIsPublicAndHonest) {
  EXPECT_EQ(FabricCount(), 15);
  auto f = Get("/api/v1/fabrics/matsudaira2015-b");
  ASSERT_EQ(f.status, 200);
  const json j = json::parse(f.body);
  EXPECT_DOUBLE_EQ(j["kes"]["B"]["value"].get<double>(), 0.067);
  EXPECT_TRUE(j["kes"]["EMT"]["warp"].is_null());
  EXPECT_EQ(j["kes"]["EMT"]["note"], "not given by the source");
  // no tensile data: the material is refused, naming what is missing
  auto m = Get("/api/v1/fabrics/matsudaira2015-b/material");
  EXPECT_EQ(m.status, 409);
  EXPECT_EQ(m.header("content-type"), "application/problem+json");
  EXPECT_NE(m.body.find("kes.EMT.warp"), std::string::npos);
  auto berkeley = Get("/api/v1/fabrics/wang2011-11oz-black-denim/material");
  EXPECT_EQ(berkeley.status, 409);
  EXPECT_NE(berkeley.body.find("not verified"), std::string::npos);
}

TEST_F(ServerTest, ListFiltersSortsAndPaginates) {
  auto r = Get("/api/v1/fabrics?measurement=kes-f&sort=-id&limit=2&offset=1");
  ASSERT_EQ(r.status, 200) << r.body;
  const json j = json::parse(r.body);
  EXPECT_EQ(j["total"], 4);
  ASSERT_EQ(j["items"].size(), 2u);
  EXPECT_EQ(j["items"][0]["id"], "matsudaira2015-c");
  EXPECT_EQ(j["items"][1]["id"], "matsudaira2015-b");
  auto ranged = json::parse(Get("/api/v1/fabrics?W.value.min=20&W.value.max=30").body);
  for (const auto& item : ranged["items"]) {
    EXPECT_GE(item["kes"]["W"]["value"].get<double>(), 20.0);
    EXPECT_LE(item["kes"]["W"]["value"].get<double>(), 30.0);
  }
  EXPECT_EQ(ranged["total"], 6);  // the Berkeley fabrics of 20.0 to 28.4 mg/cm²
  EXPECT_EQ(Get("/api/v1/fabrics?colour=red").status, 400);
  EXPECT_EQ(Get("/api/v1/fabrics?B.warp.min=stiff").status, 400);
  EXPECT_EQ(Get("/api/v1/fabrics?limit=0").status, 400);
  EXPECT_EQ(Get("/api/v1/fabrics?sort=price").status, 400);
}

TEST_F(ServerTest, ConditionalGetAnswers304) {
  auto first = Get("/api/v1/fabrics/matsudaira2015-a");
  const std::string etag = first.header("etag");
  ASSERT_FALSE(etag.empty());
  auto again = Http(server_->port(), "GET", "/api/v1/fabrics/matsudaira2015-a", "", {{"If-None-Match", etag}});
  EXPECT_EQ(again.status, 304);
  EXPECT_TRUE(again.body.empty());
  auto other = Http(server_->port(), "GET", "/api/v1/fabrics/matsudaira2015-a", "", {{"If-None-Match", "\"x\""}});
  EXPECT_EQ(other.status, 200);
}

TEST_F(ServerTest, OnlyDesignersAndAdminsWriteFabrics) {
  const std::string body = TestFabricUpload().dump();
  EXPECT_EQ(Http(server_->port(), "POST", "/api/v1/fabrics", body, {{"Content-Type", "application/json"}}).status, 401);
  EXPECT_EQ(Send("POST", "/api/v1/fabrics", "viewer", body).status, 403);
  EXPECT_EQ(Send("POST", "/api/v1/fabrics", "reviewer", body).status, 403);
  EXPECT_EQ(FabricCount(), 15);
  auto by_designer = Send("POST", "/api/v1/fabrics", "designer", body);
  ASSERT_EQ(by_designer.status, 201);
  EXPECT_NE(json::parse(by_designer.body)["uploaded_by"].get<std::string>().find("designer token"), std::string::npos);
  EXPECT_EQ(Send("POST", "/api/v1/fabrics", "admin", body).status, 201);
  EXPECT_EQ(FabricCount(), 17);
}

TEST_F(ServerTest, WrongTokensAreRefusedEverywhere) {
  const std::string fake = "fh_" + std::string(64, 'a');
  for (const std::string& header : std::vector<std::string>{"Bearer " + fake, "Bearer nonsense", "Basic dXNlcjpwYXNz", "Bearer "}) {
    auto r = Http(server_->port(), "GET", "/api/v1/fabrics", "", {{"Authorization", header}});
    EXPECT_EQ(r.status, 401) << header;
    EXPECT_EQ(r.header("www-authenticate"), "Bearer");
    auto w = Http(server_->port(), "POST", "/api/v1/fabrics", TestFabricUpload().dump(),
                  {{"Authorization", header}, {"Content-Type", "application/json"}});
    EXPECT_EQ(w.status, 401) << header;
  }
  EXPECT_EQ(FabricCount(), 15);
}

TEST_F(ServerTest, BadBodiesAreRefusedAndNothingIsWritten) {
  // malformed JSON
  EXPECT_EQ(Send("POST", "/api/v1/fabrics", "designer", "{\"name\": ").status, 400);
  EXPECT_EQ(Send("POST", "/api/v1/fabrics", "designer", std::string(100, '[')).status, 400);
  // wrong media type
  EXPECT_EQ(Send("POST", "/api/v1/fabrics", "designer", TestFabricUpload().dump(), {{"Content-Type", "text/plain"}}).status,
            415);
  // schema violations: a missing KES value, a string for a number, an unknown field
  json missing = TestFabricUpload();
  missing["kes"].erase("SMD");
  auto r = Send("POST", "/api/v1/fabrics", "designer", missing.dump());
  EXPECT_EQ(r.status, 422);
  EXPECT_NE(r.body.find("SMD"), std::string::npos) << r.body;
  json typed = TestFabricUpload();
  typed["kes"]["B"]["warp"] = "stiff";
  EXPECT_EQ(Send("POST", "/api/v1/fabrics", "designer", typed.dump()).status, 422);
  json extra = TestFabricUpload();
  extra["price"] = 3;
  EXPECT_EQ(Send("POST", "/api/v1/fabrics", "designer", extra.dump()).status, 422);
  // physical nonsense, named by field
  json negative = TestFabricUpload();
  negative["kes"]["B"]["weft"] = -0.1;
  r = Send("POST", "/api/v1/fabrics", "designer", negative.dump());
  ASSERT_EQ(r.status, 422);
  EXPECT_EQ(json::parse(r.body)["errors"][0]["field"], "kes.B.weft");
  json emt = TestFabricUpload();
  emt["kes"]["EMT"]["warp"] = 150;
  r = Send("POST", "/api/v1/fabrics", "designer", emt.dump());
  ASSERT_EQ(r.status, 422);
  EXPECT_NE(r.body.find("kes.EMT.warp"), std::string::npos);
  json weightless = TestFabricUpload();
  weightless["kes"]["W"]["value"] = 0;
  r = Send("POST", "/api/v1/fabrics", "designer", weightless.dump());
  ASSERT_EQ(r.status, 422);
  EXPECT_NE(r.body.find("kes.W.value"), std::string::npos);
  // invalid UTF-8
  EXPECT_EQ(Send("POST", "/api/v1/fabrics", "designer", "{\"name\": \"\xff\xfe\"}").status, 400);
  EXPECT_EQ(FabricCount(), 15);
}

TEST_F(ServerTest, SqlInjectionStringsAreJustData) {
  const std::vector<std::string> evil = {"' OR '1'='1", "x'); DROP TABLE fabrics; --", "\" OR 1=1 --", "%' --"};
  for (const auto& e : evil) {
    std::string encoded;
    for (unsigned char c : e) {
      char buf[4];
      std::snprintf(buf, sizeof(buf), "%%%02X", c);
      encoded += buf;
    }
    EXPECT_EQ(Get("/api/v1/fabrics/" + encoded).status, 404) << e;
    auto list = Get("/api/v1/fabrics?composition=" + encoded);
    ASSERT_EQ(list.status, 200) << e;
    EXPECT_EQ(json::parse(list.body)["total"], 0) << e;
    auto r = Send("POST", "/api/v1/fabrics", "designer", TestFabricUpload(e).dump());
    ASSERT_EQ(r.status, 201) << e;
    const std::string id = json::parse(r.body)["id"];
    EXPECT_EQ(json::parse(Get("/api/v1/fabrics/" + id).body)["name"], e);
  }
  EXPECT_EQ(FabricCount(), 15 + static_cast<int>(evil.size()));
}

TEST_F(ServerTest, VersionsAreImmutableAndIfMatchStopsLostUpdates) {
  const std::string id = CreateFabric();
  auto v1 = Get("/api/v1/fabrics/" + id);
  const std::string etag = v1.header("etag");
  json edit = TestFabricUpload("test twill, re-measured");
  auto v2 = Send("POST", "/api/v1/fabrics/" + id + "/versions", "designer", edit.dump(), {{"If-Match", etag}});
  ASSERT_EQ(v2.status, 201) << v2.body;
  EXPECT_EQ(json::parse(v2.body)["version"], 2);
  // a second writer holding the old ETag is refused
  auto stale = Send("POST", "/api/v1/fabrics/" + id + "/versions", "designer", edit.dump(), {{"If-Match", etag}});
  EXPECT_EQ(stale.status, 412);
  auto versions = json::parse(Get("/api/v1/fabrics/" + id + "/versions").body);
  ASSERT_EQ(versions["items"].size(), 2u);
  EXPECT_EQ(versions["items"][0]["name"], "test twill");
  EXPECT_EQ(json::parse(Get("/api/v1/fabrics/" + id + "/versions/1").body)["name"], "test twill");
  EXPECT_EQ(Get("/api/v1/fabrics/" + id + "/versions/3").status, 404);
  EXPECT_EQ(Send("POST", "/api/v1/fabrics/nope/versions", "designer", edit.dump()).status, 404);
}

TEST_F(ServerTest, MaterialOfACompleteRecordIsTheSceneMaterialForm) {
  const std::string id = CreateFabric();
  auto m = Get("/api/v1/fabrics/" + id + "/material");
  ASSERT_EQ(m.status, 200) << m.body;
  EXPECT_EQ(m.header("fabric-version"), "1");
  const json j = json::parse(m.body);
  // B warp 0.1 gf·cm²/cm, W 15 mg/cm²: the conversions of catalog/kes_to_material.h
  EXPECT_NEAR(j["bend"]["warp"].get<double>(), 0.1 * 9.80665e-5, 1e-15);
  EXPECT_NEAR(j["density"].get<double>(), 0.15, 1e-12);
  EXPECT_EQ(Get("/api/v1/fabrics/" + id + "/material?version=2").status, 404);
  EXPECT_EQ(Get("/api/v1/fabrics/" + id + "/material?version=x").status, 400);
}

TEST_F(ServerTest, TwoWritersAtOnceBothLand) {
  const std::string id = CreateFabric();
  auto writer = [&](const std::string& role, int* created) {
    for (int i = 0; i < 15; ++i) {
      auto r = Send("POST", "/api/v1/fabrics/" + id + "/versions", role, TestFabricUpload(role + std::to_string(i)).dump());
      if (r.status == 201) ++*created;
    }
  };
  int a = 0, b = 0;
  std::thread ta(writer, "designer", &a), tb(writer, "admin", &b);
  ta.join();
  tb.join();
  EXPECT_EQ(a, 15);
  EXPECT_EQ(b, 15);
  auto versions = json::parse(Get("/api/v1/fabrics/" + id + "/versions").body)["items"];
  ASSERT_EQ(versions.size(), 31u);
  for (size_t i = 0; i < versions.size(); ++i) EXPECT_EQ(versions[i]["version"], static_cast<int>(i) + 1);
}

TEST_F(ServerTest, HapticSessionResultUploadsOnce) {
  const std::string id = CreateFabric();
  EXPECT_EQ(Http(server_->port(), "POST", "/api/v1/sessions", json{{"fabric_id", id}, {"kind", "haptic"}}.dump(),
                 {{"Content-Type", "application/json"}})
                .status,
            401);
  auto s = Send("POST", "/api/v1/sessions", "viewer", json{{"fabric_id", id}, {"kind", "haptic"}}.dump());
  ASSERT_EQ(s.status, 201) << s.body;
  const json session = json::parse(s.body);
  EXPECT_EQ(session["fabric"]["version"], 1);  // the exact version, resolved
  EXPECT_TRUE(session["material"].contains("stretch"));
  const std::string url = "/api/v1/sessions/" + session["id"].get<std::string>();
  const json result = {{"fabric", {{"id", id}, {"version", 1}}}, {"origin", "haptic-client"}, {"dt", 0.001},
                       {"fingers", json::array({{{"name", "index"}, {"t", {0.0, 0.001}},
                                                 {"position", {{0, 0, 0.01}, {0, 0, 0.009}}},
                                                 {"force", {{0, 0, 0}, {0, 0, 0.1}}}}})},
                       {"summary", {{"peak_normal_force_N", 0.1}}}};
  // no key, another viewer, a wrong fabric, a schema violation: refused
  EXPECT_EQ(Send("PUT", url + "/result", "viewer", result.dump()).status, 400);
  EXPECT_EQ(Send("PUT", url + "/result", "viewer2", result.dump(), {{"Idempotency-Key", "k1"}}).status, 403);
  json wrong = result;
  wrong["fabric"]["version"] = 2;
  EXPECT_EQ(Send("PUT", url + "/result", "viewer", wrong.dump(), {{"Idempotency-Key", "k1"}}).status, 422);
  json bad = result;
  bad["fingers"][0]["name"] = "pinky";
  EXPECT_EQ(Send("PUT", url + "/result", "viewer", bad.dump(), {{"Idempotency-Key", "k1"}}).status, 422);
  EXPECT_EQ(Send("GET", url + "/result", "reviewer", "").status, 404);
  // the upload, its replay, and a different body under the same key
  EXPECT_EQ(Send("PUT", url + "/result", "viewer", result.dump(), {{"Idempotency-Key", "k1"}}).status, 201);
  EXPECT_EQ(Send("PUT", url + "/result", "viewer", result.dump(), {{"Idempotency-Key", "k1"}}).status, 200);
  json changed = result;
  changed["summary"]["peak_normal_force_N"] = 0.2;
  EXPECT_EQ(Send("PUT", url + "/result", "viewer", changed.dump(), {{"Idempotency-Key", "k1"}}).status, 409);
  EXPECT_EQ(Send("PUT", url + "/result", "viewer", changed.dump(), {{"Idempotency-Key", "k2"}}).status, 409);
  // reviewers read results, other viewers do not
  auto got = Send("GET", url + "/result", "reviewer", "");
  ASSERT_EQ(got.status, 200);
  EXPECT_DOUBLE_EQ(json::parse(got.body)["result"]["summary"]["peak_normal_force_N"].get<double>(), 0.1);
  EXPECT_EQ(Send("GET", url + "/result", "viewer2", "").status, 403);
  EXPECT_EQ(Send("GET", url, "viewer", "").status, 200);
  EXPECT_EQ(json::parse(Send("GET", url, "viewer", "").body)["state"], "done");
  auto listed = Send("GET", "/api/v1/fabrics/" + id + "/results", "reviewer", "");
  ASSERT_EQ(listed.status, 200);
  EXPECT_EQ(json::parse(listed.body)["items"].size(), 1u);
  EXPECT_EQ(Send("GET", "/api/v1/fabrics/" + id + "/results", "viewer", "").status, 403);
}

TEST_F(ServerTest, SessionsOnFabricsWithoutAMaterialAreRefused) {
  auto r = Send("POST", "/api/v1/sessions", "viewer", json{{"fabric_id", "matsudaira2015-a"}, {"kind", "headless"}, {"probe", "press"}}.dump());
  EXPECT_EQ(r.status, 409);
  EXPECT_EQ(Send("POST", "/api/v1/sessions", "viewer", json{{"fabric_id", "nope"}, {"kind", "haptic"}}.dump()).status, 404);
  EXPECT_EQ(Send("POST", "/api/v1/sessions", "viewer", json{{"fabric_id", "x"}, {"kind", "headless"}}.dump()).status, 422);
}

TEST_F(ServerTest, HeadlessSessionRunsTheSolverAndStoresAResult) {
  const std::string id = CreateFabric();
  auto s = Send("POST", "/api/v1/sessions", "viewer", json{{"fabric_id", id}, {"kind", "headless"}, {"probe", "press"}}.dump());
  ASSERT_EQ(s.status, 202) << s.body;
  const std::string url = "/api/v1/sessions/" + json::parse(s.body)["id"].get<std::string>();
  std::string state;
  for (int i = 0; i < 600 && state != "done" && state != "failed"; ++i) {
    state = json::parse(Send("GET", url, "viewer", "").body)["state"];
    if (state != "done") std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_EQ(state, "done");
  auto r = Send("GET", url + "/result", "reviewer", "");
  ASSERT_EQ(r.status, 200);
  const json result = json::parse(r.body)["result"];
  EXPECT_EQ(result["origin"], "headless");
  EXPECT_EQ(result["fabric"]["version"], 1);
  const json& summary = result["summary"];
  // at rest on its pins, the swatch hangs its weight on them and sags below its plane
  EXPECT_NEAR(summary["final_pin_support_N"].get<double>(), summary["weight_N"].get<double>(),
              0.02 * summary["weight_N"].get<double>());
  EXPECT_GT(summary["final_sag_m"].get<double>(), 0.0);
  EXPECT_GT(summary["peak_normal_force_N"].get<double>(), 0.0);  // the fingertip met the cloth
  EXPECT_EQ(summary["rejected_steps"], 0);
  ASSERT_EQ(result["fingers"].size(), 1u);
  EXPECT_EQ(result["fingers"][0]["position"].size(), result["cloth"]["t"].size());
  EXPECT_EQ(result["fingers"][0]["force"].size(), result["cloth"]["t"].size());
}

TEST_F(ServerTest, UnknownRoutesAndMethods) {
  EXPECT_EQ(Get("/api/v1/nothing").status, 404);
  EXPECT_EQ(Http(server_->port(), "DELETE", "/api/v1/fabrics/matsudaira2015-a").status, 405);
  EXPECT_EQ(Http(server_->port(), "PUT", "/api/v1/fabrics", "{}", {{"Content-Type", "application/json"}}).status, 405);
}

TEST_F(ServerTest, CreatorsCancelTheirSessions) {
  const std::string id = CreateFabric();
  auto s = Send("POST", "/api/v1/sessions", "viewer", json{{"fabric_id", id}, {"kind", "haptic"}}.dump());
  ASSERT_EQ(s.status, 201);
  const std::string url = "/api/v1/sessions/" + json::parse(s.body)["id"].get<std::string>();
  EXPECT_EQ(Send("DELETE", url, "viewer2", "").status, 403);
  EXPECT_EQ(Send("GET", url, "viewer2", "").status, 403);
  auto cancelled = Send("DELETE", url, "viewer", "");
  ASSERT_EQ(cancelled.status, 200);
  EXPECT_EQ(json::parse(cancelled.body)["state"], "cancelled");
  EXPECT_EQ(Send("DELETE", url, "viewer", "").status, 409);  // already over
  const json result = {{"fabric", {{"id", id}, {"version", 1}}}, {"origin", "haptic-client"}, {"dt", 0.001},
                       {"fingers", json::array()}, {"summary", json::object()}};
  EXPECT_EQ(Send("PUT", url + "/result", "viewer", result.dump(), {{"Idempotency-Key", "k"}}).status, 409);
  EXPECT_EQ(Send("GET", "/api/v1/sessions/s-nope", "admin", "").status, 404);
}

TEST_F(ServerTest, AWriteThroughAnotherProcessIsSeenAtOnce) {
  EXPECT_EQ(FabricCount(), 15);  // now cached by this server
  auto other = ServerProcess::Start(db_);
  ASSERT_TRUE(other);
  auto r = Http(other->port(), "POST", "/api/v1/fabrics", TestFabricUpload("from the other server").dump(),
                Auth(tokens_["designer"]));
  ASSERT_EQ(r.status, 201);
  EXPECT_EQ(FabricCount(), 16);
  const std::string id = json::parse(r.body)["id"];
  EXPECT_EQ(Get("/api/v1/fabrics/" + id).status, 200);
}

class FullQueueTest : public ServerTest {
 protected:
  std::vector<std::string> ServerArgs() override { return {"--queue-limit", "0"}; }
};

TEST_F(FullQueueTest, HeadlessSessionsBeyondTheQueueAre503) {
  const std::string id = CreateFabric();
  auto r = Send("POST", "/api/v1/sessions", "viewer", json{{"fabric_id", id}, {"kind", "headless"}, {"probe", "stroke"}}.dump());
  EXPECT_EQ(r.status, 503);
  EXPECT_EQ(r.header("retry-after"), "5");
  EXPECT_NE(Get("/metrics").body.find("fabric_headless_jobs_total{outcome=\"rejected\"} 1"), std::string::npos);
}

}  // namespace
}  // namespace fabric::server::testing
