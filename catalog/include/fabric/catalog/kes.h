// Kawabata Evaluation System (KES-F) values in the units the instruments report.
// Nothing here is converted: KES -> SI lives in kes_to_material.h, in one place.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "fabric/common/result.h"

namespace fabric::catalog {

// Where one value comes from. A value the source does not give stays empty; it never gets
// a "typical" number.
enum class Origin {
  kKesMeasured,      // read from a KES-F instrument (possibly via a published table)
  kDesignerEntered,  // entered by a designer from their own KES-F measurement
  kDerived,          // computed from another measurement (the note says how)
  kOtherInstrument,  // measured, but not with a KES-F instrument
};
const char* ToString(Origin origin);
Result<Origin> OriginFromString(std::string_view name);

// The seventeen KES-F characteristic values (16 of the four instruments plus weight).
enum class KesQuantity {
  kLT, kWT, kRT, kEMT,   // tensile, KES-FB1 (Fm = 500 gf/cm)
  kG, k2HG, k2HG5,       // shear, KES-FB1 (10 gf/cm pretension)
  kB, k2HB,              // pure bending, KES-FB2
  kLC, kWC, kRC,         // compression, KES-FB3
  kMIU, kMMD, kSMD,      // surface, KES-FB4
  kT,                    // thickness at 0.5 gf/cm², mm
  kW,                    // weight (areal density), mg/cm²
};
inline constexpr int kNumKesQuantities = 17;

struct KesQuantityInfo {
  KesQuantity quantity;
  const char* key;   // JSON key and SQL name: "LT", "2HG", ...
  const char* unit;  // instrument unit ("" for dimensionless)
  bool directional;  // the instrument reports warp and weft separately
  const char* meaning;
};
const std::array<KesQuantityInfo, kNumKesQuantities>& KesQuantities();
const KesQuantityInfo& Info(KesQuantity quantity);
const KesQuantityInfo* FindKesQuantity(std::string_view key);  // nullptr when unknown

// Which reading of a quantity: warp, weft, or one undirected value (compression, thickness,
// weight, or a source that gives no warp/weft split).
enum class Direction { kWarp, kWeft, kValue };
const char* ToString(Direction direction);
Result<Direction> DirectionFromString(std::string_view name);

struct KesValue {
  std::optional<double> warp;
  std::optional<double> weft;
  std::optional<double> value;  // undirected
  Origin origin = Origin::kKesMeasured;
  std::string note;  // e.g. "one value per fabric in the source, no warp/weft split"

  bool empty() const { return !warp && !weft && !value; }
  const std::optional<double>& at(Direction d) const;
  std::optional<double>& at(Direction d);
};

struct KesSet {
  std::array<KesValue, kNumKesQuantities> values;
  KesValue& operator[](KesQuantity q) { return values[static_cast<int>(q)]; }
  const KesValue& operator[](KesQuantity q) const { return values[static_cast<int>(q)]; }
};

}  // namespace fabric::catalog
