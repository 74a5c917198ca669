#include "headless_runner.h"

#include "fabric/server/auth.h"

namespace fabric::server {

bool HeadlessRunner::Start(const catalog::SessionRecord& session, const sim::Material& material, Probe probe) {
  using catalog::SessionState;
  Job job;
  job.id = session.id;
  job.run = [this, session, material, probe](const JobControl& control) {
    if (!store_.SetSessionState(session.id, {SessionState::kQueued}, SessionState::kRunning, "").ok()) {
      metrics_.CountJob("skipped");  // cancelled while queued
      return;
    }
    auto result = RunProbe(material, probe, {session.fabric_id, session.fabric_version}, control);
    if (!result) {
      const bool cancelled = control.cancelled->load() && !control.TimedOut();
      store_.SetSessionState(session.id, {SessionState::kRunning},
                             cancelled ? SessionState::kCancelled : SessionState::kFailed, result.error());
      metrics_.CountJob(cancelled ? "cancelled" : "failed");
      return;
    }
    catalog::ResultRecord record;
    record.session_id = session.id;
    record.idempotency_key = "headless:" + session.id;
    record.result = std::move(result.value());
    record.body_sha256 = Sha256Hex(record.result.dump());
    record.uploaded_by = session.created_by;
    auto stored = store_.PutResult(record);
    if (!stored.ok()) {
      store_.SetSessionState(session.id, {SessionState::kRunning}, SessionState::kFailed,
                             "storing the result failed: " + stored.message);
      metrics_.CountJob("failed");
      return;
    }
    metrics_.CountJob("done");
  };
  job.dropped = [this, id = session.id] {
    store_.SetSessionState(id, {SessionState::kQueued}, SessionState::kCancelled, "the server shut down first");
    metrics_.CountJob("dropped");
  };
  const bool queued = jobs_.TrySubmit(std::move(job));
  metrics_.CountJob(queued ? "queued" : "rejected");
  metrics_.SetQueueDepth(jobs_.QueueDepth());
  return queued;
}

}  // namespace fabric::server
