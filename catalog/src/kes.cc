#include "fabric/catalog/kes.h"

namespace fabric::catalog {

const char* ToString(Origin origin) {
  switch (origin) {
    case Origin::kKesMeasured: return "kes-measured";
    case Origin::kDesignerEntered: return "designer-entered";
    case Origin::kDerived: return "derived";
    case Origin::kOtherInstrument: return "other-instrument";
  }
  return "?";
}

Result<Origin> OriginFromString(std::string_view name) {
  for (Origin o : {Origin::kKesMeasured, Origin::kDesignerEntered, Origin::kDerived,
                   Origin::kOtherInstrument}) {
    if (name == ToString(o)) return o;
  }
  return Error{"unknown origin '" + std::string(name) +
               "' (expected kes-measured, designer-entered, derived or other-instrument)"};
}

const std::array<KesQuantityInfo, kNumKesQuantities>& KesQuantities() {
  using Q = KesQuantity;
  static const std::array<KesQuantityInfo, kNumKesQuantities> kInfo = {{
      {Q::kLT, "LT", "", true, "linearity of the load-extension curve"},
      {Q::kWT, "WT", "gf·cm/cm²", true, "tensile energy per area"},
      {Q::kRT, "RT", "%", true, "tensile resilience"},
      {Q::kEMT, "EMT", "%", true, "extension at Fm = 500 gf/cm"},
      {Q::kG, "G", "gf/(cm·deg)", true, "shear rigidity"},
      {Q::k2HG, "2HG", "gf/cm", true, "shear hysteresis at 0.5 degrees"},
      {Q::k2HG5, "2HG5", "gf/cm", true, "shear hysteresis at 5 degrees"},
      {Q::kB, "B", "gf·cm²/cm", true, "bending rigidity"},
      {Q::k2HB, "2HB", "gf·cm/cm", true, "bending hysteresis"},
      {Q::kLC, "LC", "", false, "linearity of compression"},
      {Q::kWC, "WC", "gf·cm/cm²", false, "compressional energy"},
      {Q::kRC, "RC", "%", false, "compressional resilience"},
      {Q::kMIU, "MIU", "", true, "mean coefficient of friction"},
      {Q::kMMD, "MMD", "", true, "mean deviation of the friction coefficient"},
      {Q::kSMD, "SMD", "µm", true, "geometric roughness"},
      {Q::kT, "T", "mm", false, "thickness at 0.5 gf/cm²"},
      {Q::kW, "W", "mg/cm²", false, "weight per area"},
  }};
  return kInfo;
}

const KesQuantityInfo& Info(KesQuantity quantity) {
  return KesQuantities()[static_cast<int>(quantity)];
}

const KesQuantityInfo* FindKesQuantity(std::string_view key) {
  for (const auto& info : KesQuantities()) {
    if (key == info.key) return &info;
  }
  return nullptr;
}

const char* ToString(Direction direction) {
  switch (direction) {
    case Direction::kWarp: return "warp";
    case Direction::kWeft: return "weft";
    case Direction::kValue: return "value";
  }
  return "?";
}

Result<Direction> DirectionFromString(std::string_view name) {
  for (Direction d : {Direction::kWarp, Direction::kWeft, Direction::kValue}) {
    if (name == ToString(d)) return d;
  }
  return Error{"unknown direction '" + std::string(name) + "' (expected warp, weft or value)"};
}

const std::optional<double>& KesValue::at(Direction d) const {
  return d == Direction::kWarp ? warp : d == Direction::kWeft ? weft : value;
}

std::optional<double>& KesValue::at(Direction d) {
  return d == Direction::kWarp ? warp : d == Direction::kWeft ? weft : value;
}

}  // namespace fabric::catalog
