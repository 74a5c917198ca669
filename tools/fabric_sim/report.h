// The JSON result of `fabric-sim run`: final positions, statistics, energies, reactions.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "fabric/sim/model.h"
#include "fabric/sim/state.h"
#include "run.h"

namespace fabric::tools {

nlohmann::json BuildReport(const std::string& scene_path, const sim::Model& model,
                           const sim::State& state, const RunSummary& summary);

}  // namespace fabric::tools
