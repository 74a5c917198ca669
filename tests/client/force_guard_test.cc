#include "fabric/client/force_guard.h"

#include <gtest/gtest.h>

#include <limits>

namespace fabric::client {
namespace {

GuardOptions Options() {
  GuardOptions o;
  o.max_force = 1.0;
  o.max_rate = 1000.0;  // 1 N per period: does not bind unless asked
  return o;
}

ForceGuard FullGain(const GuardOptions& o) {
  ForceGuard g(o);
  for (int i = 0; i < 100; ++i) g.UpdateGain(true, 1e-3);
  return g;
}

TEST(ForceGuard, ClampsTheMagnitudeKeepingTheDirection) {
  const ForceGuard g = FullGain(Options());
  const GuardResult r = g.Apply(Eigen::Vector3d(3, 0, 4), Eigen::Vector3d(0.6, 0, 0.8));
  EXPECT_TRUE(r.clamped);
  EXPECT_NEAR(r.force.norm(), 1.0, 1e-12);
  EXPECT_NEAR(r.force.x() / r.force.z(), 0.75, 1e-12);
}

TEST(ForceGuard, NonFiniteInputSendsExactlyZero) {
  const ForceGuard g = FullGain(Options());
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    const GuardResult r = g.Apply(Eigen::Vector3d(0.1, bad, 0), Eigen::Vector3d(0.5, 0, 0));
    EXPECT_EQ(r.force, Eigen::Vector3d::Zero());
  }
}

TEST(ForceGuard, RateLimitsIncreasesButDropsToZeroAtOnce) {
  GuardOptions o = Options();
  o.max_rate = 10.0;  // 0.01 N per 1 ms period
  const ForceGuard g = FullGain(o);
  GuardResult r = g.Apply(Eigen::Vector3d(0, 0, 0.5), Eigen::Vector3d::Zero());
  EXPECT_TRUE(r.rate_limited);
  EXPECT_NEAR(r.force.z(), 0.01, 1e-12);
  ForceGuard tripped = g;
  tripped.Trip();
  r = tripped.Apply(Eigen::Vector3d(0, 0, 0.5), Eigen::Vector3d(0, 0, 0.5));
  EXPECT_EQ(r.force, Eigen::Vector3d::Zero());
}

TEST(ForceGuard, GainRampsDownWhenTheDeviceIsSilentAndBackUp) {
  GuardOptions o = Options();
  o.ramp_time = 0.02;  // 20 periods
  ForceGuard g(o);
  EXPECT_EQ(g.gain(), 0.0);  // soft start
  for (int i = 0; i < 20; ++i) g.UpdateGain(true, 1e-3);
  EXPECT_NEAR(g.gain(), 1.0, 1e-9);
  double last = g.gain();
  for (int i = 0; i < 20; ++i) {
    g.UpdateGain(false, 1e-3);
    EXPECT_LT(g.gain(), last);
    last = g.gain();
  }
  EXPECT_EQ(g.gain(), 0.0);
  // the ramp is a time: one late period of 30 ms takes the whole ramp at once
  for (int i = 0; i < 20; ++i) g.UpdateGain(true, 1e-3);
  g.UpdateGain(false, 0.03);
  EXPECT_EQ(g.gain(), 0.0);
  EXPECT_EQ(g.Apply(Eigen::Vector3d(0, 0, 0.5), Eigen::Vector3d::Zero()).force.norm(), 0.0);
}

TEST(GuardOptions, Validates) {
  std::string error;
  GuardOptions o;
  EXPECT_TRUE(o.IsValid(&error)) << error;
  o.watchdog_timeout = 0.001;  // one period: a single late packet would trip it
  EXPECT_FALSE(o.IsValid(&error));
  o = GuardOptions{};
  o.max_force = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(o.IsValid(&error));
}

}  // namespace
}  // namespace fabric::client
