#include "fabric/server/job_pool.h"

#include <future>

#include <gtest/gtest.h>

namespace fabric::server {
namespace {

using namespace std::chrono_literals;

TEST(JobPool, RunsJobsAndRefusesBeyondTheQueueLimit) {
  JobPool pool(1, 1, 60s);
  std::promise<void> release;
  std::shared_future<void> gate = release.get_future().share();
  std::promise<void> started;
  std::atomic<int> ran{0};
  ASSERT_TRUE(pool.TrySubmit({"a", [&](const JobControl&) { started.set_value(); gate.wait(); ++ran; }, {}}));
  started.get_future().wait();  // the worker holds "a"; the queue is empty
  EXPECT_TRUE(pool.TrySubmit({"b", [&](const JobControl&) { ++ran; }, {}}));
  EXPECT_FALSE(pool.TrySubmit({"c", [&](const JobControl&) { ++ran; }, {}}));  // queue full
  EXPECT_EQ(pool.QueueDepth(), 1);
  release.set_value();
  pool.Shutdown();
  EXPECT_GE(ran.load(), 1);
}

TEST(JobPool, CancelReachesARunningJob) {
  JobPool pool(1, 4, 60s);
  std::promise<bool> stopped;
  std::promise<void> started;
  ASSERT_TRUE(pool.TrySubmit({"x", [&](const JobControl& c) {
                                started.set_value();
                                while (!c.ShouldStop()) std::this_thread::yield();
                                stopped.set_value(c.cancelled->load() && !c.TimedOut());
                              }, {}}));
  started.get_future().wait();
  EXPECT_TRUE(pool.Cancel("x"));
  EXPECT_TRUE(stopped.get_future().get());
  EXPECT_FALSE(pool.Cancel("unknown"));
}

TEST(JobPool, DeadlineStopsAJob) {
  JobPool pool(1, 4, 1ms);
  std::promise<bool> timed_out;
  ASSERT_TRUE(pool.TrySubmit({"t", [&](const JobControl& c) {
                                while (!c.ShouldStop()) std::this_thread::yield();
                                timed_out.set_value(c.TimedOut());
                              }, {}}));
  EXPECT_TRUE(timed_out.get_future().get());
}

TEST(JobPool, ShutdownDropsQueuedJobs) {
  JobPool pool(1, 1000000, 60s);  // submitting fails only once stopping
  std::promise<void> started, release;
  std::shared_future<void> gate = release.get_future().share();
  std::atomic<int> dropped{0};
  pool.TrySubmit({"busy", [&](const JobControl&) { started.set_value(); gate.wait(); }, {}});
  started.get_future().wait();
  pool.TrySubmit({"q1", [](const JobControl&) {}, [&] { ++dropped; }});
  pool.TrySubmit({"q2", [](const JobControl&) {}, [&] { ++dropped; }});
  std::thread t([&] { pool.Shutdown(); });
  // Shutdown has taken the queue once submitting fails; jobs that slipped in before count too
  int queued = 2;
  for (int i = 0; pool.TrySubmit({"p" + std::to_string(i), [](const JobControl&) {}, [&] { ++dropped; }}); ++i) {
    ++queued;
    std::this_thread::yield();
  }
  release.set_value();
  t.join();
  EXPECT_EQ(dropped.load(), queued);
  EXPECT_FALSE(pool.TrySubmit({"late", [](const JobControl&) {}, {}}));
}

}  // namespace
}  // namespace fabric::server
