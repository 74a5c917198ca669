// fabric-sim renumber: an OBJ mesh's vertices numbered in rows along the warp (sim::RowOrder),
// and the hint `run` and `check` print where a scene's mesh is numbered far from that.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "fabric/sim/mesh.h"

namespace fabric::tools {

// `fabric-sim renumber IN.obj OUT.obj [--warp X,Y,Z] [--map MAP.json]` (args after the command);
// returns the exit status
int Renumber(const std::vector<std::string>& args);

// A line for the user where an OBJ mesh's bandwidth (sim::Bandwidth) is over twice what the row
// order would give, else nothing (nothing for a grid, which is in rows already)
std::optional<std::string> NumberingHint(const sim::TriangleMesh& mesh);

}  // namespace fabric::tools
