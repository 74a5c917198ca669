#include "fabric/catalog/fabric_json.h"

namespace fabric::catalog {
namespace {

using nlohmann::json;

json Optional(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

// the string at `key`, "" when absent; fails on a non-string
Result<std::string> Text(const json& j, const char* key) {
  if (!j.contains(key) || j[key].is_null()) return std::string();
  if (!j[key].is_string()) return Error{std::string(key) + " must be a string"};
  return j[key].get<std::string>();
}

Result<std::optional<double>> Number(const json& j, const char* key, const std::string& field) {
  if (!j.contains(key) || j[key].is_null()) return std::optional<double>();
  if (!j[key].is_number()) return Error{field + "." + key + " must be a number or null"};
  return std::optional<double>(j[key].get<double>());
}

// the metadata both forms share
Status ReadMetadata(const json& j, FabricSpec& spec) {
  if (!j.is_object()) return Error{"a fabric spec must be a JSON object"};
  for (auto [key, field] : {std::pair{"name", &spec.name}, std::pair{"composition", &spec.composition},
                            std::pair{"weave", &spec.weave}, std::pair{"supplier", &spec.supplier},
                            std::pair{"source", &spec.source}}) {
    auto text = Text(j, key);
    if (!text) return Error{text.error()};
    *field = *text;
  }
  if (j.contains("swatch_image") && !j["swatch_image"].is_null()) {
    if (!j["swatch_image"].is_string()) return Error{"swatch_image must be a string or null"};
    spec.swatch_image = j["swatch_image"].get<std::string>();
  }
  if (j.contains("tags")) {
    if (!j["tags"].is_array()) return Error{"tags must be an array of strings"};
    for (const auto& t : j["tags"]) {
      if (!t.is_string()) return Error{"tags must be an array of strings"};
      spec.tags.push_back(t.get<std::string>());
    }
  }
  return Status::Ok();
}

Status ReadKesValue(const json& entry, const std::string& field, KesValue& kv, bool upload) {
  if (!entry.is_object()) return Error{field + " must be an object"};
  for (Direction d : {Direction::kWarp, Direction::kWeft, Direction::kValue}) {
    auto v = Number(entry, ToString(d), field);
    if (!v) return Error{v.error()};
    kv.at(d) = *v;
  }
  if (upload) {
    kv.origin = Origin::kDesignerEntered;
    return Status::Ok();
  }
  if (entry.contains("origin") && !entry["origin"].is_null()) {
    if (!entry["origin"].is_string()) return Error{field + ".origin must be a string"};
    auto origin = OriginFromString(entry["origin"].get<std::string>());
    if (!origin) return Error{field + ".origin: " + origin.error()};
    kv.origin = *origin;
  }
  auto note = Text(entry, "note");
  if (!note) return Error{field + "." + note.error()};
  // the served form says "not given by the source" for an empty reading; that is not a note
  if (!kv.empty()) kv.note = *note;
  return Status::Ok();
}

Status ReadKes(const json& j, KesSet& kes, bool upload) {
  if (!j.contains("kes")) return upload ? Status(Error{"kes is required"}) : Status::Ok();
  const json& k = j["kes"];
  if (!k.is_object()) return Error{"kes must be an object"};
  for (const auto& [key, entry] : k.items()) {
    const KesQuantityInfo* info = FindKesQuantity(key);
    if (!info) return Error{"kes." + key + " is not a KES-F quantity"};
    if (Status s = ReadKesValue(entry, "kes." + key, kes[info->quantity], upload); !s) return s;
  }
  return Status::Ok();
}

}  // namespace

const char* ToString(MeasurementKind kind) {
  switch (kind) {
    case MeasurementKind::kKesF: return "kes-f";
    case MeasurementKind::kOtherInstrument: return "other-instrument";
    case MeasurementKind::kPaperReference: return "paper-reference";
  }
  return "?";
}

Result<MeasurementKind> MeasurementKindFromString(std::string_view name) {
  for (auto k : {MeasurementKind::kKesF, MeasurementKind::kOtherInstrument,
                 MeasurementKind::kPaperReference}) {
    if (name == ToString(k)) return k;
  }
  return Error{"unknown measurement kind '" + std::string(name) +
               "' (expected kes-f, other-instrument or paper-reference)"};
}

json FabricSpecToJson(const FabricSpec& spec) {
  json kes = json::object();
  for (const auto& info : KesQuantities()) {
    const KesValue& kv = spec.kes[info.quantity];
    kes[info.key] = {{"warp", Optional(kv.warp)}, {"weft", Optional(kv.weft)},
                     {"value", Optional(kv.value)}, {"unit", info.unit},
                     {"origin", kv.empty() ? json(nullptr) : json(ToString(kv.origin))},
                     {"note", kv.empty() && kv.note.empty() ? "not given by the source" : kv.note}};
  }
  json j = {{"name", spec.name},
            {"composition", spec.composition},
            {"weave", spec.weave},
            {"supplier", spec.supplier},
            {"swatch_image", spec.swatch_image ? json(*spec.swatch_image) : json(nullptr)},
            {"tags", spec.tags},
            {"measurement", ToString(spec.measurement)},
            {"source", spec.source},
            {"verification", spec.verification},
            {"kes", kes},
            {"other_measured", spec.other_measured}};
  if (spec.berkeley) {
    const auto& b = *spec.berkeley;
    j["berkeley"] = {{"density_kg_m2", b.density_kg_m2}, {"bending_raw", b.bending_raw},
                     {"stretching_raw", b.stretching_raw}, {"model", b.model},
                     {"bending_layout", b.bending_layout},
                     {"stretching_layout", b.stretching_layout}};
  }
  return j;
}

json FabricVersionToJson(const FabricVersion& v) {
  json j = {{"id", v.fabric_id}, {"version", v.version}, {"created_at", v.created_at},
            {"uploaded_by", v.uploaded_by}};
  j.update(FabricSpecToJson(v.spec));
  return j;
}

Result<FabricSpec> FabricSpecFromJson(const json& j) {
  FabricSpec spec;
  if (Status s = ReadMetadata(j, spec); !s) return Error{s.error()};
  auto verification = Text(j, "verification");
  if (!verification) return Error{verification.error()};
  spec.verification = *verification;
  if (j.contains("measurement")) {
    if (!j["measurement"].is_string()) return Error{"measurement must be a string"};
    auto kind = MeasurementKindFromString(j["measurement"].get<std::string>());
    if (!kind) return Error{"measurement: " + kind.error()};
    spec.measurement = *kind;
  }
  if (Status s = ReadKes(j, spec.kes, false); !s) return Error{s.error()};
  if (j.contains("other_measured") && j["other_measured"].is_object()) {
    spec.other_measured = j["other_measured"];
  }
  if (j.contains("berkeley") && j["berkeley"].is_object()) {
    const json& b = j["berkeley"];
    BerkeleyMeasurement m;
    if (!b.contains("density_kg_m2") || !b["density_kg_m2"].is_number()) {
      return Error{"berkeley.density_kg_m2 must be a number"};
    }
    m.density_kg_m2 = b["density_kg_m2"].get<double>();
    m.bending_raw = b.value("bending_raw", json());
    m.stretching_raw = b.value("stretching_raw", json());
    m.model = b.value("model", "");
    m.bending_layout = b.value("bending_layout", "");
    m.stretching_layout = b.value("stretching_layout", "");
    spec.berkeley = std::move(m);
  }
  return spec;
}

Result<FabricSpec> FabricSpecFromUpload(const json& j) {
  FabricSpec spec;
  if (Status s = ReadMetadata(j, spec); !s) return Error{s.error()};
  spec.measurement = MeasurementKind::kKesF;
  spec.verification = "designer-upload";
  if (Status s = ReadKes(j, spec.kes, true); !s) return Error{s.error()};
  return spec;
}

}  // namespace fabric::catalog
