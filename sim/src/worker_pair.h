// A persistent second thread for the step's data-parallel loops (private to sim). Started once
// with the State, it waits for work on an atomic counter: it polls for up to one 1 kHz period
// (so a stepping session keeps it awake, and its core, from step to step) and then sleeps in
// std::atomic::wait, so an idle session does not burn a core. Run() allocates nothing, takes
// no lock and returns when both halves are done.
#pragma once

#include <atomic>
#include <cstdint>
#include <thread>

namespace fabric::sim::internal {

class WorkerPair {
 public:
  WorkerPair();
  ~WorkerPair();
  WorkerPair(const WorkerPair&) = delete;
  WorkerPair& operator=(const WorkerPair&) = delete;

  // Calls fn(0) here and fn(1) on the helper thread; returns when both have returned.
  template <typename Fn>
  void Run(Fn& fn) noexcept {
    call_ = [](void* f, int part) { (*static_cast<Fn*>(f))(part); };
    arg_ = &fn;
    Dispatch();
  }

 private:
  void Dispatch() noexcept;
  void Loop() noexcept;

  void (*call_)(void*, int) = nullptr;
  void* arg_ = nullptr;
  std::atomic<std::uint64_t> posted_{0};  // work items handed out
  std::atomic<std::uint64_t> done_{0};    // work items the helper finished
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace fabric::sim::internal
