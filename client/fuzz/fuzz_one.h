// One fuzz input through both parsers and both filters, with the properties that must hold
// for every input: nothing crashes, an accepted packet re-encodes to the same bytes, and a
// rejected one leaves the output untouched. Shared by the libFuzzer target and the corpus
// replay test, so the corpus is checked by ctest without clang.
#pragma once

#include <cstddef>
#include <cstdint>

namespace fabric::client {

// Returns false when a property fails (the fuzzer aborts on it, the test reports the file).
bool FuzzOne(const std::uint8_t* data, std::size_t size);

}  // namespace fabric::client
