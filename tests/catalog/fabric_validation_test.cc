#include "fabric/catalog/fabric_validation.h"

#include <gtest/gtest.h>

#include "test_fabrics.h"

namespace fabric::catalog {
namespace {

std::string FirstField(const std::vector<FieldError>& errors) {
  return errors.empty() ? "" : errors.front().field;
}

TEST(ValidateFabric, CompleteRecordPasses) {
  EXPECT_TRUE(ValidateFabric(testing::CompleteKesFabric(), Completeness::kFullKes).empty());
}

TEST(ValidateFabric, NegativeBendingRigidityIsRefusedNamingTheField) {
  auto s = testing::CompleteKesFabric();
  s.kes[KesQuantity::kB].weft = -0.1;
  const auto errors = ValidateFabric(s, Completeness::kFullKes);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].field, "kes.B.weft");
  EXPECT_NE(errors[0].message.find("greater than zero"), std::string::npos);
}

TEST(ValidateFabric, EmtOverOneHundredPercentIsRefused) {
  auto s = testing::CompleteKesFabric();
  s.kes[KesQuantity::kEMT].warp = 120.0;
  s.kes[KesQuantity::kWT].warp = 0.6 * 500 * 1.2 / 2;  // keep the tensile identity
  const auto errors = ValidateFabric(s, Completeness::kFullKes);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].field, "kes.EMT.warp");
  EXPECT_NE(errors[0].message.find("100 %"), std::string::npos);
}

TEST(ValidateFabric, ZeroWeightIsRefused) {
  auto s = testing::CompleteKesFabric();
  s.kes[KesQuantity::kW].value = 0.0;
  EXPECT_EQ(FirstField(ValidateFabric(s, Completeness::kFullKes)), "kes.W.value");
}

TEST(ValidateFabric, NonFiniteValueIsRefused) {
  auto s = testing::CompleteKesFabric();
  s.kes[KesQuantity::kG].warp = std::numeric_limits<double>::infinity();
  EXPECT_EQ(FirstField(ValidateFabric(s, Completeness::kFullKes)), "kes.G.warp");
}

TEST(ValidateFabric, ZeroHysteresisIsAllowedNegativeIsNot) {
  auto s = testing::CompleteKesFabric();
  s.kes[KesQuantity::k2HB].warp = 0.0;
  EXPECT_TRUE(ValidateFabric(s, Completeness::kFullKes).empty());
  s.kes[KesQuantity::k2HB].warp = -0.01;
  EXPECT_EQ(FirstField(ValidateFabric(s, Completeness::kFullKes)), "kes.2HB.warp");
}

TEST(ValidateFabric, InconsistentTensileValuesAreRefused) {
  auto s = testing::CompleteKesFabric();
  s.kes[KesQuantity::kWT].warp = 60.0;  // ten times LT · Fm · εm / 2
  EXPECT_EQ(FirstField(ValidateFabric(s, Completeness::kFullKes)), "kes.WT.warp");
}

TEST(ValidateFabric, UploadNeedsEveryReadingSeedDoesNot) {
  auto s = testing::CompleteKesFabric();
  s.kes[KesQuantity::kSMD].weft.reset();
  EXPECT_EQ(FirstField(ValidateFabric(s, Completeness::kFullKes)), "kes.SMD.weft");
  EXPECT_TRUE(ValidateFabric(s, Completeness::kAsGiven).empty());
}

TEST(ValidateFabric, UndirectedQuantityTakesNoDirection) {
  auto s = testing::CompleteKesFabric();
  s.kes[KesQuantity::kT].warp = 0.5;
  EXPECT_EQ(FirstField(ValidateFabric(s, Completeness::kFullKes)), "kes.T");
}

TEST(ValidateFabric, NameIsRequired) {
  auto s = testing::CompleteKesFabric();
  s.name.clear();
  EXPECT_EQ(FirstField(ValidateFabric(s, Completeness::kAsGiven)), "name");
}

}  // namespace
}  // namespace fabric::catalog
