#include "fabric/client/recorder.h"

#include <chrono>
#include <fstream>
#include <utility>

namespace fabric::client {

Recorder::Recorder(SpscQueue<TickRecord>* queue, int every,
                   std::function<void(const TickRecord&)> observer)
    : queue_(queue), every_(every < 1 ? 1 : every), observer_(std::move(observer)) {
  records_.reserve(1 << 16);
}

Recorder::~Recorder() { Stop(); }

void Recorder::Start() {
  stop_.store(false);
  thread_ = std::thread([this] {
    // poll: a wake-up signal from the loop would be a call the loop could block in
    while (!stop_.load(std::memory_order_acquire)) {
      Drain();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    Drain();
  });
}

void Recorder::Stop() {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

void Recorder::Drain() {
  TickRecord r;
  while (queue_->Pop(r)) {
    if (observer_) observer_(r);
    if (r.tick % every_ == 0) records_.push_back(r);
  }
}

namespace {

double Us(std::int64_t ns) { return static_cast<double>(ns) * 1e-3; }

nlohmann::json Percentiles(const DurationHistogram& h) {
  return {{"count", h.count()},
          {"mean", h.mean_ns() * 1e-3},
          {"median", Us(h.Percentile(0.5))},
          {"p99", Us(h.Percentile(0.99))},
          {"p999", Us(h.Percentile(0.999))},
          {"max", Us(h.max_ns())}};
}

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

nlohmann::json SummaryJson(const SessionInfo& info, const HapticLoop& loop) {
  const LoopStats& s = loop.stats();
  const LinkCounters& c = loop.link_counters();
  nlohmann::json malformed = nlohmann::json::object();
  for (int e = 1; e < kNumDecodeErrors; ++e) {
    malformed[ToString(static_cast<DecodeError>(e))] = c.malformed[e];
  }
  return {
      {"ticks", s.ticks},
      {"wall_s", info.wall_s},
      {"achieved_rate_hz", info.wall_s > 0 ? static_cast<double>(s.ticks) / info.wall_s : 0.0},
      {"step_time_us", Percentiles(s.step_time)},
      {"tick_time_us", Percentiles(s.tick_time)},
      {"wake_jitter_us", Percentiles(s.wake_jitter)},
      {"receive_to_send_us", Percentiles(s.device_latency)},
      {"deadline_misses", s.deadline_misses},
      {"skipped_periods", s.skipped_periods},
      {"watchdog_trips", s.watchdog_trips},
      {"watchdog_ticks", s.watchdog_ticks},
      {"stalls", s.stalls},
      {"rejected_steps", s.rejected_steps},
      {"recoveries", s.recoveries},
      {"not_converged_steps", s.not_converged_steps},
      {"energy_corrected_steps", s.energy_corrected_steps},
      {"clamped_ticks", s.clamped_ticks},
      {"rate_limited_ticks", s.rate_limited_ticks},
      {"send_failures", s.send_failures},
      {"records_dropped", s.records_dropped},
      {"max_force_sent_n", s.max_force_sent},
      {"link",
       {{"received", c.received},
        {"accepted", c.accepted},
        {"dropped", c.dropped()},
        {"duplicate", c.duplicate},
        {"stale", c.stale},
        {"resyncs", c.resyncs},
        {"malformed", malformed}}},
  };
}

nlohmann::json SessionRecordJson(const SessionInfo& info, const HapticLoop& loop,
                                 const std::vector<TickRecord>& records) {
  const HapticOptions& o = loop.options();
  nlohmann::json j;
  j["format"] = "fabrichand.haptic-session";
  j["version"] = 1;
  j["scene"] = info.scene;
  j["device"] = info.device;
  j["duration_s"] = info.duration_s;
  j["vertices"] = loop.model().num_vertices;
  j["options"] = {{"period_s", static_cast<double>(o.period_ns) * 1e-9},
                  {"coupling",
                   {{"stiffness", o.coupling.stiffness},
                    {"damping", o.coupling.damping},
                    {"proxy_mass", o.coupling.proxy_mass},
                    {"device_damping", o.coupling.device_damping},
                    {"passivity_margin", o.coupling.PassivityMargin()}}},
                  {"guard",
                   {{"max_force", o.guard.max_force},
                    {"max_rate", o.guard.max_rate},
                    {"watchdog_timeout", o.guard.watchdog_timeout},
                    {"ramp_time", o.guard.ramp_time}}},
                  {"tactile", {{"pitch", o.tactile.pitch}, {"max_force", o.tactile.max_force}}},
                  {"workspace_offset", Vec(o.workspace_offset)}};
  j["summary"] = SummaryJson(info, loop);

  nlohmann::json samples;
  samples["every"] = info.record_every;
  auto& tick = samples["tick"] = nlohmann::json::array();
  auto& t = samples["t"] = nlohmann::json::array();
  auto& step = samples["step_us"] = nlohmann::json::array();
  auto& status = samples["step_status"] = nlohmann::json::array();
  auto& flags = samples["flags"] = nlohmann::json::array();
  auto& age = samples["packet_age_us"] = nlohmann::json::array();
  for (const TickRecord& r : records) {
    tick.push_back(r.tick);
    t.push_back(r.sim_time);
    step.push_back(Us(r.step_ns));
    status.push_back(sim::ToString(static_cast<sim::StepStatus>(r.step_status)));
    flags.push_back(r.flags);
    age.push_back(r.packet_age_ns < 0 ? -1.0 : Us(r.packet_age_ns));
  }
  nlohmann::json fingers = nlohmann::json::array();
  for (int k = 0; k < kNumFingers; ++k) {
    nlohmann::json f;
    f["name"] = kFingerNames[k];
    f["in_solver"] = loop.sim_finger(k) >= 0;
    for (const char* key : {"device", "proxy", "force", "cloth_force", "contacts", "tactile_sum"}) {
      f[key] = nlohmann::json::array();
    }
    for (const TickRecord& r : records) {
      f["device"].push_back(Vec(r.device[k]));
      f["proxy"].push_back(Vec(r.proxy[k]));
      f["force"].push_back(Vec(r.force[k]));
      f["cloth_force"].push_back(Vec(r.cloth[k]));
      f["contacts"].push_back(r.contacts[k]);
      f["tactile_sum"].push_back(r.tactile_sum[k]);
    }
    fingers.push_back(std::move(f));
  }
  samples["fingers"] = std::move(fingers);
  j["samples"] = std::move(samples);
  return j;
}

Status WriteJsonFile(const std::string& path, const nlohmann::json& j) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return Error{"cannot write '" + path + "'"};
  out << j.dump() << "\n";
  out.close();
  if (!out) return Error{"failed writing '" + path + "'"};
  return Status::Ok();
}

}  // namespace fabric::client
