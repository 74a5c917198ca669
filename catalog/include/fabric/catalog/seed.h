// The seed catalogue shipped inside the binary (catalog/data/kes-fabrics.json, see its README).
#pragma once

#include <string_view>
#include <vector>

#include "fabric/catalog/fabric.h"
#include "fabric/catalog/store.h"
#include "fabric/common/result.h"

namespace fabric::catalog {

struct SeedFabric {
  std::string id;
  FabricSpec spec;
};

// Reads the shared reference format (schema_version 1) into fabric specs.
Result<std::vector<SeedFabric>> ParseSeed(std::string_view text);

// The embedded seed file.
std::string_view EmbeddedSeedText();

// Inserts every seed fabric whose id the store does not hold yet; returns how many. Safe when
// several servers seed one catalogue at once: a seed another one inserted first is skipped.
Outcome<int> SeedMissing(Store& store);

}  // namespace fabric::catalog
