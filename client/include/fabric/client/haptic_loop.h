// The 1 kHz haptic loop. It owns the cloth's sim State and, each period: takes the newest
// device packet, advances the virtual coupling of each fingertip, steps the cloth with the proxy
// spheres as the fingertips, reads the contact reactions, and sends the guarded force and the
// tactile frames back. Tick() is one period's work: noexcept, allocation-free, lock-free, no
// waiting on any other thread; Run() calls it on absolute deadlines of CLOCK_MONOTONIC.
#pragma once

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "fabric/client/coupling.h"
#include "fabric/client/datagram_link.h"
#include "fabric/client/force_guard.h"
#include "fabric/client/histogram.h"
#include "fabric/client/packet_filter.h"
#include "fabric/client/protocol.h"
#include "fabric/client/spsc_queue.h"
#include "fabric/client/tactile.h"
#include "fabric/common/result.h"
#include "fabric/sim/model.h"
#include "fabric/sim/scene.h"
#include "fabric/sim/state.h"

namespace fabric::client {

inline constexpr const char* kFingerNames[kNumFingers] = {"index", "thumb"};

struct HapticOptions {
  std::int64_t period_ns = 1'000'000;  // the loop period; must equal the scene's dt
  CouplingOptions coupling;            // its period is set from period_ns
  GuardOptions guard;                  // its period is set from period_ns
  TactileOptions tactile;
  // pad orientation per finger slot: the index pad faces down (-z), the thumb's up (+z), both
  // with the array's columns along the warp (x)
  std::array<PadFrame, kNumFingers> pads = {
      PadFrame{Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(1, 0, 0)},
      PadFrame{Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 0)}};
  double finger_radius = 0.008;  // m, for a finger slot the scene does not define
  Eigen::Vector3d workspace_offset = Eigen::Vector3d::Zero();  // scene = device + offset, m
  int max_datagrams_per_tick = 64;  // bounds the receive work of one period
  // Real-time budget: caps the PCG iterations of each of a step's solves when positive (0 keeps
  // the scene's). A capped step that has not converged is still taken (kNotConverged, counted).
  // The solves after letting go of a contact that drags the cloth (at most three) and the energy
  // guard's rescue of an unconverged step (solver.rescue_iterations) are capped alike.
  int max_solver_iterations = 0;
  // Threads of the solver's step, 1 or 2 (0 keeps the scene's). Two sweep the two halves of
  // the cloth at once; the loop's own thread is one of them.
  int solver_threads = 0;

  bool IsValid(std::string* error) const;
};

inline std::array<Eigen::Vector3d, kNumFingers> ZeroPerFinger() noexcept {
  std::array<Eigen::Vector3d, kNumFingers> zero;
  for (Eigen::Vector3d& v : zero) v.setZero();
  return zero;
}

// What one period did, for the recorder (plain values, copied into the SPSC ring).
struct TickRecord {
  std::int64_t tick = 0;
  std::int64_t wake_ns = 0;           // when the period's work began (MonotonicNs)
  std::int64_t deadline_misses = 0;   // LoopStats::deadline_misses before this period
  double sim_time = 0.0;              // s
  std::int64_t step_ns = 0;           // duration of the solver step
  std::int64_t tick_ns = 0;           // duration of the whole period's work
  std::int32_t step_status = 0;       // sim::StepStatus
  std::uint32_t flags = 0;            // kHost* bits sent
  std::uint32_t device_sequence = 0;  // of the packet acted on (last accepted)
  std::int64_t packet_age_ns = -1;    // since the last accepted packet; -1: none yet
  // (zero until set: Eigen's vectors are not initialised by `{}`)
  std::array<Eigen::Vector3d, kNumFingers> device = ZeroPerFinger();  // device position acted on (scene frame)
  std::array<Eigen::Vector3d, kNumFingers> proxy = ZeroPerFinger();   // proxy sphere centre
  std::array<Eigen::Vector3d, kNumFingers> force = ZeroPerFinger();   // force sent to the device, N
  std::array<Eigen::Vector3d, kNumFingers> cloth = ZeroPerFinger();   // force the cloth exerts on the sphere, N
  std::array<std::int32_t, kNumFingers> contacts{};
  std::array<double, kNumFingers> tactile_sum{};  // N
};

