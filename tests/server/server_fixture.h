// A running server with one token per role, and a complete KES-F upload body for tests. The
// upload's numbers are test inputs that satisfy the tensile identity, not a real fabric.
#pragma once

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "server_process.h"

namespace fabric::server::testing {

inline nlohmann::json TestFabricUpload(const std::string& name = "test twill") {
  nlohmann::json kes = nlohmann::json::object();
  const std::map<std::string, std::pair<double, double>> directional = {
      {"LT", {0.6, 0.7}},   {"EMT", {4.0, 8.0}},  {"WT", {6.0, 14.0}}, {"RT", {60, 55}},
      {"G", {0.8, 0.9}},    {"2HG", {0.5, 0.6}},  {"2HG5", {1.5, 1.7}}, {"B", {0.1, 0.08}},
      {"2HB", {0.05, 0.04}}, {"MIU", {0.2, 0.21}}, {"MMD", {0.02, 0.025}}, {"SMD", {3, 4}}};
  for (const auto& [k, v] : directional) kes[k] = {{"warp", v.first}, {"weft", v.second}};
  for (const auto& [k, v] : std::map<std::string, double>{{"LC", 0.3}, {"WC", 0.15}, {"RC", 45}, {"T", 0.5}, {"W", 15}}) {
    kes[k] = {{"value", v}};
  }
  return {{"name", name}, {"composition", "65% polyester 35% cotton"}, {"weave", "twill"}, {"kes", kes}};
}

class ServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = dir_.path() + "/catalog.db";
    StartServer();
    for (const char* role : {"viewer", "designer", "reviewer", "admin"}) tokens_[role] = CreateToken(db_, role);
    tokens_["viewer2"] = CreateToken(db_, "viewer");
    ASSERT_EQ(tokens_["designer"].size(), 67u) << "token create failed";
  }
  virtual std::vector<std::string> ServerArgs() { return {}; }
  void StartServer() {
    server_ = ServerProcess::Start(db_, ServerArgs());
    ASSERT_TRUE(server_);
  }
  HttpReply Get(const std::string& target, const std::string& role = "") {
    return Http(server_->port(), "GET", target, "", role.empty() ? std::map<std::string, std::string>{} : Auth(tokens_[role]));
  }
  HttpReply Send(const std::string& method, const std::string& target, const std::string& role,
                 const std::string& body, std::map<std::string, std::string> extra = {}) {
    auto headers = Auth(tokens_[role]);
    for (auto& [k, v] : extra) headers[k] = v;
    return Http(server_->port(), method, target, body, headers);
  }
  // the fabric count as the API reports it
  int FabricCount() {
    auto r = Get("/api/v1/fabrics?limit=1");
    EXPECT_EQ(r.status, 200);
    return nlohmann::json::parse(r.body)["total"].get<int>();
  }
  std::string CreateFabric(const std::string& name = "test twill") {
    auto r = Send("POST", "/api/v1/fabrics", "designer", TestFabricUpload(name).dump());
    EXPECT_EQ(r.status, 201) << r.body;
    return r.status == 201 ? nlohmann::json::parse(r.body)["id"].get<std::string>() : "";
  }

  TempDir dir_;
  std::string db_;
  std::unique_ptr<ServerProcess> server_;
  std::map<std::string, std::string> tokens_;
};

}  // namespace fabric::server::testing
