#include "fabric/catalog/fabric_validation.h"

#include <cmath>
#include <sstream>

namespace fabric::catalog {
namespace {

// the physical range of one quantity, in instrument units
struct Rule {
  bool strictly_positive;  // > 0 (rigidities, energies, thickness, weight)
  bool percentage;         // at most 100 %
};

Rule RuleFor(KesQuantity q) {
  using Q = KesQuantity;
  switch (q) {
    case Q::k2HG:
    case Q::k2HG5:
    case Q::k2HB:
    case Q::kMMD:
    case Q::kSMD:
      return {false, false};  // hysteresis and roughness may be zero
    case Q::kRT:
    case Q::kEMT:
    case Q::kRC:
      return {true, true};
    default:
      return {true, false};
  }
}

std::string Format(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void CheckNumber(const KesQuantityInfo& info, Direction d, double v,
                 std::vector<FieldError>& errors) {
  const std::string field = std::string("kes.") + info.key + "." + ToString(d);
  const std::string unit = *info.unit ? std::string(" ") + info.unit : "";
  const Rule rule = RuleFor(info.quantity);
  if (!std::isfinite(v)) {
    errors.push_back({field, field + " must be a finite number"});
  } else if (rule.strictly_positive && v <= 0.0) {
    errors.push_back({field, field + " = " + Format(v) + unit + ": the " + info.meaning +
                                 " must be greater than zero"});
  } else if (!rule.strictly_positive && v < 0.0) {
    errors.push_back({field, field + " = " + Format(v) + unit + ": the " + info.meaning +
                                 " cannot be negative"});
  } else if (rule.percentage && v > 100.0) {
    errors.push_back({field, field + " = " + Format(v) + unit + ": the " + info.meaning +
                                 " is a percentage and cannot exceed 100 %"});
  }
}

// WT is by definition LT times the area under the straight line to (εm, Fm)
void CheckTensileIdentity(const KesSet& kes, Direction d, std::vector<FieldError>& errors) {
  const auto& lt = kes[KesQuantity::kLT].at(d);
  const auto& wt = kes[KesQuantity::kWT].at(d);
  const auto& emt = kes[KesQuantity::kEMT].at(d);
  if (!lt || !wt || !emt || !(*lt > 0 && *wt > 0 && *emt > 0)) return;
  constexpr double kFmGfPerCm = 500.0;
  const double expected = *lt * kFmGfPerCm * (*emt / 100.0) / 2.0;  // gf·cm/cm²
  if (std::abs(*wt - expected) > 0.25 * expected) {
    const std::string field = std::string("kes.WT.") + ToString(d);
    errors.push_back({field, field + " = " + Format(*wt) + " gf·cm/cm² disagrees with LT · Fm · EMT / 2 = " +
                                 Format(expected) +
                                 " gf·cm/cm² (KES-FB1 at Fm = 500 gf/cm); check LT, WT and EMT"});
  }
}

void CheckText(const std::string& field, const std::string& value, bool required, size_t max_len,
               std::vector<FieldError>& errors) {
  if (required && value.empty()) errors.push_back({field, field + " is required"});
  if (value.size() > max_len) {
    errors.push_back({field, field + " is longer than " + std::to_string(max_len) + " characters"});
  }
}

}  // namespace

std::vector<FieldError> ValidateFabric(const FabricSpec& spec, Completeness completeness) {
  std::vector<FieldError> errors;
  const bool full = completeness == Completeness::kFullKes;
  CheckText("name", spec.name, true, 200, errors);
  CheckText("composition", spec.composition, full, 200, errors);
  CheckText("weave", spec.weave, full, 100, errors);
  CheckText("supplier", spec.supplier, false, 200, errors);
  if (spec.tags.size() > 32) errors.push_back({"tags", "tags: at most 32 tags"});
  for (const auto& tag : spec.tags) CheckText("tags", tag, true, 64, errors);

  for (const auto& info : KesQuantities()) {
    const KesValue& kv = spec.kes[info.quantity];
    for (Direction d : {Direction::kWarp, Direction::kWeft, Direction::kValue}) {
      if (const auto& v = kv.at(d)) CheckNumber(info, d, *v, errors);
    }
    if (!info.directional && (kv.warp || kv.weft)) {
      errors.push_back({std::string("kes.") + info.key,
                        std::string("kes.") + info.key +
                            " is one undirected value: give 'value', not warp/weft"});
    }
    if (!full) continue;
    // a designer upload is a full KES-F characterisation
    if (info.directional) {
      for (Direction d : {Direction::kWarp, Direction::kWeft}) {
        if (!kv.at(d)) {
          const std::string field = std::string("kes.") + info.key + "." + ToString(d);
          errors.push_back({field, field + " is required (" + info.meaning + ", " +
                                       (*info.unit ? info.unit : "dimensionless") + ")"});
        }
      }
    } else if (!kv.value) {
      const std::string field = std::string("kes.") + info.key + ".value";
      errors.push_back({field, field + " is required (" + info.meaning + ")"});
    }
  }
  CheckTensileIdentity(spec.kes, Direction::kWarp, errors);
  CheckTensileIdentity(spec.kes, Direction::kWeft, errors);
  return errors;
}

std::string JoinFieldErrors(const std::vector<FieldError>& errors) {
  std::string out;
  for (const auto& e : errors) {
    if (!out.empty()) out += "; ";
    out += e.message;
  }
  return out;
}

}  // namespace fabric::catalog
