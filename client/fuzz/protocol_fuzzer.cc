// libFuzzer entry point for the device-link parser (see client/CMakeLists.txt to build it).
#include <cstdlib>

#include "fuzz_one.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (!fabric::client::FuzzOne(data, size)) std::abort();
  return 0;
}
