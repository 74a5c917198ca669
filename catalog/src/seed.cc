#include "fabric/catalog/seed.h"

#include <nlohmann/json.hpp>

#include "fabric/catalog/fabric_validation.h"
#include "fabric/catalog/kes_to_material.h"

namespace fabric::catalog {
std::string_view catalog_seed_json();  // embedded by CMake

namespace {

using nlohmann::json;

std::string TextOr(const json& j, const char* key) {
  return j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : std::string();
}

// "95% cotton 5% spandex; construction: rib knit (name only)" -> composition, weave
void SplitFibreWeave(const std::string& text, FabricSpec& spec) {
  const std::string marker = "; construction: ";
  const auto at = text.find(marker);
  if (at == std::string::npos) {
    // "100% cotton, plain weave": the source names the weave after a comma
    const auto comma = text.rfind(", ");
    const std::string tail = comma == std::string::npos ? "" : text.substr(comma + 2);
    if (tail.size() > 6 && tail.compare(tail.size() - 6, 6, " weave") == 0) {
      spec.composition = text.substr(0, comma);
      spec.weave = tail;
      return;
    }
    spec.composition = text;
    return;
  }
  spec.composition = text.substr(0, at);
  spec.weave = text.substr(at + marker.size());
}

// the Matsudaira form: {"warp", "weft", "value", "unit", "note"} per quantity
void ReadStructuredKes(const json& kes, FabricSpec& spec) {
  for (const auto& [key, entry] : kes.items()) {
    const KesQuantityInfo* info = FindKesQuantity(key);
    if (!info || !entry.is_object()) continue;
    KesValue& kv = spec.kes[info->quantity];
    for (Direction d : {Direction::kWarp, Direction::kWeft, Direction::kValue}) {
      const char* name = ToString(d);
      if (entry.contains(name) && entry[name].is_number()) kv.at(d) = entry[name].get<double>();
    }
    kv.origin = Origin::kKesMeasured;
    if (!kv.empty()) kv.note = TextOr(entry, "note");
  }
}

// the flat form: "B_warp_gf_cm2_per_cm": null, ... (the quantity, then warp/weft if any)
void ReadFlatKes(const json& kes, FabricSpec& spec) {
  for (const auto& [key, value] : kes.items()) {
    if (!value.is_number()) continue;  // null: not given by the source
    const auto cut = key.find('_');
    const KesQuantityInfo* info = FindKesQuantity(key.substr(0, cut));
    if (!info) continue;
    Direction d = Direction::kValue;
    if (key.find("_warp") != std::string::npos) d = Direction::kWarp;
    if (key.find("_weft") != std::string::npos) d = Direction::kWeft;
    spec.kes[info->quantity].at(d) = value.get<double>();
  }
}

void ReadWeight(const json& f, FabricSpec& spec) {
  if (!f.contains("weight") || !f["weight"].is_object()) return;
  const json& w = f["weight"];
  if (!w.contains("value") || !w["value"].is_number()) return;
  const double value = w["value"].get<double>();
  const std::string unit = TextOr(w, "unit");
  KesValue& kv = spec.kes[KesQuantity::kW];
  if (unit == "kg/m^2") {
    kv.value = value / kes_units::kMgPerCm2ToKgPerM2;  // to mg/cm²
    kv.origin = Origin::kOtherInstrument;
    kv.note = "areal density " + w["value"].dump() + " kg/m^2 of the source, unit-converted to mg/cm^2";
  } else if (unit == "mg/cm²" || unit == "mg/cm^2") {
    kv.value = value;
    kv.origin = Origin::kKesMeasured;
  }
}

void ReadThickness(const json& f, FabricSpec& spec) {
  if (!f.contains("thickness") || !f["thickness"].is_object()) return;
  const json& t = f["thickness"];
  if (!t.contains("value") || !t["value"].is_number() || TextOr(t, "unit") != "mm") return;
  KesValue& kv = spec.kes[KesQuantity::kT];
  kv.value = t["value"].get<double>();
  kv.origin = Origin::kKesMeasured;
  kv.note = TextOr(t, "note");
}

// a paper that quotes B in SI: kept as a derived KES value (unit conversion only)
void ReadSiBending(const json& f, FabricSpec& spec) {
  if (!f.contains("si") || !f["si"].is_object()) return;
  const json& si = f["si"];
  KesValue& kv = spec.kes[KesQuantity::kB];
  for (auto [key, d] : {std::pair{"bending_warp_N_m2_per_m", Direction::kWarp},
                        std::pair{"bending_weft_N_m2_per_m", Direction::kWeft}}) {
    if (si.contains(key) && si[key].is_number()) {
      kv.at(d) = si[key].get<double>() / kes_units::kGfCm2PerCmToNm;
    }
  }
  if (!kv.empty()) {
    kv.origin = Origin::kDerived;
    kv.note = "converted from the source's SI value (N·m²/m ÷ 9.80665e-5)";
  }
  spec.other_measured["si"] = si;
}

Result<SeedFabric> ReadFabric(const json& f) {
  SeedFabric seed;
  seed.id = TextOr(f, "id");
  if (seed.id.empty()) return Error{"seed fabric without an id"};
  FabricSpec& spec = seed.spec;
  spec.name = TextOr(f, "name");
  SplitFibreWeave(TextOr(f, "fibre_weave"), spec);
  spec.source = TextOr(f, "source");
  spec.verification = TextOr(f, "verification");
  spec.tags.push_back(seed.id.substr(0, seed.id.find('-')));
  if (auto use = TextOr(f, "typical_use"); !use.empty()) spec.tags.push_back("use:" + use);

  const bool kes_measured = f.value("is_kes_measurement", false);
  if (kes_measured) {
    spec.measurement = MeasurementKind::kKesF;
  } else if (f.contains("non_kes_measurement")) {
    spec.measurement = MeasurementKind::kOtherInstrument;
  } else {
    spec.measurement = MeasurementKind::kPaperReference;
  }
  if (f.contains("kes") && f["kes"].is_object()) {
    ReadStructuredKes(f["kes"], spec);
    ReadFlatKes(f["kes"], spec);
  }
  ReadWeight(f, spec);
  ReadThickness(f, spec);
  ReadSiBending(f, spec);
  if (f.contains("other_measured") && f["other_measured"].is_object()) {
    spec.other_measured["reported"] = f["other_measured"];
  }
  if (f.contains("non_kes_measurement")) {
    const json& m = f["non_kes_measurement"];
    BerkeleyMeasurement b;
    b.density_kg_m2 = f["weight"].value("value", 0.0);
    b.bending_raw = m.value("bending_raw", json());
    b.stretching_raw = m.value("stretching_raw", json());
    b.model = TextOr(m, "model");
    b.bending_layout = TextOr(m, "bending_layout");
    b.stretching_layout = TextOr(m, "stretching_layout");
    spec.berkeley = std::move(b);
  }
  if (auto errors = ValidateFabric(spec, Completeness::kAsGiven); !errors.empty()) {
    return Error{"seed fabric " + seed.id + ": " + JoinFieldErrors(errors)};
  }
  return seed;
}

}  // namespace

std::string_view EmbeddedSeedText() { return catalog_seed_json(); }

Result<std::vector<SeedFabric>> ParseSeed(std::string_view text) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    return Error{std::string("seed file: ") + e.what()};
  }
  if (doc.value("schema_version", 0) != 1 || !doc.contains("fabrics") || !doc["fabrics"].is_array()) {
    return Error{"seed file: expected schema_version 1 with a fabrics array"};
  }
  std::vector<SeedFabric> out;
  for (const json& f : doc["fabrics"]) {
    auto seed = ReadFabric(f);
    if (!seed) return Error{seed.error()};
    out.push_back(std::move(seed.value()));
  }
  return out;
}

Outcome<int> SeedMissing(Store& store) {
  auto seeds = ParseSeed(EmbeddedSeedText());
  if (!seeds) return Outcome<int>::Fail(StoreCode::kInvalid, seeds.error());
  int added = 0;
  for (const SeedFabric& seed : *seeds) {
    auto existing = store.GetFabric(seed.id, 1);
    if (existing.ok()) continue;
    if (existing.code != StoreCode::kNotFound) return Outcome<int>::Fail(existing.code, existing.message);
    auto created = store.CreateFabric(seed.spec, "seed", seed.id, true);
    // another server on the same (PostgreSQL) catalogue seeded it in between
    if (created.code == StoreCode::kConflict && store.GetFabric(seed.id, 1).ok()) continue;
    if (!created.ok()) return Outcome<int>::Fail(created.code, created.message);
    ++added;
  }
  return Outcome<int>::Ok(added);
}

}  // namespace fabric::catalog
