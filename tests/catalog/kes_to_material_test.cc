#include "fabric/catalog/kes_to_material.h"

#include <cmath>

#include <gtest/gtest.h>

#include "fabric/catalog/berkeley_material.h"
#include "test_fabrics.h"

namespace fabric::catalog {
namespace {

using namespace kes_units;

// every conversion constant against the reference table (../shared/reference/README.md),
// each derived by hand from 1 gf = 9.80665e-3 N
TEST(KesUnits, ConstantsMatchTheReferenceTable) {
  EXPECT_DOUBLE_EQ(kGravity, 9.80665);
  EXPECT_DOUBLE_EQ(kGfToNewton, 9.80665e-3);
  EXPECT_NEAR(kGfCm2PerCmToNm, 9.80665e-5, 1e-18);       // B
  EXPECT_NEAR(kGfCmPerCmToN, 9.80665e-3, 1e-16);         // 2HB
  EXPECT_NEAR(kGfPerCmDegToNPerMRad, 56.188, 5e-4);      // G (0.980665 · 180/π)
  EXPECT_NEAR(kGfPerCmDegToNPerMRad, 0.980665 * 180.0 / M_PI, 1e-12);
  EXPECT_NEAR(kGfPerCmToNPerM, 0.980665, 1e-15);         // 2HG, 2HG5, tensile force
  EXPECT_NEAR(kGfCmPerCm2ToJPerM2, 0.980665, 1e-14);     // WT, WC
  EXPECT_NEAR(kGfPerCm2ToPa, 98.0665, 1e-12);            // compression pressure
  EXPECT_NEAR(kMgPerCm2ToKgPerM2, 0.01, 1e-17);          // W
  EXPECT_DOUBLE_EQ(kMmToM, 1e-3);                        // T
  EXPECT_DOUBLE_EQ(kPercentToFraction, 0.01);            // EMT, RT, RC
  EXPECT_DOUBLE_EQ(kMicrometreToM, 1e-6);                // SMD
  EXPECT_NEAR(kTensileFmGfPerCm * kGfPerCmToNPerM, 490.3, 0.05);  // Fm = 490.3 N/m
  EXPECT_DOUBLE_EQ(kBendingSweepPerM, 250.0);
  EXPECT_NEAR(kShearSweepRad, 0.139626, 1e-6);
}

TEST(KesToMaterial, CompleteRecordMapsEveryField) {
  const auto spec = testing::CompleteKesFabric();
  const MaterialMapping m = KesToMaterial(spec.kes, MappingOptions{});
  ASSERT_TRUE(m.material) << (m.unavailable.empty() ? "" : m.unavailable.front());
  const sim::Material& mat = *m.material;
  EXPECT_NEAR(mat.density, 15.0 * 0.01, 1e-15);
  // energy-equivalent: 2 WT / εm² with WT = 6 gf·cm/cm² = 5.88399 J/m², εm = 0.04
  EXPECT_NEAR(mat.stretch.warp, 2.0 * 6.0 * 0.980665 / (0.04 * 0.04), 1e-9);
  EXPECT_NEAR(mat.stretch.weft, 2.0 * 14.0 * 0.980665 / (0.08 * 0.08), 1e-9);
  // and equal to LT · Fm / εm, the other form of the same stiffness
  EXPECT_NEAR(mat.stretch.warp, 0.6 * 490.3325 / 0.04, 1e-6);
  EXPECT_NEAR(mat.stretch.shear, 0.85 * 0.980665 * 180.0 / M_PI, 1e-9);
  EXPECT_DOUBLE_EQ(mat.stretch.poisson, 0.0);
  ASSERT_TRUE(mat.bend);
  EXPECT_NEAR(mat.bend->warp, 0.10 * 9.80665e-5, 1e-18);
  EXPECT_NEAR(mat.bend->weft, 0.08 * 9.80665e-5, 1e-18);
  // τ = 2 · 2H / (π ω C a)
  const double omega = 2.0 * M_PI;
  const double b_mean = 0.09 * 9.80665e-5;
  EXPECT_NEAR(mat.damping.bend, 2.0 * 0.045 * 9.80665e-3 / (M_PI * omega * b_mean * 250.0), 1e-12);
  EXPECT_NEAR(mat.damping.stretch,
              2.0 * 0.55 * 0.980665 / (M_PI * omega * mat.stretch.shear * 8.0 * M_PI / 180.0), 1e-12);
  EXPECT_TRUE(m.unavailable.empty());
}

TEST(KesToMaterial, SecantStiffnessIsFmOverStrainAndNotBelowEnergyEquivalent) {
  const auto spec = testing::CompleteKesFabric();
  MappingOptions secant;
  secant.tensile = TensileModel::kSecant;
  const auto s = KesToMaterial(spec.kes, secant);
  const auto e = KesToMaterial(spec.kes, MappingOptions{});
  ASSERT_TRUE(s.material && e.material);
  EXPECT_NEAR(s.material->stretch.warp, 490.3325 / 0.04, 1e-6);
  EXPECT_GE(s.material->stretch.warp, e.material->stretch.warp);  // LT <= 1
}

TEST(KesToMaterial, MissingReadingsAreNamedAndNothingIsGuessed) {
  auto spec = testing::CompleteKesFabric();
  spec.kes[KesQuantity::kEMT].weft.reset();
  spec.kes[KesQuantity::kB] = KesValue{};
  spec.kes[KesQuantity::kB].value = 0.1;  // undirected: not assigned to warp or weft
  const auto m = KesToMaterial(spec.kes, MappingOptions{});
  EXPECT_FALSE(m.material);
  EXPECT_FALSE(m.stretch_weft);
  EXPECT_FALSE(m.bend);
  EXPECT_TRUE(m.stretch_warp);
  EXPECT_TRUE(m.density);
  std::string all;
  for (const auto& u : m.unavailable) all += u + "\n";
  EXPECT_NE(all.find("stretch.weft: needs kes.EMT.weft"), std::string::npos) << all;
  EXPECT_NE(all.find("bend.warp: needs kes.B.warp, which the record does not give (the source gives one undirected value"),
            std::string::npos)
      << all;
}

TEST(KesToMaterial, PoissonOptionReachesTheMaterialAndBadOptionsAreRefused) {
  MappingOptions o;
  o.poisson = 0.3;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error));
  const auto m = KesToMaterial(testing::CompleteKesFabric().kes, o);
  ASSERT_TRUE(m.material);
  EXPECT_DOUBLE_EQ(m.material->stretch.poisson, 0.3);
  o.poisson = 1.0;
  EXPECT_FALSE(o.IsValid(&error));
  o.poisson = 0.0;
  o.damping_reference_hz = 0.0;
  EXPECT_FALSE(o.IsValid(&error));
}

TEST(KesToMaterial, DampingOffGivesZeroRelaxationTimes) {
  MappingOptions o;
  o.damping = false;
  const auto m = KesToMaterial(testing::CompleteKesFabric().kes, o);
  ASSERT_TRUE(m.material);
  EXPECT_EQ(m.material->damping.stretch, 0.0);
  EXPECT_EQ(m.material->damping.bend, 0.0);
}

TEST(BerkeleyToMaterial, OnlyTheDensityIsConvertedAndTheRestSaysWhy) {
  BerkeleyMeasurement b;
  b.density_kg_m2 = 0.276;
  const auto m = BerkeleyToMaterial(b);
  EXPECT_FALSE(m.material);
  ASSERT_TRUE(m.density);
  EXPECT_DOUBLE_EQ(*m.density, 0.276);
  EXPECT_FALSE(m.stretch_warp);
  EXPECT_FALSE(m.bend);
  ASSERT_FALSE(m.unavailable.empty());
  EXPECT_NE(m.unavailable.front().find("not verified"), std::string::npos);
}

}  // namespace
}  // namespace fabric::catalog
