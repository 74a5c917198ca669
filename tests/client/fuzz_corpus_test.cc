// Replays the libFuzzer corpus (client/fuzz/corpus) through the fuzz target's checks, so every
// input the fuzzer kept is re-checked by ctest on every build, with or without clang.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <vector>

#include "fabric/client/protocol.h"
#include "fuzz_one.h"

namespace fabric::client {
namespace {

std::vector<std::uint8_t> ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(FuzzCorpus, EveryInputKeepsTheParserProperties) {
  const std::filesystem::path dir = FABRIC_FUZZ_CORPUS_DIR;
  ASSERT_TRUE(std::filesystem::is_directory(dir)) << dir;
  int files = 0;
  std::set<DecodeError> device_outcomes;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    const std::vector<std::uint8_t> bytes = ReadFile(entry.path());
    EXPECT_TRUE(FuzzOne(bytes.data(), bytes.size())) << entry.path();
    DeviceState s;
    device_outcomes.insert(Decode(bytes, s));
    ++files;
  }
  EXPECT_GE(files, 10);
  // the seeds cover acceptance and every rejection class of the device-state parser
  for (int e = 0; e < kNumDecodeErrors; ++e) {
    EXPECT_TRUE(device_outcomes.count(static_cast<DecodeError>(e)))
        << "no corpus input decodes to " << ToString(static_cast<DecodeError>(e));
  }
}

}  // namespace
}  // namespace fabric::client
