#include "worker_pair.h"

#include <chrono>

namespace fabric::sim::internal {
namespace {

// How long the helper polls for work before it sleeps, and the caller for the helper before it
// yields: one period of the 1 kHz haptic loop, so that a stepping session keeps its helper
// awake from one step to the next (a sleeping helper costs a wake-up at the step's first
// hand-off), while an idle one sleeps within a millisecond. A time, not a count of pause
// instructions, whose length differs between processors (about 19 ns on this AMD EPYC VM).
constexpr std::chrono::microseconds kPollTime{1000};

inline void Relax() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// Polls done() for up to kPollTime; true when it became true
template <typename Done>
bool Poll(Done&& done) noexcept {
  const auto until = std::chrono::steady_clock::now() + kPollTime;
  for (int spin = 0; !done(); ++spin) {
    // the clock every 64 pauses: about a microsecond here, and a cheap read next to it
    if ((spin & 63) == 63 && std::chrono::steady_clock::now() > until) return false;
    Relax();
  }
  return true;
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
  auto finished = [&] { return done_.load(std::memory_order_acquire) == ticket; };
  if (Poll(finished)) return;
  while (!finished()) std::this_thread::yield();
}

void WorkerPair::Loop() noexcept {
  std::uint64_t seen = 0;
  for (;;) {
    auto posted = [&] { return posted_.load(std::memory_order_acquire) != seen; };
    if (!Poll(posted)) {
      while (!posted()) posted_.wait(seen, std::memory_order_acquire);
    }
    seen = posted_.load(std::memory_order_acquire);
    if (stop_.load(std::memory_order_acquire)) return;
    call_(arg_, 1);
    done_.store(seen, std::memory_order_release);
  }
}

}  // namespace fabric::sim::internal
