// Physical-sense checks of a fabric record. Every refusal names the field ("kes.EMT.warp")
// and says why, so an upload form can point at the offending input.
#pragma once

#include <string>
#include <vector>

#include "fabric/catalog/fabric.h"

namespace fabric::catalog {

struct FieldError {
  std::string field;    // JSON path in the fabric spec, e.g. "kes.B.weft"
  std::string message;  // full sentence naming the value and the rule
};

enum class Completeness {
  kAsGiven,  // seed data: a missing value is allowed (and stays missing)
  kFullKes,  // a designer upload: all 17 values, warp and weft where the instrument gives both
};

// Empty when the record makes physical sense. Checks: finite numbers; positive rigidities,
// energies, thickness and weight; percentages (EMT, RT, RC) in (0, 100]; non-negative
// hysteresis and roughness; and the tensile identity WT = LT · Fm · εm / 2 (Fm = 500 gf/cm)
// to within 25 % when all three are given, which catches swapped or mistyped columns.
std::vector<FieldError> ValidateFabric(const FabricSpec& spec, Completeness completeness);

// "field: message; field: message" for logs and plain-text errors.
std::string JoinFieldErrors(const std::vector<FieldError>& errors);

}  // namespace fabric::catalog
