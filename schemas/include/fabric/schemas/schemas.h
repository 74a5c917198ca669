// The project's JSON Schemas (draft-07), embedded at build time from schemas/*.schema.json.
#pragma once
#include <string_view>
namespace fabric::schemas {
std::string_view scene_schema();
}  // namespace fabric::schemas
