// The HTTP API as a pure function of the request: Route(request) -> response, with no socket
// in sight, so every resource is unit-testable directly (Beast's example shape). The
// listener and sessions in http_server.h only move bytes.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>

#include "fabric/catalog/kes_to_material.h"
#include "fabric/catalog/store.h"
#include "fabric/server/http.h"
#include "fabric/server/job_pool.h"
#include "fabric/server/metrics.h"

namespace fabric::server {

struct ApiConfig {
  bool public_portfolio = true;      // false: every read needs a token
  std::filesystem::path web_root;    // static files; empty: none
  std::size_t body_limit = 1 << 20;  // bytes, also enforced by the HTTP session
  catalog::MappingOptions mapping;   // KES -> SI modelling choices
};

class Api {
 public:
  Api(catalog::Store& store, JobPool& jobs, Metrics& metrics, ApiConfig config);
  ~Api();

  // The response to one request. `route` (optional) receives the route template for metrics.
  Response Route(const Request& req, std::string* route = nullptr);
  // Route plus metrics.
  Response Handle(const Request& req);

  const ApiConfig& config() const { return config_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  ApiConfig config_;
  Metrics& metrics_;
};

}  // namespace fabric::server
