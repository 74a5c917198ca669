#include "worker_pair.h"

namespace fabric::sim::internal {
namespace {

// about 20 µs of polling before the helper sleeps, and before the caller yields
constexpr int kSpins = 200000;

inline void Relax() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

}  // namespace

WorkerPair::WorkerPair() : thread_([this] { Loop(); }) {}

WorkerPair::~WorkerPair() {
  stop_.store(true, std::memory_order_release);
  posted_.fetch_add(1, std::memory_order_release);
  posted_.notify_one();
  thread_.join();
}

void WorkerPair::Dispatch() noexcept {
  const std::uint64_t ticket = posted_.fetch_add(1, std::memory_order_acq_rel) + 1;
  posted_.notify_one();
  call_(arg_, 0);
  for (int spin = 0; done_.load(std::memory_order_acquire) != ticket; ++spin) {
    if (spin < kSpins) {
      Relax();
    } else {
      std::this_thread::yield();
    }
  }
}

void WorkerPair::Loop() noexcept {
  std::uint64_t seen = 0;
  for (;;) {
    int spin = 0;
    while (posted_.load(std::memory_order_acquire) == seen) {
      if (spin++ < kSpins) {
        Relax();
      } else {
        posted_.wait(seen, std::memory_order_acquire);
      }
    }
    seen = posted_.load(std::memory_order_acquire);
    if (stop_.load(std::memory_order_acquire)) return;
    call_(arg_, 1);
    done_.store(seen, std::memory_order_release);
  }
}

}  // namespace fabric::sim::internal
