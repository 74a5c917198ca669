// The contract of catalog::Store, the same for every backend: each test binary links these
// tests with its own MakeTestBackend (sqlite_store_test.cc, postgres_store_test.cc).
#include <cctype>
#include <thread>

#include <gtest/gtest.h>

#include "fabric/catalog/seed.h"
#include "store_backend.h"
#include "test_fabrics.h"

namespace fabric::catalog {
namespace {

class StoreContract : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string skip;
    backend_ = testing::MakeTestBackend(::testing::UnitTest::GetInstance()->current_test_info()->name(), &skip);
    if (!backend_) GTEST_SKIP() << skip;
    Reopen();
  }
  void TearDown() override {
    store_.reset();
    backend_.reset();
  }
  void Reopen() {
    store_.reset();
    auto s = backend_->Open();
    ASSERT_TRUE(s) << s.error();
    store_ = std::move(s.value());
  }
  // a new fabric's session record (not yet stored), made by a new token
  SessionRecord SessionOfNewFabric(int version = 1) {
    auto f = store_->CreateFabric(testing::CompleteKesFabric(), "alice", "x", false);
    EXPECT_TRUE(f.ok()) << f.message;
    SessionRecord s;
    s.fabric_id = f.ok() ? f.value->fabric_id : "";
    s.fabric_version = version;
    s.created_by = Token();
    return s;
  }
  std::int64_t Token() {
    auto t = store_->CreateToken("hash-" + std::to_string(next_token_++), "designer", "test");
    EXPECT_TRUE(t.ok()) << t.message;
    return t.value->id;
  }

  std::unique_ptr<testing::TestBackend> backend_;
  std::unique_ptr<Store> store_;
  int next_token_ = 0;
};

TEST_F(StoreContract, SeedLoadsOnceAndIsIdempotent) {
  auto first = SeedMissing(*store_);
  ASSERT_TRUE(first.ok()) << first.message;
  EXPECT_EQ(*first.value, 15);
  auto again = SeedMissing(*store_);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(*again.value, 0);
  EXPECT_EQ(*store_->CountFabrics().value, 15);
  auto f = store_->GetFabric("matsudaira2015-a", std::nullopt);
  ASSERT_TRUE(f.ok());
  EXPECT_DOUBLE_EQ(*f.value->spec.kes[KesQuantity::kB].value, 0.118);
}

TEST_F(StoreContract, EditsMakeNewVersionsAndOldOnesStay) {
  auto spec = testing::CompleteKesFabric();
  auto v1 = store_->CreateFabric(spec, "alice", spec.name, false);
  ASSERT_TRUE(v1.ok()) << v1.message;
  spec.kes[KesQuantity::kB].warp = 0.2;
  auto v2 = store_->AddVersion(v1.value->fabric_id, spec, "bob", 1);
  ASSERT_TRUE(v2.ok()) << v2.message;
  EXPECT_EQ(v2.value->version, 2);
  // a writer that read version 1 is refused
  auto stale = store_->AddVersion(v1.value->fabric_id, spec, "carol", 1);
  EXPECT_EQ(stale.code, StoreCode::kConflict);
  EXPECT_DOUBLE_EQ(*store_->GetFabric(v1.value->fabric_id, 1).value->spec.kes[KesQuantity::kB].warp, 0.10);
  EXPECT_DOUBLE_EQ(*store_->GetFabric(v1.value->fabric_id, std::nullopt).value->spec.kes[KesQuantity::kB].warp, 0.2);
  EXPECT_EQ(store_->ListVersions(v1.value->fabric_id).value->size(), 2u);
  EXPECT_EQ(store_->GetFabric(v1.value->fabric_id, 3).code, StoreCode::kNotFound);
  EXPECT_EQ(store_->AddVersion("nope", spec, "x", std::nullopt).code, StoreCode::kNotFound);
}