struct LoopStats {
  std::int64_t ticks = 0;
  std::int64_t deadline_misses = 0;  // periods whose work ended after the next deadline
  std::int64_t skipped_periods = 0;  // deadlines passed over to get back on the grid
  std::int64_t watchdog_trips = 0;   // device-silent episodes
  std::int64_t watchdog_ticks = 0;   // periods spent with the device silent
  std::int64_t stalls = 0;           // periods that began more than the watchdog after the last
  std::int64_t rejected_steps = 0;   // solves that failed (indefinite, non-finite)
  std::int64_t recoveries = 0;       // state restored from the checkpoint
  std::int64_t clamped_ticks = 0;
  std::int64_t rate_limited_ticks = 0;
  std::int64_t not_converged_steps = 0;
  std::int64_t energy_corrected_steps = 0;  // kEnergyGrowth: taken, force restarted from zero
  std::int64_t send_failures = 0;
  std::int64_t records_dropped = 0;  // recorder ring full
  double max_force_sent = 0.0;       // N, largest magnitude ever sent
  DurationHistogram step_time;       // solver step
  DurationHistogram tick_time;       // the whole period's work
  DurationHistogram wake_jitter;     // wake-up time minus the deadline
  DurationHistogram device_latency;  // packet accepted -> force sent, host clock
};

class HapticLoop {
 public:
  // Compiles the scene (adding the index and thumb fingertips it lacks, driven live by the
  // proxies, with the other finger's friction and restitution when the scene has one), checks
  // the options (coupling passivity included). Scene finger paths only give the park position.
  // `link` and `records` (may be null) must outlive the loop.
  static Result<std::unique_ptr<HapticLoop>> Create(sim::SceneSpec spec, HapticOptions options,
                                                    DatagramLink* link,
                                                    SpscQueue<TickRecord>* records);

  // One period at monotonic time `now_ns` (any epoch, increasing).
  void Tick(std::int64_t now_ns) noexcept;

  // Ticks on absolute 1 ms deadlines of CLOCK_MONOTONIC until `duration_s` has passed or `stop`
  // becomes true. A period that overruns is counted as a deadline miss; the loop then skips the
  // deadlines already passed (it never bursts to catch up) and counts them.
  void Run(double duration_s, const std::atomic<bool>& stop) noexcept;

  const LoopStats& stats() const { return stats_; }
  const LinkCounters& link_counters() const { return filter_.counters(); }
  const sim::Model& model() const { return model_; }
  const HapticOptions& options() const { return options_; }
  const HostCommand& last_command() const { return command_; }
  const std::array<TactileFrame, kNumFingers>& tactile() const { return tactile_; }
  // The sim finger index of a device slot, or -1 when the compiled State has none for it.
  int sim_finger(int slot) const { return sim_finger_[slot]; }

  // Tests reach into the state to inject faults (a NaN position) and read contacts.
  sim::State& mutable_state_for_test() { return state_; }

 private:
  HapticLoop(sim::Model model, HapticOptions options, DatagramLink* link,
             SpscQueue<TickRecord>* records);
  void ReceiveNewest(std::int64_t now_ns) noexcept;
  bool StepCloth(TickRecord& record) noexcept;  // false when the solve failed
  void Recover() noexcept;
  void SeparateProxies() noexcept;

  sim::Model model_;
  sim::State state_;
  HapticOptions options_;
  DatagramLink* link_;
  SpscQueue<TickRecord>* records_;

  PacketFilter<DeviceState> filter_;
  DeviceState device_{};
  bool have_device_ = false;
  bool watchdog_expired_ = false;
  std::int64_t last_packet_ns_ = 0;
  std::int64_t tick_ = 0;
  std::int64_t last_tick_ns_ = 0;

  std::array<VirtualCoupling, kNumFingers> coupling_;
  std::array<int, kNumFingers> sim_finger_{-1, -1};
  std::array<Eigen::Vector3d, kNumFingers> park_{};         // proxy rest until a device sample
  std::array<Eigen::Vector3d, kNumFingers> cloth_force_{};  // from the last good step
  std::array<Eigen::Vector3d, kNumFingers> sent_{};         // last force sent
  std::array<double, kNumFingers> grip_{};                  // pinch squeeze from the coupling, N
  std::array<double, kNumFingers> radius_{};                // sphere radius per slot, m
  std::array<TactileFrame, kNumFingers> tactile_{};
  ForceGuard guard_;
  HostCommand command_{};
  std::array<std::uint8_t, kMaxDatagramSize> rx_{};
  std::array<std::uint8_t, kHostCommandSize> tx_{};

  Eigen::VectorXd checkpoint_x_;  // last known-good positions (3 nv)
  LoopStats stats_;
};

}  // namespace fabric::client
