// The solver material as JSON: the "material" object of a scene file, which is also what the
// catalogue serves at /api/v1/fabrics/{id}/material. SI units throughout.
#pragma once

#include <nlohmann/json.hpp>

#include "fabric/common/result.h"
#include "fabric/sim/material.h"

namespace fabric::scene {

nlohmann::json MaterialToJson(const sim::Material& material);

// Reads a material object (already schema-valid or not: every field is checked) and then
// checks it for physical sense (sim::Material::IsValid).
Result<sim::Material> MaterialFromJson(const nlohmann::json& j);

}  // namespace fabric::scene
