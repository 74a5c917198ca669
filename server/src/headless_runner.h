// Runs headless sessions on the job pool: queued -> running -> done (with the result stored in
// the same form a client uploads), failed (error, time limit) or cancelled.
#pragma once

#include "fabric/catalog/store.h"
#include "fabric/server/headless_probe.h"
#include "fabric/server/job_pool.h"
#include "fabric/server/metrics.h"

namespace fabric::server {

class HeadlessRunner {
 public:
  HeadlessRunner(catalog::Store& store, JobPool& jobs, Metrics& metrics)
      : store_(store), jobs_(jobs), metrics_(metrics) {}

  // Queues the probe of a session already stored as queued. False when the pool is full.
  bool Start(const catalog::SessionRecord& session, const sim::Material& material, Probe probe);
  bool Cancel(const std::string& session_id) { return jobs_.Cancel(session_id); }

 private:
  catalog::Store& store_;
  JobPool& jobs_;
  Metrics& metrics_;
};

}  // namespace fabric::server
