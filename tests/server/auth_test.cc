#include "fabric/server/auth.h"

#include <gtest/gtest.h>

namespace fabric::server {
namespace {

TEST(Auth, Sha256MatchesTheStandardVectors) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Auth, TokensAreRandomAndWellFormed) {
  const std::string a = GenerateToken(), b = GenerateToken();
  EXPECT_EQ(a.size(), 67u);
  EXPECT_EQ(a.substr(0, 3), "fh_");
  EXPECT_NE(a, b);
}

TEST(Auth, RolesRoundTripAndPermissions) {
  for (Role r : {Role::kViewer, Role::kDesigner, Role::kReviewer, Role::kAdmin}) {
    EXPECT_EQ(*RoleFromString(ToString(r)), r);
  }
  EXPECT_FALSE(RoleFromString("root"));
  EXPECT_TRUE(CanWriteFabrics(Role::kDesigner));
  EXPECT_FALSE(CanWriteFabrics(Role::kReviewer));
  EXPECT_TRUE(CanReadAllResults(Role::kReviewer));
  EXPECT_FALSE(CanReadAllResults(Role::kViewer));
}

}  // namespace
}  // namespace fabric::server
