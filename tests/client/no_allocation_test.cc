// The haptic loop's period allocates nothing: global operator new is replaced by a counting
// one, and thousands of Tick calls with device packets flowing (and the recorder ring filling)
// must not call it once. Its own binary, so the replacement touches no other test.
#include <gtest/gtest.h>

#include "allocation_counter.h"


#include "fabric/client/haptic_loop.h"
#include "fake_link.h"
#include "test_scenes.h"


namespace fabric::client {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(NoAllocation, CountingHookSeesAnAllocation) {
  // the hook works: without this the test below could pass for the wrong reason
  fabric::testing::StartCountingAllocations();
  auto* p = new std::vector<int>(100);
  const long allocations = fabric::testing::StopCountingAllocations();
  delete p;
  EXPECT_GE(allocations, 1);
}

TEST(NoAllocation, HapticLoopTickAllocatesNothing) {
  testing::FakeLink link;
  SpscQueue<TickRecord> records(1 << 13);
  auto created = HapticLoop::Create(testing::SmallScene(), HapticOptions{}, &link, &records);
  ASSERT_TRUE(created.ok()) << (created.ok() ? "" : created.error());
  HapticLoop& loop = **created;
  std::int64_t now = 1000 * kMs;
  std::uint32_t seq = 0;
  auto period = [&](int i) {
    // a pressing motion, with a duplicate and a corrupt datagram now and then
    // on a vertex (4/7 of 10 cm): contact is per vertex, a sphere can pass between them
    const Eigen::Vector3d p(0.4 / 7, 0.4 / 7, 0.02 - 0.03 * (0.5 - 0.5 * std::cos(i * 0.005)));
    const DeviceState s = testing::DeviceAt(seq++, p);
    link.PushDevice(s);
    if (i % 17 == 0) link.PushDevice(s);
    if (i % 29 == 0) {
      std::array<std::uint8_t, 7> junk{};
      link.Push(junk);
    }
    loop.Tick(now);
    now += kMs;
  };
  for (int i = 0; i < 200; ++i) period(i);  // warm-up outside the count
  fabric::testing::StartCountingAllocations();
  for (int i = 200; i < 3200; ++i) {
    if (i % 1000 > 900) {  // silence: no packets
      loop.Tick(now);
      now += kMs;
      continue;
    }
    period(i);
  }
  const long allocations = fabric::testing::StopCountingAllocations();
  EXPECT_EQ(allocations, 0) << "allocations in 3000 haptic periods";
  EXPECT_GT(loop.stats().watchdog_trips, 0);
  EXPECT_GT(loop.link_counters().duplicate, 0u);
  EXPECT_EQ(loop.stats().ticks, 3200);
  // the counted periods included contact (the press reaches 1 cm below the cloth)
  int max_contacts = 0;
  TickRecord r;
  while (records.Pop(r)) max_contacts = std::max(max_contacts, r.contacts[0]);
  EXPECT_GT(max_contacts, 0);
}

}  // namespace
}  // namespace fabric::client
