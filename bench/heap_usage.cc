#include "heap_usage.h"

#include <malloc.h>

namespace fabric::bench {

long long HeapBytesInUse() {
  const struct mallinfo2 m = mallinfo2();
  return static_cast<long long>(m.uordblks) + static_cast<long long>(m.hblkhd);
}

}  // namespace fabric::bench
