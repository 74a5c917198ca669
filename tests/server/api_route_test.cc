// Api::Route called directly, without sockets (Beast's example shape): the routing, status
// codes and headers of the API are plain function results here.
#include "fabric/server/api.h"

#include <unistd.h>

#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "fabric/catalog/seed.h"
#include "fabric/catalog/sqlite_store.h"
#include "fabric/server/auth.h"

namespace fabric::server {
namespace {

class ApiRoute : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("fabric-api-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    auto store = catalog::OpenSqliteStore((dir_ / "db").string());
    ASSERT_TRUE(store) << store.error();
    store_ = std::move(store.value());
    ASSERT_TRUE(catalog::SeedMissing(*store_).ok());
    designer_ = *CreateToken(*store_, Role::kDesigner, "d");
    viewer_ = *CreateToken(*store_, Role::kViewer, "v");
    api_ = std::make_unique<Api>(*store_, jobs_, metrics_, ApiConfig{});
  }
  void TearDown() override {
    api_.reset();
    jobs_.Shutdown();
    store_.reset();
    std::filesystem::remove_all(dir_);
  }
  Response Call(http::verb verb, const std::string& target, const std::string& token = "", const std::string& body = "") {
    Request req{verb, target, 11};
    if (!token.empty()) req.set(http::field::authorization, "Bearer " + token);
    if (!body.empty()) {
      req.set(http::field::content_type, "application/json");
      req.body() = body;
      req.prepare_payload();
    }
    return api_->Route(req);
  }

  std::filesystem::path dir_;
  std::unique_ptr<catalog::Store> store_;
  JobPool jobs_{1, 2, std::chrono::seconds(30)};
  Metrics metrics_;
  std::unique_ptr<Api> api_;
  std::string designer_, viewer_;
};

TEST_F(ApiRoute, ReadsCarryETagsAndHonourIfNoneMatch) {
  Response first = Call(http::verb::get, "/api/v1/fabrics/matsudaira2015-c");
  ASSERT_EQ(first.result(), http::status::ok);
  const std::string etag(first[http::field::etag]);
  ASSERT_FALSE(etag.empty());
  Request again{http::verb::get, "/api/v1/fabrics/matsudaira2015-c", 11};
  again.set(http::field::if_none_match, "\"other\", " + etag);
  Response second = api_->Route(again);
  EXPECT_EQ(second.result(), http::status::not_modified);
  EXPECT_TRUE(second.body().empty());
}

TEST_F(ApiRoute, ErrorsAreProblemJson) {
  Response r = Call(http::verb::get, "/api/v1/fabrics/nope");
  EXPECT_EQ(r.result(), http::status::not_found);
  EXPECT_EQ(r[http::field::content_type], "application/problem+json");
  const auto j = nlohmann::json::parse(r.body());
  EXPECT_EQ(j["status"], 404);
  EXPECT_FALSE(j["title"].get<std::string>().empty());
  EXPECT_EQ(Call(http::verb::get, "/../etc/passwd").result(), http::status::bad_request);
  EXPECT_EQ(Call(http::verb::get, "relative").result(), http::status::bad_request);
}

TEST_F(ApiRoute, RolesDecideWrites) {
  const std::string body = R"({"name": "x", "composition": "c", "weave": "w", "kes": {}})";
  EXPECT_EQ(Call(http::verb::post, "/api/v1/fabrics", "", body).result(), http::status::unauthorized);
  EXPECT_EQ(Call(http::verb::post, "/api/v1/fabrics", viewer_, body).result(), http::status::forbidden);
  // a designer gets past auth to the schema, which wants every KES value
  EXPECT_EQ(Call(http::verb::post, "/api/v1/fabrics", designer_, body).result(), http::status::unprocessable_entity);
  EXPECT_EQ(*store_->CountFabrics().value, 15);
}

TEST_F(ApiRoute, RouteTemplatesNameTheResourceForMetrics) {
  std::string route;
  Request req{http::verb::get, "/api/v1/fabrics/matsudaira2015-a/material", 11};
  api_->Route(req, &route);
  EXPECT_EQ(route, "/api/v1/fabrics/{id}/material");
  api_->Handle(req);
  EXPECT_NE(metrics_.Render().find("route=\"/api/v1/fabrics/{id}/material\",code=\"409\""), std::string::npos);
}

TEST_F(ApiRoute, OversizedBodyIsRefusedEvenWithoutTheSessionLimit) {
  const std::string huge(2 << 20, ' ');
  EXPECT_EQ(Call(http::verb::post, "/api/v1/fabrics", designer_, "{" + huge + "}").result(),
            http::status::payload_too_large);
}

}  // namespace
}  // namespace fabric::server
