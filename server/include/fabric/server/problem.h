// Errors as RFC 9457 problem details (application/problem+json), schemas/problem.schema.json.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fabric/catalog/fabric_validation.h"
#include "fabric/server/http.h"

namespace fabric::server {

struct Problem {
  http::status status = http::status::internal_server_error;
  std::string title;   // short, the same for every instance of this kind of problem
  std::string detail;  // this instance
  std::vector<catalog::FieldError> errors;
  std::vector<std::string> unavailable;
};

nlohmann::json ProblemToJson(const Problem& problem);

// A complete response for `req` (version and keep-alive copied).
Response MakeProblemResponse(const Request& req, const Problem& problem);

}  // namespace fabric::server
