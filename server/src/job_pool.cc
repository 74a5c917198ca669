#include "fabric/server/job_pool.h"

namespace fabric::server {

JobPool::JobPool(int workers, int queue_limit, std::chrono::milliseconds timeout)
    : queue_limit_(queue_limit), timeout_(timeout) {
  for (int i = 0; i < workers; ++i) workers_.emplace_back([this] { WorkerLoop(); });
}

JobPool::~JobPool() { Shutdown(); }

bool JobPool::TrySubmit(Job job) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_ || static_cast<int>(queue_.size()) >= queue_limit_) return false;
    flags_[job.id] = std::make_shared<std::atomic<bool>>(false);
    queue_.push_back(std::move(job));
  }
  cv_.notify_one();
  return true;
}

bool JobPool::Cancel(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = flags_.find(id);
  if (it == flags_.end()) return false;
  it->second->store(true);
  return true;
}

int JobPool::QueueDepth() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(queue_.size());
}

void JobPool::Shutdown() {
  std::deque<Job> dropped;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_ && workers_.empty()) return;
    stopping_ = true;
    dropped.swap(queue_);
    for (auto& [id, flag] : flags_) flag->store(true);
  }
  cv_.notify_all();
  for (auto& job : dropped) {
    if (job.dropped) job.dropped();
  }
  for (auto& w : workers_) {
    if (w.joinable()) w.join();
  }
  workers_.clear();
}

void JobPool::WorkerLoop() {
  for (;;) {
    Job job;
    JobControl control;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping
      job = std::move(queue_.front());
      queue_.pop_front();
      control.cancelled = flags_[job.id];
    }
    control.deadline = std::chrono::steady_clock::now() + timeout_;
    job.run(control);
    std::lock_guard<std::mutex> lock(mutex_);
    flags_.erase(job.id);
  }
}

}  // namespace fabric::server
