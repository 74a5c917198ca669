// fabric-client's progress lines, from made-up ticks: what each line counts, and when the
// warning comes.
#include "fabric/client/progress.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "fabric/sim/state.h"

namespace fabric::client {
namespace {

constexpr std::int64_t kPeriod = 1'000'000;  // ns

struct Ticks {
  std::int64_t wake = 5'000'000'000;  // any clock origin
  std::int64_t misses = 0;
  std::int64_t tick = 0;
  // one period's record: woken `late` periods after the last, its step `step_ns` long
  TickRecord Next(std::int64_t step_ns, int periods = 1) {
    TickRecord r;
    r.tick = tick++;
    r.wake_ns = wake;
    r.deadline_misses = misses;
    r.step_ns = step_ns;
    r.force[0] = Eigen::Vector3d(0.0, 0.0, 0.1);
    if (periods > 1) ++misses;  // this period overran: the loop counts it after the record
    wake += periods * kPeriod;
    return r;
  }
};

std::vector<std::string> Feed(ProgressMeter& meter, Ticks& ticks, int count, std::int64_t step_ns, int periods) {
  std::vector<std::string> out;
  for (int k = 0; k < count; ++k) {
    if (auto line = meter.Add(ticks.Next(step_ns, periods))) out.push_back(*line);
  }
  return out;
}

TEST(ProgressMeter, OneLineAnIntervalWithTheRateAndTheStepTimes) {
  ProgressMeter meter(kPeriod, 1.0, "a coarser mesh");
  Ticks ticks;
  // 2.5 s at the period, steps of 300 µs: two lines, none before the first second is over
  const std::vector<std::string> lines = Feed(meter, ticks, 2500, 300'000, 1);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0],
            "fabric-client: 1.0 s: 1000.0 Hz, deadlines missed 0 (0.0 %), step median 300 us, p99 300 us, "
            "max force 0.100 N\n");
  EXPECT_NE(lines[1].find("fabric-client: 2.0 s: 1000.0 Hz"), std::string::npos) << lines[1];
  EXPECT_EQ(lines[1].find("warning"), std::string::npos);
}

TEST(ProgressMeter, CountsTheLoopsMissesAndWarnsOnceWhenTheStepDoesNotFit) {
  ProgressMeter meter(kPeriod, 1.0, "a coarser mesh");
  Ticks ticks;
  // every period takes two: 500 Hz, every deadline missed, steps of 1.5 ms
  std::vector<std::string> lines = Feed(meter, ticks, 1500, 1'500'000, 2);
  ASSERT_EQ(lines.size(), 2u);
  // the interval's 500 periods after its first; the misses a record shows lag it by one period
  EXPECT_NE(lines[0].find("500.0 Hz, deadlines missed 500 (100.0 %), step median 1500 us"), std::string::npos)
      << lines[0];
  EXPECT_NE(lines[0].find("fabric-client: warning: the step (p99 1500 us) does not fit the loop's 1000 us "
                          "period, so the loop misses deadlines (the forces stay clamped); a coarser mesh "
                          "would shorten it\n"),
            std::string::npos)
      << lines[0];
  EXPECT_NE(lines[1].find("deadlines missed 500 (100.0 %)"), std::string::npos) << lines[1];
  EXPECT_EQ(lines[1].find("warning"), std::string::npos) << "one warning a session";
}

TEST(ProgressMeter, NoWarningWhenTheMissesAreTheMachinesAndNotTheSteps) {
  ProgressMeter meter(kPeriod, 1.0, "");
  Ticks ticks;
  // short steps, but every 50th period overruns (the machine stalled the loop): 2 %, the 19
  // before the line's closing tick
  std::vector<std::string> lines;
  for (int k = 0; k < 1100; ++k) {
    if (auto line = meter.Add(ticks.Next(200'000, k % 50 == 49 ? 2 : 1))) lines.push_back(*line);
  }
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find("deadlines missed 19"), std::string::npos) << lines[0];
  EXPECT_EQ(lines[0].find("warning"), std::string::npos) << lines[0];
}

TEST(ProgressMeter, SaysHowManyStepsDidNotSettleAndTheLargestForce) {
  ProgressMeter meter(kPeriod, 0.5, "");
  Ticks ticks;
  std::vector<std::string> lines;
  for (int k = 0; k < 600; ++k) {
    TickRecord r = ticks.Next(100'000);
    if (k % 100 == 7) r.step_status = static_cast<std::int32_t>(sim::StepStatus::kNotConverged);
    if (k == 123) r.force[1] = Eigen::Vector3d(0.0, 1.5, 0.0);
    if (auto line = meter.Add(r)) lines.push_back(*line);
  }
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find("max force 1.500 N, 5 steps not settled"), std::string::npos) << lines[0];
}

}  // namespace
}  // namespace fabric::client
