// Scene files: JSON validated against schemas/scene.schema.json, read into a sim::SceneSpec.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "fabric/common/result.h"
#include "fabric/sim/scene.h"

namespace fabric::scene {

// Parses, validates against the scene schema and converts. `base_dir` resolves a relative
// OBJ path. Every failure is one message naming the file and the offending field.
Result<sim::SceneSpec> SceneFromJson(const nlohmann::json& j, const std::string& base_dir);
Result<sim::SceneSpec> LoadScene(const std::string& path);
Result<nlohmann::json> ParseJsonText(const std::string& text);

}  // namespace fabric::scene
