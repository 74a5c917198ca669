// Counts calls of the global operator new between Start and Stop. Linking
// allocation_counter.cc replaces operator new/delete for that whole test binary, so only the
// no-allocation tests link it.
#pragma once

namespace fabric::testing {

void StartCountingAllocations();
long StopCountingAllocations();  // allocations since Start

}  // namespace fabric::testing
