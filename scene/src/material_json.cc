#include "fabric/scene/material_json.h"

namespace fabric::scene {
namespace {

Result<double> Number(const nlohmann::json& j, const char* parent, const char* key) {
  const std::string name = std::string(parent) + "." + key;
  if (!j.contains(key)) return Error{name + " is missing"};
  if (!j.at(key).is_number()) return Error{name + " must be a number"};
  return j.at(key).get<double>();
}

}  // namespace

nlohmann::json MaterialToJson(const sim::Material& m) {
  nlohmann::json j = {
      {"density", m.density},
      {"stretch",
       {{"warp", m.stretch.warp}, {"weft", m.stretch.weft}, {"shear", m.stretch.shear},
        {"poisson", m.stretch.poisson}}},
      {"damping", {{"stretch", m.damping.stretch}, {"bend", m.damping.bend}}}};
  if (m.bend) j["bend"] = {{"warp", m.bend->warp}, {"weft", m.bend->weft}};
  return j;
}

Result<sim::Material> MaterialFromJson(const nlohmann::json& j) {
  if (!j.is_object()) return Error{"material must be an object"};
  sim::Material m;
  auto density = Number(j, "material", "density");
  if (!density) return Error{density.error()};
  m.density = *density;
  if (!j.contains("stretch") || !j["stretch"].is_object()) return Error{"material.stretch is missing"};
  const auto& s = j["stretch"];
  for (auto [key, field] : {std::pair{"warp", &m.stretch.warp}, std::pair{"weft", &m.stretch.weft},
                            std::pair{"shear", &m.stretch.shear}}) {
    auto v = Number(s, "material.stretch", key);
    if (!v) return Error{v.error()};
    *field = *v;
  }
  if (s.contains("poisson")) {
    auto v = Number(s, "material.stretch", "poisson");
    if (!v) return Error{v.error()};
    m.stretch.poisson = *v;
  }
  if (j.contains("bend")) {
    const auto& b = j["bend"];
    if (!b.is_object()) return Error{"material.bend must be an object"};
    sim::BendingRigidity r;
    auto w = Number(b, "material.bend", "warp");
    if (!w) return Error{w.error()};
    auto f = Number(b, "material.bend", "weft");
    if (!f) return Error{f.error()};
    r.warp = *w;
    r.weft = *f;
    m.bend = r;
  }
  if (j.contains("damping")) {
    const auto& d = j["damping"];
    if (!d.is_object()) return Error{"material.damping must be an object"};
    for (auto [key, field] : {std::pair{"stretch", &m.damping.stretch}, std::pair{"bend", &m.damping.bend}}) {
      if (!d.contains(key)) continue;
      auto v = Number(d, "material.damping", key);
      if (!v) return Error{v.error()};
      *field = *v;
    }
  }
  std::string error;
  if (!m.IsValid(&error)) return Error{error};
  return m;
}

}  // namespace fabric::scene
