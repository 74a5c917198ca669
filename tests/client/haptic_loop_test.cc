// The haptic loop on a fake link with synthetic time: watchdog, fault handling, packet hygiene.
// Time is passed to Tick, so nothing here depends on how fast the machine is.
#include "fabric/client/haptic_loop.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "fake_link.h"
#include "test_scenes.h"

namespace fabric::client {
namespace {

using testing::DeviceAt;
using testing::FakeLink;

constexpr std::int64_t kMs = 1'000'000;

struct Fixture {
  FakeLink link;
  SpscQueue<TickRecord> records{1 << 14};
  std::unique_ptr<HapticLoop> loop;
  std::int64_t now = 1'000 * kMs;

  explicit Fixture(HapticOptions options = {}) : Fixture(testing::SmallScene(), options) {}
  Fixture(const sim::SceneSpec& spec, HapticOptions options) {
    auto created = HapticLoop::Create(spec, options, &link, &records);
    EXPECT_TRUE(created.ok()) << (created.ok() ? "" : created.error());
    loop = std::move(created.value());
  }
  void Tick() {
    loop->Tick(now);
    now += kMs;
  }
  HostCommand Last() const {
    HostCommand c;
    EXPECT_TRUE(link.LastCommand(c));
    return c;
  }
  std::vector<TickRecord> Drain() {
    std::vector<TickRecord> out;
    TickRecord r;
    while (records.Pop(r)) out.push_back(r);
    return out;
  }
};

Eigen::Vector3d Force(const HostCommand& c, int k) {
  return {c.force[k].x, c.force[k].y, c.force[k].z};
}

// 20 Hz, 5 mm wiggle far above the cloth: the proxy's inertia gives a coupling force without
// contact
Eigen::Vector3d Wiggle(double t) {
  const double w = 2 * std::numbers::pi * 20;
  return {0.05 + 0.005 * std::sin(w * t), 0.05, 0.15};
}
Eigen::Vector3d WiggleRate(double t) {
  const double w = 2 * std::numbers::pi * 20;
  return {0.005 * w * std::cos(w * t), 0, 0};
}

TEST(HapticLoop, SendsZeroForceAndNoDeviceFlagBeforeTheFirstPacket) {
  Fixture f;
  for (int i = 0; i < 5; ++i) f.Tick();
  EXPECT_EQ(f.link.sent(), 5);  // it talks first, so the device can learn its host
  const HostCommand c = f.Last();
  EXPECT_TRUE(c.flags & kHostNoDevice);
  EXPECT_EQ(Force(c, 0).norm(), 0.0);
  EXPECT_EQ(c.sequence, 4u);
}

TEST(HapticLoop, WatchdogRampsTheForceToZeroAndRecovers) {
  HapticOptions o;
  Fixture f(o);
  const double timeout = o.guard.watchdog_timeout, ramp = o.guard.ramp_time;
  // 300 ms of device packets
  std::uint32_t seq = 0;
  double peak = 0;
  for (int i = 0; i < 300; ++i) {
    const double t = i * 1e-3;
    f.link.PushDevice(DeviceAt(seq++, Wiggle(t), WiggleRate(t)));
    f.Tick();
    EXPECT_FALSE(f.Last().flags & kHostWatchdog);
    peak = std::max(peak, Force(f.Last(), 0).norm());
  }
  ASSERT_GT(peak, 0.01) << "the wiggle must give a force for the ramp to act on";
  // silence: the force may continue until the timeout, then falls under the ramp's envelope
  for (int i = 1; i <= 150; ++i) {
    f.Tick();
    const double silent = i * 1e-3;  // time since the last packet at the next tick's start
    const HostCommand c = f.Last();
    const double envelope = std::clamp(1.0 - (silent - timeout) / ramp, 0.0, 1.0);
    if (silent > timeout + 1e-9) {
      EXPECT_TRUE(c.flags & kHostWatchdog) << i;
      EXPECT_LE(Force(c, 0).norm(), o.guard.max_force * envelope + 1e-12) << i;
    } else {
      EXPECT_FALSE(c.flags & kHostWatchdog) << i;
    }
    if (silent > timeout + ramp + 1e-9) {
      EXPECT_EQ(Force(c, 0).norm(), 0.0) << i;
    }
  }
  EXPECT_EQ(f.loop->stats().watchdog_trips, 1);
  // packets return (a restarted device, its sequence numbers from 0): accepted, flag cleared
  seq = 0;
  double after = 0;
  for (int i = 0; i < 200; ++i) {
    const double t = 0.45 + i * 1e-3;
    f.link.PushDevice(DeviceAt(seq++, Wiggle(t), WiggleRate(t)));
    f.Tick();
    after = std::max(after, Force(f.Last(), 0).norm());
  }
  EXPECT_FALSE(f.Last().flags & kHostWatchdog);
  EXPECT_GT(after, 0.01);
  EXPECT_EQ(f.loop->link_counters().stale, 0u);
}

TEST(HapticLoop, NonFiniteSolveSendsZeroFlagsItAndRecoversTheState) {
  Fixture f;
  std::uint32_t seq = 0;
  for (int i = 0; i < 100; ++i) {
    const double t = i * 1e-3;
    f.link.PushDevice(DeviceAt(seq++, Wiggle(t), WiggleRate(t)));
    f.Tick();
  }
  ASSERT_GT(Force(f.Last(), 0).norm(), 0.0);
  // a NaN appears in the cloth (as a failed computation would leave it)
  f.loop->mutable_state_for_test().x[3 * 20 + 2] = std::numeric_limits<double>::quiet_NaN();
  f.link.PushDevice(DeviceAt(seq++, Wiggle(0.1), WiggleRate(0.1)));
  f.Tick();
  HostCommand c = f.Last();
  EXPECT_TRUE(c.flags & kHostSolveRejected);
  EXPECT_EQ(Force(c, 0), Eigen::Vector3d::Zero());
  EXPECT_EQ(Force(c, 1), Eigen::Vector3d::Zero());
  for (auto level : c.tactile[0]) EXPECT_EQ(level, 0);
  EXPECT_EQ(f.loop->stats().rejected_steps, 1);
  EXPECT_EQ(f.loop->stats().recoveries, 1);
  EXPECT_TRUE(f.loop->mutable_state_for_test().x.allFinite());
  // the loop carries on: solves succeed, force ramps back in (soft start)
  for (int i = 0; i < 100; ++i) {
    const double t = 0.101 + i * 1e-3;
    f.link.PushDevice(DeviceAt(seq++, Wiggle(t), WiggleRate(t)));
    f.Tick();
    EXPECT_FALSE(f.Last().flags & kHostSolveRejected) << i;
  }
  EXPECT_EQ(f.loop->stats().rejected_steps, 1);
  EXPECT_GT(Force(f.Last(), 0).norm(), 0.0);
  for (const TickRecord& r : f.Drain()) {
    EXPECT_TRUE(r.force[0].allFinite());
    EXPECT_LE(r.force[0].norm(), HapticOptions{}.guard.max_force);
  }
}

TEST(HapticLoop, AnEnergyCorrectedStepSendsZeroAndFlagsItButKeepsTheState) {
  // a column of slivers 1e-5 m wide at the real-time cap of 20 PCG iterations: the capped solves
  // pump energy into the cloth and the solver's energy guard corrects steps (kEnergyGrowth)
  sim::SceneSpec spec = testing::SmallScene(16, 0.2);
  spec.material.stretch = {500.0, 400.0, 40.0, 0.3};
  spec.material.bend = sim::BendingRigidity{1.5e-5, 1.2e-5};
  for (int j = 0; j < 16; ++j) spec.mesh.positions[7 + 16 * j].x() = spec.mesh.positions[8 + 16 * j].x() - 1e-5;
  HapticOptions options;
  options.max_solver_iterations = 20;
  Fixture f(spec, options);
  std::uint32_t seq = 0;
  std::vector<TickRecord> records;
  for (int i = 0; i < 400; ++i) {
    const double t = i * 1e-3;
    f.link.PushDevice(DeviceAt(seq++, Wiggle(t) + Eigen::Vector3d(0.05, 0.05, 0.0), WiggleRate(t)));
    f.Tick();
    for (const TickRecord& r : f.Drain()) records.push_back(r);
  }
  HapticLoop& loop = *f.loop;
  long corrected = 0, rendered = 0;
  for (const TickRecord& r : records) {
    const bool energy = r.step_status == static_cast<std::int32_t>(sim::StepStatus::kEnergyGrowth);
    EXPECT_EQ(energy, (r.flags & kHostEnergyCorrected) != 0) << r.tick;
    if (!energy) {
      rendered += r.force[0].norm() > 0.0 ? 1 : 0;
      continue;
    }
    ++corrected;
    for (int k = 0; k < kNumFingers; ++k) {
      EXPECT_EQ(r.force[k], Eigen::Vector3d::Zero()) << r.tick;  // nothing of that step is sent
      EXPECT_EQ(r.cloth[k], Eigen::Vector3d::Zero()) << r.tick;  // nor fed to the proxies
    }
  }
  EXPECT_GT(corrected, 0) << "the guard never fired: the reproduction is stale";
  EXPECT_GT(rendered, 0);
  EXPECT_EQ(loop.stats().energy_corrected_steps, corrected);
  EXPECT_EQ(loop.stats().rejected_steps, 0);  // taken, not rejected: the state is kept
  EXPECT_TRUE(loop.mutable_state_for_test().x.allFinite());
}

TEST(HapticLoop, FakeLinkDropsDuplicatesAndReordersAndOnlyNewerPacketsAreActedOn) {
  Fixture f;
  // the device moves steadily along x: x = 1e-4 * sequence, so acting on an older packet would
  // show as a step back in the recorded device position
  auto at = [](std::uint32_t s) { return Eigen::Vector3d(0.02 + 1e-4 * s, 0.05, 0.15); };
  std::uint32_t dropped = 0, duplicated = 0, reordered = 0;
  DeviceState held;
  bool holding = false;
  for (std::uint32_t s = 0; s < 600; ++s) {
    const DeviceState p = DeviceAt(s, at(s));
    const bool plain = s >= 590;  // the last ones arrive in order, so nothing stays held
    if (plain) {
      f.link.PushDevice(p);
      if (holding) {
        f.link.PushDevice(held);
        holding = false;
        ++reordered;
      }
    } else if (s % 7 == 3) {
      ++dropped;  // lost
    } else if (s % 11 == 5) {
      held = p;  // held back: delivered after the next one
      holding = true;
    } else {
      f.link.PushDevice(p);
      if (holding) {
        f.link.PushDevice(held);
        holding = false;
        ++reordered;
      }
      if (s % 13 == 0) {
        f.link.PushDevice(p);
        ++duplicated;
      }
    }
    f.Tick();
  }
  const LinkCounters& c = f.loop->link_counters();
  EXPECT_EQ(c.duplicate, duplicated);
  EXPECT_EQ(c.stale, reordered);
  EXPECT_EQ(c.accepted, 600u - dropped - reordered);
  double last_x = -1;
  for (const TickRecord& r : f.Drain()) {
    if (r.packet_age_ns < 0) continue;
    EXPECT_GE(r.device[0].x(), last_x - 1e-15) << "acted on an older packet at tick " << r.tick;
    last_x = r.device[0].x();
  }
  EXPECT_NEAR(last_x, at(599).x(), 1e-12);
}

TEST(HapticLoop, CorruptPacketsAreCountedAndNeverActedOn) {
  Fixture f;
  const Eigen::Vector3d good(0.05, 0.05, 0.15), poison(0.05, 0.05, 1.15);
  for (std::uint32_t s = 0; s < 300; ++s) {
    f.link.PushDevice(DeviceAt(2 * s, good));
    // every corrupted one carries a position 1 m away and a newer sequence number
    std::array<std::uint8_t, kDeviceStateSize> b{};
    DeviceState bad = DeviceAt(2 * s + 1, poison);
    switch (s % 5) {
      case 0:
        Encode(bad, b);
        b[1] ^= 0x10;
        f.link.Push(b);
        break;  // magic
      case 1:
        Encode(bad, b);
        b[5] = 7;
        f.link.Push(b);
        break;  // version
      case 2:
        Encode(bad, b);
        f.link.Push(std::span(b.data(), b.size() - 8));
        break;  // size
      case 3:
        bad.velocity[0].y = std::numeric_limits<double>::infinity();
        Encode(bad, b);
        f.link.Push(b);
        break;  // non-finite
      case 4:
        bad.position[0].z = 12.0;
        Encode(bad, b);
        f.link.Push(b);
        break;  // absurd
    }
    f.Tick();
  }
  const LinkCounters& c = f.loop->link_counters();
  EXPECT_EQ(c.accepted, 300u);
  EXPECT_EQ(c.dropped(), 300u);
  for (DecodeError e :
       {DecodeError::kWrongMagic, DecodeError::kWrongVersion, DecodeError::kWrongSize,
        DecodeError::kNonFinite, DecodeError::kOutOfRange}) {
    EXPECT_EQ(c.malformed[static_cast<int>(e)], 60u) << ToString(e);
  }
  for (const TickRecord& r : f.Drain()) {
    if (r.packet_age_ns >= 0) {
      EXPECT_LT((r.device[0] - good).norm(), 1e-12) << r.tick;
    }
    EXPECT_LT(r.proxy[0].z(), 0.5) << r.tick;
  }
}

TEST(HapticLoop, AStalledLoopRestartsTheForceFromZero) {
  Fixture f;
  std::uint32_t seq = 0;
  for (int i = 0; i < 200; ++i) {
    const double t = i * 1e-3;
    f.link.PushDevice(DeviceAt(seq++, Wiggle(t), WiggleRate(t)));
    f.Tick();
  }
  ASSERT_GT(Force(f.Last(), 0).norm(), 0.0);
  // the loop is not scheduled for 200 ms while the device moves on 2 cm: its packets wait in
  // the socket, the newest is taken at once, and the lag must not be rendered at full force
  f.now += 200 * kMs;
  f.link.PushDevice(DeviceAt(seq++, Wiggle(0.4) + Eigen::Vector3d(0.02, 0, 0), WiggleRate(0.4)));
  f.Tick();
  EXPECT_EQ(f.loop->stats().stalls, 1);
  EXPECT_EQ(Force(f.Last(), 0).norm(), 0.0);
  // and it comes back within the soft start
  for (int i = 0; i < 100; ++i) {
    const double t = 0.4 + i * 1e-3;
    f.link.PushDevice(DeviceAt(seq++, Wiggle(t) + Eigen::Vector3d(0.02, 0, 0), WiggleRate(t)));
    f.Tick();
  }
  EXPECT_GT(Force(f.Last(), 0).norm(), 0.0);
}

TEST(HapticLoop, CreateChecksPassivityAndTheTimeStep) {
  FakeLink link;
  HapticOptions o;
  o.coupling.stiffness = 2000.0;  // k T / 2 = 1 N s/m > 0.5
  auto bad = HapticLoop::Create(testing::SmallScene(), o, &link, nullptr);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("not passive"), std::string::npos) << bad.error();
  sim::SceneSpec spec = testing::SmallScene();
  spec.dt = 2e-3;
  auto slow = HapticLoop::Create(spec, HapticOptions{}, &link, nullptr);
  ASSERT_FALSE(slow.ok());
  EXPECT_NE(slow.error().find("dt"), std::string::npos) << slow.error();
}

TEST(HapticLoop, SolverThreadsOverrideTheScenesOnlyWhenGiven) {
  FakeLink link;
  HapticOptions o;
  auto scene_s = HapticLoop::Create(testing::SmallScene(), o, &link, nullptr);
  ASSERT_TRUE(scene_s.ok()) << scene_s.error();
  EXPECT_EQ((*scene_s)->model().solver.threads, 1);
  o.solver_threads = 2;
  auto two = HapticLoop::Create(testing::SmallScene(), o, &link, nullptr);
  ASSERT_TRUE(two.ok()) << two.error();
  EXPECT_EQ((*two)->model().solver.threads, 2);
  o.solver_threads = 3;
  auto bad = HapticLoop::Create(testing::SmallScene(), o, &link, nullptr);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("solver threads"), std::string::npos) << bad.error();
}

TEST(HapticLoop, EveryForceSentIsFiniteAndWithinTheClamp) {
  HapticOptions o;
  o.guard.max_force = 0.05;  // low, so the wiggle hits it
  Fixture f(o);
  std::uint32_t seq = 0;
  bool clamped = false;
  for (int i = 0; i < 500; ++i) {
    const double t = i * 1e-3;
    // large, fast jumps: 2 cm steps every 50 ms
    Eigen::Vector3d p = Wiggle(t) + Eigen::Vector3d(0.02 * ((i / 50) % 2), 0, 0);
    f.link.PushDevice(DeviceAt(seq++, p, WiggleRate(t)));
    f.Tick();
    const HostCommand c = f.Last();
    for (int k = 0; k < kNumFingers; ++k) {
      ASSERT_TRUE(Force(c, k).allFinite());
      EXPECT_LE(Force(c, k).norm(), 0.05 + 1e-12);
    }
    clamped |= (c.flags & kHostForceClamped) != 0;
  }
  EXPECT_TRUE(clamped);
  EXPECT_GT(f.loop->stats().clamped_ticks, 0);
}

}  // namespace
}  // namespace fabric::client
