#include "fabric/scene/scene_json.h"

#include <gtest/gtest.h>

#include "fabric/scene/material_json.h"

namespace fabric::scene {
namespace {

nlohmann::json Example() {
  return nlohmann::json::parse(R"({
    "mesh": {"grid": {"size": [0.20, 0.20], "resolution": [8, 6]}},
    "material": {"density": 0.2,
                 "stretch": {"warp": 500.0, "weft": 400.0, "shear": 40.0, "poisson": 0.3},
                 "bend": {"warp": 1.5e-5, "weft": 1.2e-5},
                 "damping": {"stretch": 0.0, "bend": 0.0}},
    "pin": {"edges": ["y+"], "vertices": [0, 1]},
    "gravity": [0, 0, -9.81],
    "dt": 0.001,
    "solver": {"tolerance": 1e-6, "max_iterations": 100}
  })");
}

TEST(SceneJson, ReadsTheDocumentedExample) {
  auto spec = SceneFromJson(Example(), ".");
  ASSERT_TRUE(spec.ok()) << spec.error();
  EXPECT_EQ(spec->mesh.positions.size(), 48u);
  EXPECT_EQ(spec->pinned.size(), 8u + 2u);
  EXPECT_DOUBLE_EQ(spec->material.stretch.weft, 400.0);
  ASSERT_TRUE(spec->material.bend.has_value());
  EXPECT_DOUBLE_EQ(spec->material.bend->weft, 1.2e-5);
  EXPECT_EQ(spec->solver.max_iterations, 100);
}

TEST(SceneJson, ReadsTheEnergyGuardOptions) {
  auto j = Example();
  auto spec = SceneFromJson(j, ".");
  ASSERT_TRUE(spec.ok()) << spec.error();
  EXPECT_TRUE(spec->solver.energy_guard);  // on unless the scene says otherwise
  j["solver"]["energy_guard"] = false;
  j["solver"]["rescue_iterations"] = 250;
  spec = SceneFromJson(j, ".");
  ASSERT_TRUE(spec.ok()) << spec.error();
  EXPECT_FALSE(spec->solver.energy_guard);
  EXPECT_EQ(spec->solver.rescue_iterations, 250);
  j["solver"]["rescue_iterations"] = -1;
  EXPECT_FALSE(SceneFromJson(j, ".").ok());
}

void ExpectError(nlohmann::json j, const std::string& fragment) {
  auto spec = SceneFromJson(j, ".");
  ASSERT_FALSE(spec.ok()) << "accepted: " << j.dump();
  EXPECT_NE(spec.error().find(fragment), std::string::npos) << spec.error();
}

TEST(SceneJson, RejectsSchemaViolationsWithThePointer) {
  auto j = Example();
  j["material"]["density"] = -0.2;
  ExpectError(j, "/material/density");
  j = Example();
  j["material"]["stretch"].erase("warp");
  ExpectError(j, "warp");
  j = Example();
  j["dt"] = "fast";
  ExpectError(j, "/dt");
  j = Example();
  j["pin"]["edges"] = {"z+"};
  ExpectError(j, "/pin/edges");
  j = Example();
  j["unknown_key"] = 1;
  ExpectError(j, "schema violation");
  j = Example();
  j["mesh"]["grid"]["resolution"] = {1, 5};
  ExpectError(j, "/mesh");
}

TEST(SceneJson, RejectsNonPhysicalValuesTheSchemaCannotSee) {
  auto j = Example();
  j["material"]["stretch"]["poisson"] = 0.99;
  j["material"]["stretch"]["weft"] = 5000.0;  // nu12² Y2/Y1 > 1: C is not positive definite
  ExpectError(j, "poisson");
  j = Example();
  j["pin"]["vertices"] = {4800};
  ExpectError(j, "does not exist");
}

TEST(SceneJson, ReportsMalformedJsonAndMissingFiles) {
  EXPECT_FALSE(ParseJsonText("{\"mesh\": ").ok());
  auto missing = LoadScene("/nonexistent/scene.json");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().find("cannot read"), std::string::npos);
  auto j = Example();
  j["mesh"] = {{"obj", "missing.obj"}};
  ExpectError(j, "missing.obj");
}

TEST(MaterialJson, RoundTrips) {
  auto spec = SceneFromJson(Example(), ".");
  ASSERT_TRUE(spec.ok());
  auto back = MaterialFromJson(MaterialToJson(spec->material));
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(MaterialToJson(*back), MaterialToJson(spec->material));
}

}  // namespace
}  // namespace fabric::scene