TEST_F(StoreContract, GenerationChangesWithEveryNewVersionOnly) {
  const auto g0 = *store_->CatalogGeneration().value;
  auto v1 = store_->CreateFabric(testing::CompleteKesFabric(), "alice", "x", false);
  const auto g1 = *store_->CatalogGeneration().value;
  EXPECT_NE(g1, g0);
  SessionRecord s;
  s.fabric_id = v1.value->fabric_id;
  s.fabric_version = 1;
  s.created_by = Token();
  ASSERT_TRUE(store_->CreateSession(s).ok());
  EXPECT_EQ(*store_->CatalogGeneration().value, g1);  // sessions do not touch fabric reads
  ASSERT_TRUE(store_->AddVersion(v1.value->fabric_id, testing::CompleteKesFabric(), "bob", std::nullopt).ok());
  EXPECT_NE(*store_->CatalogGeneration().value, g1);
}

TEST_F(StoreContract, StoredVersionsCannotBeUpdatedOrDeletedEvenDirectly) {
  auto v1 = store_->CreateFabric(testing::CompleteKesFabric(), "alice", "x", false);
  ASSERT_TRUE(v1.ok());
  std::string error;
  EXPECT_FALSE(backend_->RawExec("UPDATE fabric_versions SET name = 'y'", &error));
  EXPECT_NE(error.find("immutable"), std::string::npos) << error;
  EXPECT_FALSE(backend_->RawExec("DELETE FROM fabric_versions"));
  EXPECT_FALSE(backend_->RawExec("DELETE FROM kes_values"));
  EXPECT_EQ(store_->GetFabric(v1.value->fabric_id, 1).value->spec.name, "test plain weave");
}

TEST_F(StoreContract, FiltersSortAndPaginate) {
  ASSERT_TRUE(SeedMissing(*store_).ok());
  FabricQuery q;
  q.composition = "polyester";
  auto page = store_->ListFabrics(q);
  ASSERT_TRUE(page.ok()) << page.message;
  EXPECT_GE(page.value->total, 3);
  for (const auto& f : page.value->items) {
    std::string c = f.spec.composition;
    for (auto& ch : c) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    EXPECT_NE(c.find("polyester"), std::string::npos);
  }
  // B (undirected) between 0.05 and 0.2 gf·cm²/cm: Matsudaira a (0.118), b (0.067), c (0.077)
  FabricQuery r;
  r.ranges.push_back({KesQuantity::kB, Direction::kValue, 0.05, 0.2});
  r.sort = FabricSort::kId;
  auto ranged = store_->ListFabrics(r);
  ASSERT_TRUE(ranged.ok());
  ASSERT_EQ(ranged.value->items.size(), 3u);
  EXPECT_EQ(ranged.value->items[0].fabric_id, "matsudaira2015-a");
  EXPECT_EQ(ranged.value->items[2].fabric_id, "matsudaira2015-c");
  FabricQuery paged;
  paged.sort = FabricSort::kId;
  paged.limit = 4;
  paged.offset = 12;
  auto last = store_->ListFabrics(paged);
  EXPECT_EQ(last.value->total, 15);
  EXPECT_EQ(last.value->items.size(), 3u);
}

TEST_F(StoreContract, InjectionStringsAreDataNotSql) {
  ASSERT_TRUE(SeedMissing(*store_).ok());
  const std::vector<std::string> evils = {"'; DROP TABLE fabrics; --", "%' OR 1=1 --", "\" OR \"\"=\"", "_", "%"};
  // no seed composition contains these strings, so a literal match finds nothing
  for (const auto& evil : evils) {
    if (evil == "%") continue;
    FabricQuery q;
    q.composition = evil;
    auto page = store_->ListFabrics(q);
    ASSERT_TRUE(page.ok()) << page.message;
    EXPECT_EQ(page.value->total, 0) << evil;
  }
  // a literal '%' is not a wildcard: it finds the 12 seed compositions that contain one
  FabricQuery percent;
  percent.composition = "%";
  EXPECT_EQ(store_->ListFabrics(percent).value->total, 12);
  for (const auto& evil : evils) {
    auto spec = testing::CompleteKesFabric();
    spec.name = evil;
    auto created = store_->CreateFabric(spec, evil, evil, false);
    ASSERT_TRUE(created.ok()) << created.message;
    EXPECT_EQ(store_->GetFabric(created.value->fabric_id, 1).value->spec.name, evil);
    EXPECT_EQ(store_->GetFabric(evil, std::nullopt).code, StoreCode::kNotFound);
  }
  EXPECT_EQ(*store_->CountFabrics().value, 20);
}

