#include "fabric/server/static_files.h"

#include <unistd.h>

#include <fstream>

#include <gtest/gtest.h>

namespace fabric::server {
namespace {

namespace fs = std::filesystem;

class StaticFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = fs::temp_directory_path() / ("fabric-static-" + std::to_string(::getpid()));
    fs::remove_all(base_);
    fs::create_directories(base_ / "web" / "css");
    std::ofstream(base_ / "web" / "index.html") << "i";
    std::ofstream(base_ / "web" / "css" / "a.css") << "a";
    std::ofstream(base_ / "outside.txt") << "o";
    fs::create_symlink(base_ / "outside.txt", base_ / "web" / "link.txt");
  }
  void TearDown() override { fs::remove_all(base_); }
  fs::path base_;
};

TEST_F(StaticFiles, ResolvesInsideTheRootOnly) {
  const fs::path root = base_ / "web";
  EXPECT_EQ(ResolveStaticFile(root, {})->filename(), "index.html");
  EXPECT_TRUE(ResolveStaticFile(root, {"css", "a.css"}));
  EXPECT_FALSE(ResolveStaticFile(root, {"..", "outside.txt"}));
  EXPECT_FALSE(ResolveStaticFile(root, {"link.txt"}));  // symlink out of the root
  EXPECT_FALSE(ResolveStaticFile(root, {"css"}));       // a directory
  EXPECT_FALSE(ResolveStaticFile(root, {"missing"}));
  EXPECT_FALSE(ResolveStaticFile(root, {"a/../../outside.txt"}));
  EXPECT_FALSE(ResolveStaticFile(base_ / "nope", {}));
}

TEST(ContentType, ByExtension) {
  EXPECT_EQ(ContentTypeFor("a.html"), "text/html; charset=utf-8");
  EXPECT_EQ(ContentTypeFor("a.json"), "application/json");
  EXPECT_EQ(ContentTypeFor("a.bin"), "application/octet-stream");
}

}  // namespace
}  // namespace fabric::server
