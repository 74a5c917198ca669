#include "fabric/scene/scene_json.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fabric/scene/material_json.h"
#include "fabric/schemas/schemas.h"
#include "fabric/schemas/validator.h"

namespace fabric::scene {
namespace {

const schemas::Validator& SceneValidator() {
  // the embedded schema is part of the build: failing to parse it is a programming error
  static const std::shared_ptr<const schemas::Validator> validator = [] {
    auto v = schemas::Validator::FromText(schemas::scene_schema());
    if (!v) throw std::logic_error("embedded scene schema: " + v.error());
    return v.value();
  }();
  return *validator;
}

Eigen::Vector3d Vec3(const nlohmann::json& a) {
  return Eigen::Vector3d(a[0].get<double>(), a[1].get<double>(), a[2].get<double>());
}

}  // namespace

Result<nlohmann::json> ParseJsonText(const std::string& text) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    return Error{std::string("malformed JSON: ") + e.what()};
  }
}

Result<sim::SceneSpec> SceneFromJson(const nlohmann::json& j, const std::string& base_dir) {
  if (Status s = SceneValidator().Validate(j); !s) return Error{s.error()};
  sim::SceneSpec spec;

  // mesh
  const auto& mesh = j["mesh"];
  if (mesh.contains("grid")) {
    const auto& g = mesh["grid"];
    auto grid = sim::MakeGrid(g["size"][0].get<double>(), g["size"][1].get<double>(),
                              g["resolution"][0].get<int>(), g["resolution"][1].get<int>());
    if (!grid) return Error{grid.error()};
    spec.mesh = std::move(grid.value());
  } else {
    std::filesystem::path path = mesh["obj"].get<std::string>();
    if (path.is_relative()) path = std::filesystem::path(base_dir) / path;
    const Eigen::Vector3d warp = mesh.contains("warp") ? Vec3(mesh["warp"]) : Eigen::Vector3d::UnitX();
    auto obj = sim::LoadObj(path.string(), warp);
    if (!obj) return Error{obj.error()};
    spec.mesh = std::move(obj.value());
  }
  if (Status s = sim::ValidateMesh(spec.mesh); !s) return Error{"mesh: " + s.error()};

  // material
  auto material = MaterialFromJson(j["material"]);
  if (!material) return Error{material.error()};
  spec.material = material.value();

  // pins
  if (j.contains("pin")) {
    const auto& pin = j["pin"];
    if (pin.contains("edges")) {
      if (spec.mesh.grid_nx == 0) return Error{"pin.edges needs a grid mesh; pin OBJ vertices by index"};
      for (const auto& name : pin["edges"]) {
        auto edge = sim::GridEdgeFromString(name.get<std::string>());
        if (!edge) return Error{"pin.edges: " + edge.error()};
        for (int v : sim::GridEdgeVertices(spec.mesh, *edge)) spec.pinned.push_back(v);
      }
    }
    if (pin.contains("vertices")) {
      const int nv = static_cast<int>(spec.mesh.positions.size());
      for (const auto& v : pin["vertices"]) {
        const int index = v.get<int>();
        if (index >= nv) {
          return Error{"pin.vertices: vertex " + std::to_string(index) + " does not exist (the mesh has " +
                       std::to_string(nv) + " vertices)"};
        }
        spec.pinned.push_back(index);
      }
    }
    std::sort(spec.pinned.begin(), spec.pinned.end());
    spec.pinned.erase(std::unique(spec.pinned.begin(), spec.pinned.end()), spec.pinned.end());
  }

  if (j.contains("gravity")) spec.gravity = Vec3(j["gravity"]);
  if (j.contains("dt")) spec.dt = j["dt"].get<double>();
  if (j.contains("solver")) {
    const auto& s = j["solver"];
    if (s.contains("tolerance")) spec.solver.tolerance = s["tolerance"].get<double>();
    if (s.contains("velocity_tolerance")) spec.solver.velocity_tolerance = s["velocity_tolerance"].get<double>();
    if (s.contains("max_iterations")) spec.solver.max_iterations = s["max_iterations"].get<int>();
    if (s.contains("warm_start")) spec.solver.warm_start = s["warm_start"].get<bool>();
    if (s.contains("threads")) spec.solver.threads = s["threads"].get<int>();
    if (s.contains("ssor_omega")) spec.solver.ssor_omega = s["ssor_omega"].get<double>();
    if (s.contains("preconditioner")) {
      auto type = sim::PreconditionerFromString(s["preconditioner"].get<std::string>());
      if (!type) return Error{"solver.preconditioner: " + type.error()};
      spec.solver.preconditioner = *type;
    }
    if (s.contains("energy_guard")) spec.solver.energy_guard = s["energy_guard"].get<bool>();
    if (s.contains("rescue_iterations")) spec.solver.rescue_iterations = s["rescue_iterations"].get<int>();
    if (s.contains("single_precision_sweeps")) {
      spec.solver.single_precision_sweeps = s["single_precision_sweeps"].get<bool>();
    }
    if (s.contains("linear_solver")) {
      auto type = sim::LinearSolverFromString(s["linear_solver"].get<std::string>());
      if (!type) return Error{"solver.linear_solver: " + type.error()};
      spec.solver.linear_solver = *type;
    }
  }
  if (j.contains("fingers")) {
    for (const auto& f : j["fingers"]) {
      sim::FingerSpec finger;
      finger.name = f["name"].get<std::string>();
      finger.radius = f["radius"].get<double>();
      for (const auto& key : f["path"]) {
        finger.path.push_back({key[0].get<double>(), Eigen::Vector3d(key[1].get<double>(), key[2].get<double>(),
                                                                     key[3].get<double>())});
      }
      if (f.contains("friction")) {
        finger.friction_static = f["friction"].value("static", 0.0);
        finger.friction_kinetic = f["friction"].value("kinetic", finger.friction_static);
      }
      finger.restitution = f.value("restitution", 0.0);
      finger.grip = f.value("grip", 0.0);
      spec.fingers.push_back(std::move(finger));
    }
  }

  std::string error;
  if (!spec.IsValid(&error)) return Error{error};
  return spec;
}

Result<sim::SceneSpec> LoadScene(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return Error{"cannot read scene file '" + path + "'"};
  std::ostringstream text;
  text << file.rdbuf();
  auto j = ParseJsonText(text.str());
  if (!j) return Error{path + ": " + j.error()};
  const std::string base = std::filesystem::path(path).parent_path().string();
  auto spec = SceneFromJson(*j, base.empty() ? "." : base);
  if (!spec) return Error{path + ": " + spec.error()};
  return spec;
}

}  // namespace fabric::scene