TEST_F(StoreContract, ResultsUploadOnceWithIdempotencyKey) {
  const SessionRecord s = SessionOfNewFabric();
  auto created = store_->CreateSession(s);
  ASSERT_TRUE(created.ok()) << created.message;
  ResultRecord r{created.value->id, "key-1", "abc", {{"x", 1}}, "", s.created_by};
  EXPECT_EQ(*store_->PutResult(r).value, PutResultKind::kCreated);
  EXPECT_EQ(*store_->PutResult(r).value, PutResultKind::kReplay);
  ResultRecord other = r;
  other.body_sha256 = "def";
  EXPECT_EQ(store_->PutResult(other).code, StoreCode::kConflict);
  other = r;
  other.idempotency_key = "key-2";
  EXPECT_EQ(store_->PutResult(other).code, StoreCode::kConflict);
  EXPECT_EQ(store_->GetResult(r.session_id).value->result["x"], 1);
  EXPECT_EQ(store_->GetSession(r.session_id).value->state, SessionState::kDone);
  EXPECT_EQ(store_->ListResultsForFabric(s.fabric_id).value->size(), 1u);
}

TEST_F(StoreContract, SessionForMissingVersionIsRefusedByForeignKey) {
  const SessionRecord s = SessionOfNewFabric(7);
  EXPECT_EQ(store_->CreateSession(s).code, StoreCode::kConflict);
}

TEST_F(StoreContract, InterruptedHeadlessSessionsAreFailedOnRestart) {
  SessionRecord s = SessionOfNewFabric();
  s.kind = SessionKind::kHeadless;
  s.probe = "press";
  s.state = SessionState::kRunning;
  auto created = store_->CreateSession(s);
  Reopen();
  EXPECT_EQ(*store_->FailInterruptedSessions("restart").value, 1);
  EXPECT_EQ(store_->GetSession(created.value->id).value->state, SessionState::kFailed);
}

TEST_F(StoreContract, TwoWritersInterleaveWithoutLosingAVersion) {
  auto f = store_->CreateFabric(testing::CompleteKesFabric(), "alice", "x", false);
  const std::string id = f.value->fabric_id;
  auto writer = [&](const std::string& who) {
    for (int i = 0; i < 25; ++i) ASSERT_TRUE(store_->AddVersion(id, testing::CompleteKesFabric(), who, std::nullopt).ok());
  };
  std::thread a(writer, "a"), b(writer, "b");
  std::thread reader([&] {
    for (int i = 0; i < 50; ++i) ASSERT_TRUE(store_->GetFabric(id, std::nullopt).ok());
  });
  a.join();
  b.join();
  reader.join();
  auto versions = store_->ListVersions(id);
  ASSERT_EQ(versions.value->size(), 51u);
  for (int i = 0; i < 51; ++i) EXPECT_EQ((*versions.value)[static_cast<size_t>(i)].version, i + 1);
}

TEST_F(StoreContract, DataSurvivesReopen) {
  auto f = store_->CreateFabric(testing::CompleteKesFabric(), "alice", "x", false);
  auto t = store_->CreateToken("h", "admin", "root");
  ASSERT_TRUE(t.ok()) << t.message;
  Reopen();
  EXPECT_TRUE(store_->GetFabric(f.value->fabric_id, 1).ok());
  EXPECT_EQ(store_->FindToken("h").value->role, "admin");
  EXPECT_EQ(store_->FindToken("h").value->id, t.value->id);
  EXPECT_EQ(store_->FindToken("other").code, StoreCode::kNotFound);
  EXPECT_EQ(store_->CreateToken("h", "viewer", "again").code, StoreCode::kConflict);
}

}  // namespace
}  // namespace fabric::catalog
