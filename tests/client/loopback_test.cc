// End to end over real UDP on 127.0.0.1: the haptic loop and the device emulator on their own
// threads for a few seconds of pressing and stroking the paper's figure-8 scene, with loss,
// duplication, reordering and corrupt (poisoned) packets injected and a silent spell.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "fabric/client/device_emulator.h"
#include "fabric/client/haptic_loop.h"
#include "fabric/client/recorder.h"
#include "fabric/client/udp_socket.h"
#include "fabric/scene/scene_json.h"
#include "test_scenes.h"

namespace fabric::client {
namespace {

TEST(Loopback, Figure8SessionOverUdpIsSafeAndRecorded) {
  auto scene = scene::LoadScene(testing::Figure8ScenePath());
  ASSERT_TRUE(scene.ok()) << scene.error();
  ASSERT_EQ(scene->mesh.positions.size(), 32u * 32u);

  auto device_socket = UdpSocket::Bind({"127.0.0.1", 0});
  ASSERT_TRUE(device_socket.ok()) << device_socket.error();
  auto host_socket = UdpSocket::Connect({"127.0.0.1", (*device_socket)->local_port()});
  ASSERT_TRUE(host_socket.ok()) << host_socket.error();

  HapticOptions options;
  options.max_solver_iterations = 20;  // the real-time budget of the benchmark
  SpscQueue<TickRecord> queue(1 << 14);
  auto loop = HapticLoop::Create(std::move(scene.value()), options, host_socket->get(), &queue);
  ASSERT_TRUE(loop.ok()) << loop.error();

  EmulatorOptions e;
  e.script = Script::kStrokeWarp;
  e.impairment = {
      .loss = 0.02, .duplicate = 0.03, .reorder = 0.03, .corrupt = 0.05, .delay_s = 0.0, .seed = 7};
  e.silent_after_s = 1.8;  // 0.5 s of silence: the watchdog must ramp the force to zero
  e.silent_for_s = 0.5;
  DeviceEmulator emulator(e, device_socket->get());

  const double duration = 3.5;
  std::atomic<bool> stop{false};
  Recorder recorder(&queue, 1);
  recorder.Start();
  // the device stops 0.3 s before the host, so the host has read everything it was sent
  std::thread device([&] { emulator.Run(duration - 0.3, stop); });
  (*loop)->Run(duration, stop);
  stop = true;
  device.join();
  recorder.Stop();

  const HapticLoop& l = **loop;
  const std::vector<TickRecord>& records = recorder.records();
  // counts below need only some 30 periods a second: no test may depend on the machine's speed
  ASSERT_GT(records.size(), 100u) << "the loop barely ran";
  EXPECT_EQ(static_cast<std::int64_t>(records.size()), l.stats().ticks - l.stats().records_dropped);

  // every force sent: finite, within the clamp
  for (const TickRecord& r : records) {
    for (int k = 0; k < kNumFingers; ++k) {
      ASSERT_TRUE(r.force[k].allFinite()) << r.tick;
      EXPECT_LE(r.force[k].norm(), options.guard.max_force + 1e-12) << r.tick;
      // corrupt and stale packets carried positions 1 m up: none was acted on
      EXPECT_LT(r.device[k].z(), 0.5) << r.tick;
    }
  }
  // the fingertip touched the cloth: the solver's reaction pushed it back, the device felt the
  // coupling push up, and the tactile frame rendered the pressing force (until saturation)
  int contact_ticks = 0;
  double max_cloth = 0.0, max_device_up = 0.0, max_tactile = 0.0, mean_device = 0.0,
         mean_cloth = 0.0;
  for (const TickRecord& r : records) {
    if (r.contacts[0] == 0) continue;
    ++contact_ticks;
    max_cloth = std::max(max_cloth, r.cloth[0].z());
    max_device_up = std::max(max_device_up, r.force[0].z());
    mean_device += r.force[0].z();
    mean_cloth += r.cloth[0].z();
    max_tactile = std::max(max_tactile, r.tactile_sum[0]);
    const double pressing = std::max(0.0, r.cloth[0].z());  // index pad faces down
    if (!(r.flags & kHostTactileSaturated)) {
      EXPECT_NEAR(r.tactile_sum[0], pressing, 1e-9) << r.tick;
    } else {
      EXPECT_LT(r.tactile_sum[0], pressing) << r.tick;
    }
  }
  EXPECT_GT(contact_ticks, 10);
  std::cout << "contact ticks " << contact_ticks << ", mean cloth " << mean_cloth / contact_ticks
            << " N, mean device " << mean_device / contact_ticks << " N, max cloth " << max_cloth
            << ", max device " << max_device_up << "\n";
  EXPECT_GT(max_cloth, 0.01);
  // how hard depends on how fast the shared machine lets the loop run (the exact balance of
  // device and cloth force is ContactLoop's, on synthetic time): only that it was pushed back
  EXPECT_GT(max_device_up, 0.001);
  EXPECT_GT(max_tactile, 0.01);

  // the silence tripped the watchdog, and past timeout + ramp the force was exactly zero
  EXPECT_GE(l.stats().watchdog_trips, 1);
  const auto zero_after =
      static_cast<std::int64_t>((options.guard.watchdog_timeout + options.guard.ramp_time) * 1e9);
  int silent_ticks = 0;
  for (const TickRecord& r : records) {
    if (r.packet_age_ns > zero_after + 1'000'000) {
      ++silent_ticks;
      EXPECT_TRUE(r.flags & kHostWatchdog);
      for (int k = 0; k < kNumFingers; ++k) EXPECT_EQ(r.force[k].norm(), 0.0) << r.tick;
    }
  }
  EXPECT_GT(silent_ticks, 5);
  // after the silence (1.8 .. 2.3 s of the device's time) packets were acted on again
  bool resumed = false;
  for (std::size_t i = 1; i < records.size(); ++i) {
    resumed |= (records[i - 1].flags & kHostWatchdog) && !(records[i].flags & kHostWatchdog) &&
               records[i].packet_age_ns == 0;
  }
  EXPECT_TRUE(resumed);

  // what was injected was seen and dropped
  const LinkCounters& c = l.link_counters();
  const ImpairmentCounters& injected = emulator.impairment_counters();
  EXPECT_GT(injected.corrupted, 0u);
  EXPECT_GT(injected.poisoned, 0u);
  EXPECT_GT(c.duplicate, 0u);
  EXPECT_GT(c.stale, 0u);
  std::uint64_t malformed = 0;
  for (auto m : c.malformed) malformed += m;
  EXPECT_EQ(malformed + injected.poisoned, injected.corrupted) << "every corrupt packet is dropped";
  EXPECT_GT(c.accepted, 100u);

  // the device side got finite, clamped forces and measured the latency
  EXPECT_GT(emulator.host_counters().accepted, 100u);
  EXPECT_LE(emulator.max_force_received(), options.guard.max_force + 1e-12);
  EXPECT_TRUE(emulator.RecordJson()["forces_finite"].get<bool>());
  EXPECT_GT(emulator.watchdog_commands(), 0u);
  EXPECT_GT(emulator.latency().count(), 0u);

  // the session record is readable and says the same
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("fabric_loopback_" + std::to_string(::getpid()) + ".json"))
                               .string();
  SessionInfo info{testing::Figure8ScenePath(), "udp://127.0.0.1", duration, duration, 1};
  ASSERT_TRUE(WriteJsonFile(path, SessionRecordJson(info, l, records)).ok());
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in);
  std::filesystem::remove(path);
  EXPECT_EQ(j["format"], "fabrichand.haptic-session");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["vertices"], 1024);
  EXPECT_EQ(j["samples"]["tick"].size(), records.size());
  EXPECT_EQ(j["samples"]["fingers"].size(), 2u);
  EXPECT_EQ(j["samples"]["fingers"][0]["force"].size(), records.size());
  EXPECT_EQ(j["summary"]["ticks"], l.stats().ticks);
  EXPECT_EQ(j["summary"]["link"]["stale"], c.stale);
  EXPECT_EQ(j["summary"]["watchdog_trips"], l.stats().watchdog_trips);
  EXPECT_GT(j["options"]["coupling"]["passivity_margin"].get<double>(), 0.0);
}

}  // namespace
}  // namespace fabric::client
