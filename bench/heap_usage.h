// Heap bytes in use (glibc mallinfo2: arena plus mmap'd blocks), for the memory-per-vertex
// figure. It sees every allocation, Eigen's aligned_malloc included, unlike an operator new hook.
#pragma once

namespace fabric::bench {

long long HeapBytesInUse();

}  // namespace fabric::bench
