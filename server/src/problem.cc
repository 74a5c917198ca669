#include "fabric/server/problem.h"

namespace fabric::server {

nlohmann::json ProblemToJson(const Problem& p) {
  nlohmann::json j = {{"type", "about:blank"},
                      {"title", p.title.empty() ? std::string(http::obsolete_reason(p.status)) : p.title},
                      {"status", static_cast<int>(p.status)}};
  if (!p.detail.empty()) j["detail"] = p.detail;
  if (!p.errors.empty()) {
    j["errors"] = nlohmann::json::array();
    for (const auto& e : p.errors) j["errors"].push_back({{"field", e.field}, {"message", e.message}});
  }
  if (!p.unavailable.empty()) j["unavailable"] = p.unavailable;
  return j;
}

Response MakeProblemResponse(const Request& req, const Problem& p) {
  Response res{p.status, req.version()};
  res.set(http::field::content_type, "application/problem+json");
  res.set(http::field::cache_control, "no-store");
  if (p.status == http::status::unauthorized) res.set(http::field::www_authenticate, "Bearer");
  res.keep_alive(req.keep_alive());
  // replace, not throw, on invalid UTF-8 echoed from a request
  res.body() = ProblemToJson(p).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  res.prepare_payload();
  return res;
}

}  // namespace fabric::server
