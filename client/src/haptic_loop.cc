#include "fabric/client/haptic_loop.h"

#include <algorithm>
#include <cmath>

#include "fabric/client/clock.h"
#include "fabric/sim/step.h"

namespace fabric::client {

namespace {

Eigen::Vector3d ToEigen(const Vec3f64& v) { return {v.x, v.y, v.z}; }
Vec3f64 ToWire(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

constexpr std::uint32_t kTrackedBit[kNumFingers] = {kIndexTracked, kThumbTracked};
constexpr int kCheckpointEvery = 32;  // periods between copies of known-good positions
constexpr std::int64_t kMaxCouplingPeriods = 4;

}  // namespace

bool HapticOptions::IsValid(std::string* error) const {
  if (period_ns < 100'000 || period_ns > 100'000'000) {
    if (error) *error = "period must be between 0.1 and 100 ms";
    return false;
  }
  if (!coupling.IsValid(error) || !guard.IsValid(error) || !tactile.IsValid(error)) return false;
  for (const PadFrame& pad : pads) {
    if (!pad.IsValid(error)) return false;
  }
  if (!(std::isfinite(finger_radius) && finger_radius > 0.0 && finger_radius <= 0.1)) {
    if (error) *error = "finger radius must be in (0, 0.1] m";
    return false;
  }
  if (!workspace_offset.allFinite()) {
    if (error) *error = "workspace offset must be finite";
    return false;
  }
  if (max_solver_iterations < 0) {
    if (error) *error = "max solver iterations must be 0 (the scene's) or positive";
    return false;
  }
  if (solver_threads < 0 || solver_threads > 2) {
    if (error) *error = "solver threads must be 0 (the scene's), 1 or 2";
    return false;
  }
  if (max_datagrams_per_tick < 1) {
    if (error) *error = "max datagrams per tick must be at least 1";
    return false;
  }
  return true;
}

Result<std::unique_ptr<HapticLoop>> HapticLoop::Create(sim::SceneSpec spec, HapticOptions options,
                                                       DatagramLink* link,
                                                       SpscQueue<TickRecord>* records) {
  if (link == nullptr) return Error{"haptic loop: no device link"};
  const double period = static_cast<double>(options.period_ns) * 1e-9;
  options.coupling.period = period;
  options.guard.period = period;
  std::string error;
  if (!options.IsValid(&error)) return Error{"haptic options: " + error};
  // the cloth advances one period per tick, or the device would feel it run fast or slow
  if (std::fabs(spec.dt - period) > 1e-12) {
    return Error{"scene dt = " + std::to_string(spec.dt) + " s must equal the loop period " +
                 std::to_string(period) + " s"};
  }
  // park position of a finger the scene does not define: above the cloth, apart
  Eigen::Vector3d lo =
      spec.mesh.positions.empty() ? Eigen::Vector3d::Zero() : spec.mesh.positions[0];
  Eigen::Vector3d hi = lo;
  for (const auto& p : spec.mesh.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  if (options.max_solver_iterations > 0) {
    spec.solver.max_iterations =
        std::min(spec.solver.max_iterations, options.max_solver_iterations);
    // the energy guard's rescue of an unconverged step stays within the same budget again, so
    // that a guarded step costs at most two capped solves (then it damps instead)
    spec.solver.rescue_iterations =
        std::min(spec.solver.rescue_iterations, options.max_solver_iterations);
  }
  if (options.solver_threads > 0) spec.solver.threads = options.solver_threads;
  // a finger the scene lacks takes the other finger's contact properties (one hand, one skin)
  const sim::FingerSpec* scene_finger = spec.fingers.empty() ? nullptr : &spec.fingers.front();
  const sim::FingerSpec skin = scene_finger ? *scene_finger : sim::FingerSpec{};
  std::array<Eigen::Vector3d, kNumFingers> park;
  for (int k = 0; k < kNumFingers; ++k) {
    park[k] = centre + Eigen::Vector3d(0.0, 0.0, hi.z() - centre.z() + 0.05 + 0.05 * k);
    auto it = std::find_if(spec.fingers.begin(), spec.fingers.end(),
                           [&](const sim::FingerSpec& f) { return f.name == kFingerNames[k]; });
    if (it == spec.fingers.end()) {
      sim::FingerSpec finger;
      finger.name = kFingerNames[k];
      finger.radius = options.finger_radius;
      finger.friction_static = skin.friction_static;
      finger.friction_kinetic = skin.friction_kinetic;
      finger.restitution = skin.restitution;
      finger.path.push_back(sim::Keyframe{0.0, park[k]});
      spec.fingers.push_back(finger);
    } else if (!it->path.empty()) {
      park[k] = it->path.front().center;
    }
  }
  auto model = sim::Compile(spec);
  if (!model) return Error{"scene: " + model.error()};
  std::unique_ptr<HapticLoop> loop(
      new HapticLoop(std::move(model.value()), options, link, records));
  // map device slots to the State's fingers (the spec's order; absent while sim has no contact)
  for (int k = 0; k < kNumFingers; ++k) {
    for (std::size_t j = 0; j < spec.fingers.size(); ++j) {
      if (spec.fingers[j].name == kFingerNames[k] && j < loop->state_.fingers.size()) {
        loop->sim_finger_[k] = static_cast<int>(j);
      }
    }
    loop->park_[k] = park[k];
    for (const sim::FingerSpec& f : spec.fingers) {
      if (f.name == kFingerNames[k]) loop->radius_[k] = f.radius;
    }
    loop->coupling_[k].Reset(park[k], Eigen::Vector3d::Zero());
  }
  return loop;
}

HapticLoop::HapticLoop(sim::Model model, HapticOptions options, DatagramLink* link,
                       SpscQueue<TickRecord>* records)
    : model_(std::move(model)),
      state_(sim::MakeState(model_)),
      options_(options),
      link_(link),
      records_(records),
      coupling_{VirtualCoupling(options.coupling), VirtualCoupling(options.coupling)},
      guard_(options.guard),
      checkpoint_x_(state_.x) {
  for (int k = 0; k < kNumFingers; ++k) {
    cloth_force_[k].setZero();
    sent_[k].setZero();
  }
}

void HapticLoop::ReceiveNewest(std::int64_t now_ns) noexcept {
  const DeviceState before = device_;
  bool accepted = false;
  for (int n = 0; n < options_.max_datagrams_per_tick; ++n) {
    const long size = link_->Receive(rx_);
    if (size < 0) break;
    // a datagram longer than the buffer was truncated: hand over the whole buffer, which is
    // longer than any packet and so counted as the wrong size
    const std::size_t length = std::min<std::size_t>(static_cast<std::size_t>(size), rx_.size());
    DeviceState packet;
    if (filter_.Offer(std::span<const std::uint8_t>(rx_.data(), length), packet) ==
        Verdict::kAccepted) {
      device_ = packet;  // each accepted packet is newer than the one before
      accepted = true;
    }
  }
  if (!accepted) return;
  last_packet_ns_ = now_ns;
  for (int k = 0; k < kNumFingers; ++k) {
    const bool was_tracked = have_device_ && (before.status & kTrackedBit[k]);
    const bool tracked = device_.status & kTrackedBit[k];
    // a finger seen for the first time starts with its proxy on the device: no initial force
    if (tracked && !was_tracked) {
      coupling_[k].Reset(ToEigen(device_.position[k]) + options_.workspace_offset,
                         ToEigen(device_.velocity[k]));
    }
  }
  have_device_ = true;
}

bool HapticLoop::StepCloth(TickRecord& record) noexcept {
  for (int k = 0; k < kNumFingers; ++k) {
    const int j = sim_finger_[k];
    if (j < 0) continue;
    state_.fingers[j].center = coupling_[k].proxy_position();
    state_.fingers[j].velocity = coupling_[k].proxy_velocity();
    state_.fingers[j].grip = grip_[k];
  }
  const std::int64_t t0 = MonotonicNs();
  const sim::StepStatus status = sim::Step(model_, state_);
  record.step_ns = MonotonicNs() - t0;
  stats_.step_time.Add(record.step_ns);
  record.step_status = static_cast<std::int32_t>(status);
  if (status == sim::StepStatus::kNotConverged) ++stats_.not_converged_steps;
  if (status == sim::StepStatus::kEnergyGrowth) ++stats_.energy_corrected_steps;
  // an energy-corrected step was taken (its state is finite and its energy within the guard's
  // budget); Tick restarts the force from zero after it
  bool ok = status == sim::StepStatus::kOk || status == sim::StepStatus::kNotConverged ||
            status == sim::StepStatus::kEnergyGrowth;
  for (int k = 0; k < kNumFingers && ok; ++k) {
    const int j = sim_finger_[k];
    if (j >= 0 && !state_.fingers[j].force.allFinite()) ok = false;
  }
  // a step that was taken can still have produced a non-finite state
  if (ok && (!state_.x.allFinite() || !state_.v.allFinite())) ok = false;
  return ok;
}

void HapticLoop::Recover() noexcept {
  // positions from the last checkpoint if the current ones are bad; velocities to rest, so
  // the step that failed is not simply repeated with the motion that led to it
  if (!state_.x.allFinite()) {
    state_.x = checkpoint_x_;  // same size: a copy, no allocation
    ++stats_.recoveries;
  }
  state_.v.setZero();
  state_.dv.setZero();
  state_.dv_before.setZero();
  state_.reaction.setZero();
  for (int k = 0; k < kNumFingers; ++k) cloth_force_[k].setZero();
}

void HapticLoop::SeparateProxies() noexcept {
  // the cloth has no thickness, so nothing in the solver keeps two fingertips apart: closing a
  // pinch would let the spheres pass through each other and the squeeze would never build up.
  // Solid fingertips meet at the sum of their radii; the proxies stop there and the coupling
  // springs stretch as the hand keeps closing, which is the grip the solver is given
  const Eigen::Vector3d d = coupling_[1].proxy_position() - coupling_[0].proxy_position();
  const double distance = d.norm();
  const double contact = radius_[0] + radius_[1];
  if (!(distance < contact) || distance <= 0.0) return;
  const Eigen::Vector3d n = d / distance;
  const double closing = (coupling_[1].proxy_velocity() - coupling_[0].proxy_velocity()).dot(n);
  const Eigen::Vector3d dv =
      closing < 0.0 ? Eigen::Vector3d(0.5 * closing * n) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d shift = 0.5 * (contact - distance) * n;
  coupling_[0].Displace(-shift, dv);
  coupling_[1].Displace(shift, -dv);
}

void HapticLoop::Tick(std::int64_t now_ns) noexcept {
  const std::int64_t tick_start = MonotonicNs();
  TickRecord record;
  record.tick = tick_;
  record.wake_ns = now_ns;
  record.deadline_misses = stats_.deadline_misses;
  std::uint32_t flags = 0;

  // real time since the last period (the nominal period on the first)
  const std::int64_t elapsed =
      tick_ == 0 ? options_.period_ns : std::max<std::int64_t>(now_ns - last_tick_ns_, 0);
  last_tick_ns_ = now_ns;

  // newest device packet, watchdog
  ReceiveNewest(now_ns);
  const auto watchdog_ns = static_cast<std::int64_t>(options_.guard.watchdog_timeout * 1e9);
  const bool fresh = have_device_ && now_ns - last_packet_ns_ <= watchdog_ns;
  if (!have_device_) flags |= kHostNoDevice;
  if (have_device_ && !fresh) {
    flags |= kHostWatchdog;
    ++stats_.watchdog_ticks;
    if (!watchdog_expired_) {
      ++stats_.watchdog_trips;
      // a device that comes back may have restarted its sequence numbers
      filter_.Resync();
    }
  }
  watchdog_expired_ = have_device_ && !fresh;
  guard_.UpdateGain(fresh, static_cast<double>(elapsed) * 1e-9);
  // the loop itself stalled for longer than the watchdog (the OS took the core): the proxies
  // lag a device that kept moving, so the force restarts from zero through the soft start
  // instead of rendering that lag at full gain
  if (tick_ > 0 && elapsed > watchdog_ns) {
    ++stats_.stalls;
    guard_.Trip();
  }

  // virtual coupling: proxies follow the device (its last position, at rest, while silent).
  // The proxy advances by the real time since the last period, capped at four periods: after a
  // missed deadline the device has moved on in real time, and a proxy stepped by the nominal
  // period would lag and render the lag as a force. (A late update is a delay, which the
  // passivity condition does not cover: that is why deadline misses are counted and reported.)
  const double coupling_h = static_cast<double>(std::clamp<std::int64_t>(
                                elapsed, 1, kMaxCouplingPeriods * options_.period_ns)) *
                            1e-9;
  std::array<Eigen::Vector3d, kNumFingers> desired;
  for (int k = 0; k < kNumFingers; ++k) {
    desired[k].setZero();
    const bool tracked = have_device_ && (device_.status & kTrackedBit[k]);
    record.device[k] = ToEigen(device_.position[k]) + options_.workspace_offset;
    if (!tracked) continue;
    const Eigen::Vector3d velocity = fresh ? ToEigen(device_.velocity[k]) : Eigen::Vector3d::Zero();
    desired[k] = coupling_[k].Advance(record.device[k], velocity, cloth_force_[k], coupling_h);
  }
  // pinch squeeze for the solver: the part of each coupling force (on the proxy, -desired)
  // that presses it towards the other finger; zero unless both fingers are tracked
  const bool both =
      have_device_ && (device_.status & kTrackedBit[0]) && (device_.status & kTrackedBit[1]);
  if (both) {
    SeparateProxies();
    for (int k = 0; k < kNumFingers; ++k) {
      const Eigen::Vector3d velocity =
          fresh ? ToEigen(device_.velocity[k]) : Eigen::Vector3d::Zero();
      desired[k] = coupling_[k].DeviceForce(record.device[k], velocity);
    }
  }
  for (int k = 0; k < kNumFingers; ++k) {
    grip_[k] = 0.0;
    if (!both) continue;
    const Eigen::Vector3d towards =
        coupling_[1 - k].proxy_position() - coupling_[k].proxy_position();
    const double gap = towards.norm();
    if (gap > 0.0)
      grip_[k] = std::clamp(-desired[k].dot(towards) / gap, 0.0, options_.guard.max_force);
  }

  // cloth step with the proxies as the fingertips
  const bool solved = StepCloth(record);
  // the solver had to correct this step's energy: its motion (and so the cloth force) is not
  // the dynamics the user should feel, so the force restarts from zero through the soft start,
  // as after a rejected solve, and neither the proxies nor the tactile frames take the cloth
  // force of this step; the corrected state is kept
  const bool corrected = solved && state_.last_status == sim::StepStatus::kEnergyGrowth;
  if (!solved) {
    ++stats_.rejected_steps;
    flags |= kHostSolveRejected;
    guard_.Trip();
    Recover();
  } else {
    if (corrected) {
      flags |= kHostEnergyCorrected;
      guard_.Trip();
    }
    for (int k = 0; k < kNumFingers; ++k) {
      const int j = sim_finger_[k];
      cloth_force_[k] = j >= 0 && !corrected ? state_.fingers[j].force : Eigen::Vector3d::Zero();
    }
    if (tick_ % kCheckpointEvery == 0) checkpoint_x_ = state_.x;
  }

  // guarded forces and tactile frames
  bool clamped = false, limited = false;
  for (int k = 0; k < kNumFingers; ++k) {
    const GuardResult g = solved ? guard_.Apply(desired[k], sent_[k]) : GuardResult{};
    sent_[k] = g.force;
    clamped |= g.clamped;
    limited |= g.rate_limited;
    stats_.max_force_sent = std::max(stats_.max_force_sent, g.force.norm());
    const int j = sim_finger_[k];
    if (solved && !corrected && j >= 0) {
      const auto& finger = state_.fingers[j];
      RenderTactile(options_.tactile, options_.pads[k], finger.center, finger.force,
                    finger.contacts, state_.x, state_.reaction, tactile_[k]);
      record.contacts[k] = static_cast<std::int32_t>(finger.contacts.size());
    } else {
      tactile_[k] = TactileFrame{};
    }
    if (tactile_[k].saturated) flags |= kHostTactileSaturated;
    command_.force[k] = ToWire(sent_[k]);
    command_.tactile[k] = ToLevels(options_.tactile, tactile_[k]);
    record.proxy[k] = coupling_[k].proxy_position();
    record.force[k] = sent_[k];
    record.cloth[k] = cloth_force_[k];
    double sum = 0.0;
    for (double f : tactile_[k].force) sum += f;
    record.tactile_sum[k] = sum;
  }
  if (clamped) {
    flags |= kHostForceClamped;
    ++stats_.clamped_ticks;
  }
  if (limited) {
    flags |= kHostRateLimited;
    ++stats_.rate_limited_ticks;
  }

  // send: every period, also before the first device packet (the device learns its host)
  command_.sequence = static_cast<std::uint32_t>(tick_);
  command_.flags = flags;
  command_.echo_sequence = device_.sequence;
  command_.echo_device_time_ns = device_.device_time_ns;
  const std::int64_t send_ns = MonotonicNs();
  command_.host_time_ns = static_cast<std::uint64_t>(send_ns);
  const std::size_t size = Encode(command_, tx_);
  if (!link_->Send(std::span<const std::uint8_t>(tx_.data(), size))) ++stats_.send_failures;
  if (have_device_ && fresh && last_packet_ns_ == now_ns) {
    stats_.device_latency.Add(send_ns - tick_start);
  }

  // record
  record.sim_time = state_.time;
  record.flags = flags;
  record.device_sequence = device_.sequence;
  record.packet_age_ns = have_device_ ? now_ns - last_packet_ns_ : -1;
  record.tick_ns = MonotonicNs() - tick_start;
  stats_.tick_time.Add(record.tick_ns);
  if (records_ && !records_->Push(record)) ++stats_.records_dropped;
  ++stats_.ticks;
  ++tick_;
}

void HapticLoop::Run(double duration_s, const std::atomic<bool>& stop) noexcept {
  const std::int64_t period = options_.period_ns;
  const std::int64_t start = MonotonicNs();
  const std::int64_t end = start + static_cast<std::int64_t>(duration_s * 1e9);
  std::int64_t deadline = start + period;
  while (!stop.load(std::memory_order_relaxed)) {
    SleepUntilNs(deadline);
    const std::int64_t woke = MonotonicNs();
    if (woke >= end) break;
    stats_.wake_jitter.Add(woke - deadline);
    Tick(woke);
    const std::int64_t done = MonotonicNs();
    // the next deadline; after an overrun, the first one still ahead
    deadline += period;
    if (done > deadline) {
      ++stats_.deadline_misses;
      const std::int64_t behind = (done - deadline) / period + 1;
      stats_.skipped_periods += behind;
      deadline += behind * period;
    }
  }
}

}  // namespace fabric::client
