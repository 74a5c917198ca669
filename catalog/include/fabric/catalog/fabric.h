// A catalogue fabric: its KES-F values (or another instrument's measurement, kept as it is)
// plus metadata. Versions are immutable: an edit makes a new FabricVersion.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fabric/catalog/kes.h"
#include "fabric/common/result.h"

namespace fabric::catalog {

// What kind of measurement the record as a whole is.
enum class MeasurementKind {
  kKesF,             // KES-F values (a designer's upload is always this)
  kOtherInstrument,  // e.g. the Berkeley garment library (Wang, O'Brien, Ramamoorthi 2011)
  kPaperReference,   // a value quoted in a paper without the full measurement
};
const char* ToString(MeasurementKind kind);
Result<MeasurementKind> MeasurementKindFromString(std::string_view name);

// The data-driven elastic model of Wang, O'Brien, Ramamoorthi 2011 in ARCSim's material-file
// layout, kept verbatim. Its units are not verified (shared reference README), so only the
// areal density is converted; see berkeley_material.h.
struct BerkeleyMeasurement {
  double density_kg_m2 = 0.0;         // ARCSim 'density': mass per rest area, kg/m²
  nlohmann::json bending_raw;          // 3 x 5, as read
  nlohmann::json stretching_raw;       // 6 x 4, as read
  std::string model;                   // the source's description of the model
  std::string bending_layout;          // the source's description of the layout
  std::string stretching_layout;
};

struct FabricSpec {
  std::string name;
  std::string composition;  // fibre content, e.g. "100% cotton"
  std::string weave;        // construction, e.g. "plain", "twill", "rib knit"
  std::string supplier;
  std::optional<std::string> swatch_image;  // URL or web/ path of a swatch picture
  std::vector<std::string> tags;
  MeasurementKind measurement = MeasurementKind::kKesF;
  std::string source;        // citation for the record
  std::string verification;  // e.g. "designer-upload", "secondary-transcription"
  KesSet kes;
  std::optional<BerkeleyMeasurement> berkeley;
  nlohmann::json other_measured = nlohmann::json::object();  // kept verbatim, not mapped
};

struct FabricVersion {
  std::string fabric_id;
  int version = 0;          // 1, 2, ...; never reused
  std::string created_at;   // UTC, ISO 8601
  std::string uploaded_by;  // token label or "seed"
  FabricSpec spec;
};

}  // namespace fabric::catalog
