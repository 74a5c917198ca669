// The recorder thread: drains the haptic loop's TickRecord ring into memory (it may allocate;
// the loop never waits for it), and writes the session record as JSON when the session ends.
// The record's format is documented in docs/haptic-session-record.md.
#pragma once

#include <atomic>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "fabric/client/haptic_loop.h"
#include "fabric/client/spsc_queue.h"
#include "fabric/common/result.h"

namespace fabric::client {

class Recorder {
 public:
  // Keeps every `every`-th tick (1: all of them). `observer`, if given, sees every tick in
  // order, on the recorder's thread (fabric-client's progress lines).
  Recorder(SpscQueue<TickRecord>* queue, int every,
           std::function<void(const TickRecord&)> observer = {});
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  void Start();
  // Stops the thread after draining what the loop pushed.
  void Stop();

  const std::vector<TickRecord>& records() const { return records_; }

 private:
  void Drain();
  SpscQueue<TickRecord>* queue_;
  int every_;
  std::function<void(const TickRecord&)> observer_;
  std::vector<TickRecord> records_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

struct SessionInfo {
  std::string scene;   // scene file path
  std::string device;  // udp://HOST:PORT
  double duration_s = 0.0;
  double wall_s = 0.0;  // measured length of the loop
  int record_every = 1;
};

// The whole session record (summary, link counters, options, samples).
nlohmann::json SessionRecordJson(const SessionInfo& info, const HapticLoop& loop,
                                 const std::vector<TickRecord>& records);
// Summary part alone (also printed by fabric-client at the end of a session).
nlohmann::json SummaryJson(const SessionInfo& info, const HapticLoop& loop);
Status WriteJsonFile(const std::string& path, const nlohmann::json& j);

}  // namespace fabric::client
