// The emulator's impairment stage on a fake link, read back through the host's filter: what it
// injects is what the filter counts, and nothing corrupted or stale gets through.
#include "fabric/client/impairment.h"

#include <gtest/gtest.h>

#include "fabric/client/packet_filter.h"
#include "fake_link.h"

namespace fabric::client {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(ImpairedSender, InjectsWhatTheFilterThenDrops) {
  testing::FakeLink wire(/*loopback=*/true);
  ImpairmentOptions o;
  o.loss = 0.1;
  o.duplicate = 0.1;
  o.reorder = 0.1;
  o.corrupt = 0.1;
  o.seed = 3;
  ImpairedSender sender(&wire, o);
  PacketFilter<DeviceState> host;
  std::uint64_t delivered = 0;
  std::uint32_t newest = 0;
  auto drain = [&] {
    std::array<std::uint8_t, kMaxDatagramSize> buf{};
    long n;
    while ((n = wire.Receive(buf)) >= 0) {
      ++delivered;
      DeviceState p;
      if (host.Offer(std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(n)), p) ==
          Verdict::kAccepted) {
        // a real sample: at its own place, never 1 m up, and always newer
        EXPECT_LT(p.position[0].z, 0.5);
        EXPECT_TRUE(newest == 0 || SequenceNewer(p.sequence, newest));
        newest = p.sequence;
      }
    }
  };
  for (std::uint32_t s = 1; s <= 3000; ++s) {
    DeviceState p = testing::DeviceAt(s, Eigen::Vector3d(0.05, 0.05, 0.01));
    sender.Send(p, s * kMs);
    drain();
  }
  sender.Flush(4000 * kMs);  // the held-back ones
  drain();
  const ImpairmentCounters& i = sender.counters();
  const LinkCounters& c = host.counters();
  EXPECT_EQ(delivered, i.sent);
  EXPECT_EQ(c.received, i.sent);
  EXPECT_GT(i.lost, 200u);
  EXPECT_GT(i.duplicated, 200u);
  EXPECT_GT(i.reordered, 200u);
  EXPECT_GT(i.poisoned, 20u);
  std::uint64_t malformed = 0;
  for (auto m : c.malformed) malformed += m;
  EXPECT_EQ(malformed, i.corrupted - i.poisoned);  // every corrupted datagram is malformed...
  EXPECT_GE(c.stale, i.poisoned);                  // ...or a stale replay
  // every packet not lost is accepted, except held-back ones that newer packets overtook
  EXPECT_LE(c.accepted, i.offered - i.lost);
  EXPECT_GE(c.accepted, i.offered - i.lost - i.reordered);
  EXPECT_GT(c.stale, i.poisoned);  // some held-back ones did arrive stale
  EXPECT_EQ(c.accepted + c.dropped(), c.received);
}

}  // namespace
}  // namespace fabric::client
