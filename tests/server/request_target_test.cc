#include "fabric/server/request_target.h"

#include <gtest/gtest.h>

namespace fabric::server {
namespace {

TEST(ParseTarget, SplitsAndDecodesPathAndQuery) {
  auto t = ParseTarget("/api/v1/fabrics/a%20b?composition=100%25+cotton&limit=5");
  ASSERT_TRUE(t) << t.error();
  EXPECT_EQ(t->segments, (std::vector<std::string>{"api", "v1", "fabrics", "a b"}));
  EXPECT_EQ(t->query.at("composition"), "100% cotton");
  EXPECT_EQ(t->query.at("limit"), "5");
}

TEST(ParseTarget, RefusesTraversalAndEncodedSeparators) {
  for (const char* bad : {"/../etc/passwd", "/a/./b", "/%2e%2e/x", "/a%2fb", "/a%5cb", "/a%00b", "/%zz", "/%4", "x",
                          ""}) {
    EXPECT_FALSE(ParseTarget(bad)) << bad;
  }
  EXPECT_FALSE(ParseTarget("/" + std::string(3000, 'a')));
}

TEST(PercentDecode, HandlesEdges) {
  EXPECT_EQ(*PercentDecode("%41%62"), "Ab");
  EXPECT_FALSE(PercentDecode("%"));
  EXPECT_FALSE(PercentDecode("%a"));
  EXPECT_FALSE(PercentDecode("%g0"));
}

}  // namespace
}  // namespace fabric::server
