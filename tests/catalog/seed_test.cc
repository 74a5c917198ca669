#include "fabric/catalog/seed.h"

#include <gtest/gtest.h>

#include "fabric/catalog/kes_to_material.h"

namespace fabric::catalog {
namespace {

const SeedFabric& Find(const std::vector<SeedFabric>& seeds, const std::string& id) {
  for (const auto& s : seeds) {
    if (s.id == id) return s;
  }
  throw std::runtime_error("no seed " + id);
}

TEST(Seed, EmbeddedFileHasAllFifteenFabrics) {
  auto seeds = ParseSeed(EmbeddedSeedText());
  ASSERT_TRUE(seeds) << seeds.error();
  EXPECT_EQ(seeds->size(), 15u);
}

TEST(Seed, MatsudairaValuesAreKeptUndirectedAndNothingIsAdded) {
  auto seeds = ParseSeed(EmbeddedSeedText());
  ASSERT_TRUE(seeds);
  const FabricSpec& f = Find(*seeds, "matsudaira2015-f").spec;
  EXPECT_EQ(f.measurement, MeasurementKind::kKesF);
  EXPECT_DOUBLE_EQ(*f.kes[KesQuantity::kB].value, 0.019);
  EXPECT_FALSE(f.kes[KesQuantity::kB].warp);
  EXPECT_DOUBLE_EQ(*f.kes[KesQuantity::k2HB].value, 0.007);
  EXPECT_DOUBLE_EQ(*f.kes[KesQuantity::kW].value, 10.43);
  EXPECT_DOUBLE_EQ(*f.kes[KesQuantity::kT].value, 0.226);
  EXPECT_TRUE(f.kes[KesQuantity::kEMT].empty());
  EXPECT_TRUE(f.kes[KesQuantity::kG].empty());
  EXPECT_DOUBLE_EQ(f.other_measured["reported"]["drape_coefficient_percent"].get<double>(), 28.3);
  // no tensile data: no material, and the reason is named
  const auto m = MapToMaterial(f, MappingOptions{});
  EXPECT_FALSE(m.material);
  ASSERT_TRUE(m.density);
  EXPECT_NEAR(*m.density, 0.1043, 1e-12);
}

TEST(Seed, BerkeleyFabricsAreOtherInstrumentWithRawDataKept) {
  auto seeds = ParseSeed(EmbeddedSeedText());
  ASSERT_TRUE(seeds);
  const FabricSpec& f = Find(*seeds, "wang2011-ivory-rib-knit").spec;
  EXPECT_EQ(f.measurement, MeasurementKind::kOtherInstrument);
  ASSERT_TRUE(f.berkeley);
  EXPECT_DOUBLE_EQ(f.berkeley->density_kg_m2, 0.276);
  EXPECT_EQ(f.berkeley->stretching_raw.size(), 6u);
  EXPECT_EQ(f.kes[KesQuantity::kW].origin, Origin::kOtherInstrument);
  EXPECT_NEAR(*f.kes[KesQuantity::kW].value, 27.6, 1e-12);
  EXPECT_EQ(f.composition, "95% cotton 5% spandex");
  EXPECT_EQ(f.weave, "rib knit (name only)");
  const auto m = MapToMaterial(f, MappingOptions{});
  EXPECT_EQ(m.method, "wang2011-berkeley");
  EXPECT_FALSE(m.material);
}

TEST(Seed, CompositionAndWeaveAreSplitOnlyWhereTheSourceNamesBoth) {
  auto seeds = ParseSeed(EmbeddedSeedText());
  ASSERT_TRUE(seeds);
  const FabricSpec& a = Find(*seeds, "matsudaira2015-a").spec;
  EXPECT_EQ(a.composition, "100% cotton");
  EXPECT_EQ(a.weave, "plain weave");
  const FabricSpec& c = Find(*seeds, "matsudaira2015-c").spec;
  EXPECT_EQ(c.composition, "polyester (stated only by the name; no percentage given)");
  EXPECT_EQ(c.weave, "");  // not stated
}

TEST(Seed, TripicchioBendingIsDerivedFromTheSiValue) {
  auto seeds = ParseSeed(EmbeddedSeedText());
  ASSERT_TRUE(seeds);
  const FabricSpec& f = Find(*seeds, "tripicchio2022-wool-reference").spec;
  EXPECT_EQ(f.measurement, MeasurementKind::kPaperReference);
  EXPECT_EQ(f.kes[KesQuantity::kB].origin, Origin::kDerived);
  EXPECT_NEAR(*f.kes[KesQuantity::kB].warp * 9.80665e-5, 15e-6, 1e-18);
  EXPECT_TRUE(f.kes[KesQuantity::kW].empty());
}

TEST(Seed, MalformedSeedIsRefused) {
  EXPECT_FALSE(ParseSeed("{"));
  EXPECT_FALSE(ParseSeed(R"({"schema_version": 2, "fabrics": []})"));
}

}  // namespace
}  // namespace fabric::catalog
