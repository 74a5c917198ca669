// A bounded pool for long jobs (headless sessions), apart from the I/O threads: a fixed
// number of workers, a queue limit (a full queue refuses instead of growing), per-job
// cancellation and a deadline each job checks while it runs.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace fabric::server {

struct JobControl {
  std::shared_ptr<std::atomic<bool>> cancelled;
  std::chrono::steady_clock::time_point deadline;
  bool ShouldStop() const {
    return cancelled->load() || std::chrono::steady_clock::now() >= deadline;
  }
  bool TimedOut() const { return std::chrono::steady_clock::now() >= deadline; }
};

struct Job {
  std::string id;
  std::function<void(const JobControl&)> run;
  std::function<void()> dropped;  // called instead of run when the pool shuts down first
};

class JobPool {
 public:
  JobPool(int workers, int queue_limit, std::chrono::milliseconds timeout);
  ~JobPool();
  JobPool(const JobPool&) = delete;
  JobPool& operator=(const JobPool&) = delete;

  // False when the queue is full or the pool is stopping: nothing was queued.
  bool TrySubmit(Job job);
  // Asks a queued or running job to stop. False when the pool does not know the id.
  bool Cancel(const std::string& id);
  int QueueDepth() const;
  // Cancels what is queued (their `dropped` runs), asks running jobs to stop, joins.
  void Shutdown();

 private:
  void WorkerLoop();

  const int queue_limit_;
  const std::chrono::milliseconds timeout_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Job> queue_;
  std::map<std::string, std::shared_ptr<std::atomic<bool>>> flags_;  // queued and running
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace fabric::server
