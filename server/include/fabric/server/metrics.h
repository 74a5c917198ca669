// Prometheus-style counters and a latency histogram, rendered at /metrics (text format 0.0.4).
#pragma once

#include <array>
#include <atomic>
#include <map>
#include <mutex>
#include <string>

namespace fabric::server {

class Metrics {
 public:
  // One finished request: the route template ("/api/v1/fabrics/{id}"), status and duration.
  void ObserveRequest(const std::string& route, int status, double seconds);
  void CountJob(const std::string& outcome);  // "queued", "rejected", "done", "failed", ...
  void SetQueueDepth(int depth) { queue_depth_ = depth; }
  void SetOpenConnections(int n) { open_connections_ = n; }
  std::string Render() const;

 private:
  static constexpr std::array<double, 10> kBuckets = {0.0005, 0.001, 0.0025, 0.005, 0.01,
                                                      0.025,  0.05,  0.1,    0.5,   2.5};
  struct Histogram {
    std::array<long, kBuckets.size()> buckets{};
    long count = 0;
    double sum = 0.0;
  };
  mutable std::mutex mutex_;
  std::map<std::pair<std::string, int>, long> requests_;
  std::map<std::string, Histogram> latency_;
  std::map<std::string, long> jobs_;
  std::atomic<int> queue_depth_{0};
  std::atomic<int> open_connections_{0};
};

}  // namespace fabric::server
