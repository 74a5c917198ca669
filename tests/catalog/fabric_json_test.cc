#include "fabric/catalog/fabric_json.h"

#include <gtest/gtest.h>

#include "test_fabrics.h"

namespace fabric::catalog {
namespace {

TEST(FabricJson, RoundTripKeepsEveryValueOriginAndNote) {
  auto spec = testing::CompleteKesFabric();
  spec.kes[KesQuantity::kMMD].warp.reset();
  spec.kes[KesQuantity::kB].note = "measured twice";
  spec.swatch_image = "/swatches/a.png";
  const auto j = FabricSpecToJson(spec);
  EXPECT_TRUE(j["kes"]["MMD"]["warp"].is_null());
  EXPECT_EQ(j["kes"]["B"]["unit"], "gf·cm²/cm");
  auto back = FabricSpecFromJson(j);
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(FabricSpecToJson(*back), j);
  EXPECT_EQ(back->kes[KesQuantity::kB].origin, Origin::kDesignerEntered);
  EXPECT_FALSE(back->kes[KesQuantity::kMMD].warp);
}

TEST(FabricJson, UploadMarksValuesDesignerEnteredAndKesF) {
  const nlohmann::json upload = {{"name", "x"}, {"composition", "wool"}, {"weave", "twill"},
                                 {"kes", {{"B", {{"warp", 0.1}, {"weft", 0.09}}}, {"W", {{"value", 20.0}}}}}};
  auto spec = FabricSpecFromUpload(upload);
  ASSERT_TRUE(spec) << spec.error();
  EXPECT_EQ(spec->measurement, MeasurementKind::kKesF);
  EXPECT_EQ(spec->kes[KesQuantity::kB].origin, Origin::kDesignerEntered);
  EXPECT_DOUBLE_EQ(*spec->kes[KesQuantity::kW].value, 20.0);
}

TEST(FabricJson, UnknownQuantityAndWrongTypesAreNamed) {
  auto a = FabricSpecFromUpload({{"name", "x"}, {"kes", {{"XYZ", {{"value", 1.0}}}}}});
  ASSERT_FALSE(a);
  EXPECT_NE(a.error().find("kes.XYZ"), std::string::npos);
  auto b = FabricSpecFromUpload({{"name", "x"}, {"kes", {{"B", {{"warp", "stiff"}}}}}});
  ASSERT_FALSE(b);
  EXPECT_NE(b.error().find("kes.B.warp"), std::string::npos);
  EXPECT_FALSE(FabricSpecFromUpload(nlohmann::json::array()));
}

}  // namespace
}  // namespace fabric::catalog
