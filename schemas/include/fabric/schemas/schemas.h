// The project's JSON Schemas (draft-07), embedded at build time from schemas/*.schema.json.
#pragma once
#include <string_view>
namespace fabric::schemas {
std::string_view scene_schema();
std::string_view fabric_schema();           // a designer's KES-F upload
std::string_view session_schema();          // POST /api/v1/sessions
std::string_view session_result_schema();   // a session's result (client upload or headless)
std::string_view problem_schema();          // API errors (application/problem+json)
}  // namespace fabric::schemas
