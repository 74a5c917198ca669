#include "fabric/server/metrics.h"

#include <sstream>

namespace fabric::server {

void Metrics::ObserveRequest(const std::string& route, int status, double seconds) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++requests_[{route, status}];
  Histogram& h = latency_[route];
  for (size_t i = 0; i < kBuckets.size(); ++i) {
    if (seconds <= kBuckets[i]) ++h.buckets[i];
  }
  ++h.count;
  h.sum += seconds;
}

void Metrics::CountJob(const std::string& outcome) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++jobs_[outcome];
}

std::string Metrics::Render() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::ostringstream out;
  out << "# HELP fabric_http_requests_total HTTP requests by route template and status.\n"
      << "# TYPE fabric_http_requests_total counter\n";
  for (const auto& [key, n] : requests_) {
    out << "fabric_http_requests_total{route=\"" << key.first << "\",code=\"" << key.second << "\"} " << n
        << "\n";
  }
  out << "# HELP fabric_http_request_duration_seconds Time from a parsed request to its response.\n"
      << "# TYPE fabric_http_request_duration_seconds histogram\n";
  for (const auto& [route, h] : latency_) {
    for (size_t i = 0; i < kBuckets.size(); ++i) {
      out << "fabric_http_request_duration_seconds_bucket{route=\"" << route << "\",le=\"" << kBuckets[i]
          << "\"} " << h.buckets[i] << "\n";
    }
    out << "fabric_http_request_duration_seconds_bucket{route=\"" << route << "\",le=\"+Inf\"} " << h.count
        << "\n"
        << "fabric_http_request_duration_seconds_sum{route=\"" << route << "\"} " << h.sum << "\n"
        << "fabric_http_request_duration_seconds_count{route=\"" << route << "\"} " << h.count << "\n";
  }
  out << "# HELP fabric_headless_jobs_total Headless session jobs by outcome.\n"
      << "# TYPE fabric_headless_jobs_total counter\n";
  for (const auto& [outcome, n] : jobs_) {
    out << "fabric_headless_jobs_total{outcome=\"" << outcome << "\"} " << n << "\n";
  }
  out << "# HELP fabric_headless_queue_depth Jobs waiting for a worker.\n"
      << "# TYPE fabric_headless_queue_depth gauge\n"
      << "fabric_headless_queue_depth " << queue_depth_.load() << "\n"
      << "# HELP fabric_http_open_connections Connections currently open.\n"
      << "# TYPE fabric_http_open_connections gauge\n"
      << "fabric_http_open_connections " << open_connections_.load() << "\n";
  return out.str();
}

}  // namespace fabric::server
