// Scenes for the client tests: a small pinned grid (fast) and the paper's figure-8 scene.
#pragma once

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "fabric/scene/scene_json.h"
#include "fabric/sim/scene.h"

namespace fabric::client::testing {

// A `size` x `size` m grid of n x n vertices in z = 0, pinned at x- and y-, with gravity.
inline sim::SceneSpec SmallScene(int n = 8, double size = 0.1) {
  nlohmann::json j = {
      {"mesh", {{"grid", {{"size", {size, size}}, {"resolution", {n, n}}}}}},
      {"material",
       {{"density", 0.2}, {"stretch", {{"warp", 500.0}, {"weft", 500.0}, {"shear", 50.0}}}}},
      {"pin", {{"edges", {"x-", "y-"}}}},
      {"dt", 0.001},
      {"solver", {{"tolerance", 1e-4}, {"max_iterations", 200}}}};
  auto spec = scene::SceneFromJson(j, ".");
  EXPECT_TRUE(spec.ok()) << (spec.ok() ? "" : spec.error());
  return spec.value();
}

inline std::string Figure8ScenePath() {
  return std::string(FABRIC_SOURCE_DIR) + "/examples/figure8-press.json";
}

}  // namespace fabric::client::testing
