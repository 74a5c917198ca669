// The real-time helpers: the SPSC ring and the duration histogram.
#include <gtest/gtest.h>

#include <thread>

#include "fabric/client/histogram.h"
#include "fabric/client/spsc_queue.h"

namespace fabric::client {
namespace {

TEST(SpscQueue, NeverBlocksWhenFullAndKeepsOrderAcrossThreads) {
  SpscQueue<int> q(4);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(q.Push(i));
  EXPECT_FALSE(q.Push(99));  // full: refused, not waited for
  int v = -1;
  EXPECT_TRUE(q.Pop(v));
  EXPECT_EQ(v, 0);

  SpscQueue<long> ring(64);
  constexpr long kN = 20000;
  std::thread producer([&] {
    for (long i = 0; i < kN;) {
      if (ring.Push(i)) {
        ++i;
      } else {
        std::this_thread::yield();  // full: the consumer needs the core (2-core CI)
      }
    }
  });
  long expected = 0;
  while (expected < kN) {
    long got;
    if (ring.Pop(got)) {
      ASSERT_EQ(got, expected);
      ++expected;
    } else {
      std::this_thread::yield();
    }
  }
  producer.join();
}

TEST(DurationHistogram, PercentilesAreBinUpperBounds) {
  DurationHistogram h(1000, 100);                 // 1 µs bins to 100 µs
  for (int i = 1; i <= 1000; ++i) h.Add(i * 50);  // 0.05 .. 50 µs
  EXPECT_EQ(h.count(), 1000u);
  EXPECT_EQ(h.max_ns(), 50000);
  EXPECT_EQ(h.Percentile(0.5), 26000);  // the 500th sample is 25 µs, in the bin [25, 26) µs
  EXPECT_EQ(h.Percentile(1.0), 50000);
  h.Add(5'000'000);  // overflow bin reports the maximum
  EXPECT_EQ(h.Percentile(1.0), 5'000'000);
  EXPECT_EQ(DurationHistogram().Percentile(0.5), 0);
}

TEST(DurationHistogram, ClearForgetsEverySampleAndKeepsTheBins) {
  DurationHistogram h(1000, 100);
  for (int i = 1; i <= 100; ++i) h.Add(i * 1000);
  h.Add(5'000'000);
  h.Clear();
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.max_ns(), 0);
  EXPECT_EQ(h.mean_ns(), 0.0);
  EXPECT_EQ(h.Percentile(0.5), 0);
  // the next interval's samples alone
  for (int i = 0; i < 10; ++i) h.Add(3500);
  EXPECT_EQ(h.count(), 10u);
  EXPECT_EQ(h.Percentile(0.5), 3500);  // the bin [3, 4) µs, capped at the largest sample
  EXPECT_EQ(h.Percentile(1.0), 3500);
}

}  // namespace
}  // namespace fabric::client
