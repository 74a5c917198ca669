#include "renumber.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

namespace fabric::tools {
namespace {

int Fail(const std::string& message) {
  std::cerr << "fabric-sim renumber: " << message << "\n(see fabric-sim --help)\n";
  return 2;
}

bool ParseVector(const std::string& text, Eigen::Vector3d& out) {
  std::istringstream in(text);
  char comma1 = 0, comma2 = 0;
  return (in >> out.x() >> comma1 >> out.y() >> comma2 >> out.z()) && comma1 == ',' && comma2 == ',' &&
         in.peek() == EOF && out.allFinite() && out.norm() > 0.0;
}

// Writes text to path through a temporary file beside it, so that a failed write leaves
// nothing half-written there
bool WriteWhole(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".partial";
  {
    std::ofstream out(temporary, std::ios::binary);
    out << text;
    if (!(out.flush())) {
      std::filesystem::remove(temporary);
      return false;
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) std::filesystem::remove(temporary);
  return !error;
}

}  // namespace

int Renumber(const std::vector<std::string>& args) {
  if (args.size() < 2 || args[0].rfind("--", 0) == 0 || args[1].rfind("--", 0) == 0) {
    return Fail("needs IN.obj and OUT.obj");
  }
  const std::string in = args[0], out = args[1];
  Eigen::Vector3d warp = Eigen::Vector3d::UnitX();
  std::string map;
  for (std::size_t k = 2; k < args.size(); ++k) {
    if (args[k] == "--warp" && k + 1 < args.size()) {
      if (!ParseVector(args[++k], warp)) return Fail("--warp needs a non-zero direction X,Y,Z");
    } else if (args[k] == "--map" && k + 1 < args.size()) {
      map = args[++k];
    } else {
      return Fail("unknown option '" + args[k] + "'");
    }
  }
  auto mesh = sim::LoadObj(in, warp);
  if (!mesh) return Fail(mesh.error());
  if (Status valid = sim::ValidateMesh(*mesh); !valid) return Fail(in + ": " + valid.error());
  const std::vector<int> order = sim::RowOrder(*mesh);
  const sim::TriangleMesh renumbered = sim::Renumbered(*mesh, order);
  if (!WriteWhole(out, "# " + in + " renumbered in rows along the warp by fabric-sim renumber\n" +
                           sim::ToObj(renumbered))) {
    return Fail("cannot write '" + out + "'");
  }
  if (!map.empty()) {
    std::vector<int> new_of_old(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) new_of_old[order[k]] = static_cast<int>(k);
    const nlohmann::json j = {{"old_of_new", order}, {"new_of_old", new_of_old}};
    if (!WriteWhole(map, j.dump() + "\n")) return Fail("cannot write '" + map + "'");
  }
  std::printf("renumbered %zu vertices in rows along the warp: bandwidth %d -> %d; wrote %s%s%s\n",
              order.size(), sim::Bandwidth(*mesh), sim::Bandwidth(renumbered), out.c_str(),
              map.empty() ? "" : " and ", map.c_str());
  return 0;
}

std::optional<std::string> NumberingHint(const sim::TriangleMesh& mesh) {
  if (mesh.grid_nx > 0) return std::nullopt;  // MakeGrid numbers its grid in rows already
  const int now = sim::Bandwidth(mesh);
  const int rows = sim::Bandwidth(sim::Renumbered(mesh, sim::RowOrder(mesh)));
  if (now <= 2 * rows) return std::nullopt;
  return "note: the mesh's vertex numbering reaches " + std::to_string(now) +
         " vertices across a triangle; numbered in rows along the warp it would reach " + std::to_string(rows) +
         ", which the solver steps faster (a random numbering of the 32 x 32 figure-8 cloth took about 1.4 times "
         "as long): `fabric-sim renumber IN.obj OUT.obj --map MAP.json` writes it so";
}

}  // namespace fabric::tools
