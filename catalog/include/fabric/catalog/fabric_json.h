// Fabric records as JSON: the designer's upload form (schemas/fabric.schema.json) and the
// full stored/served form, which adds per-value units, origins and notes and keeps every
// missing value as an explicit null.
#pragma once

#include <nlohmann/json.hpp>

#include "fabric/catalog/fabric.h"
#include "fabric/common/result.h"

namespace fabric::catalog {

// The served form of a spec: every KES quantity present, missing readings as null.
nlohmann::json FabricSpecToJson(const FabricSpec& spec);

// {"id", "version", "created_at", "uploaded_by", ...spec}
nlohmann::json FabricVersionToJson(const FabricVersion& version);

// Reads the served form back (the database keeps this form). Fails naming the field.
Result<FabricSpec> FabricSpecFromJson(const nlohmann::json& j);

// Reads a designer's upload: KES values as {"warp", "weft"} or {"value"} in instrument
// units. Every value is marked designer-entered and the record KES-F. Checks types, not
// physical sense (that is ValidateFabric).
Result<FabricSpec> FabricSpecFromUpload(const nlohmann::json& j);

}  // namespace fabric::catalog
