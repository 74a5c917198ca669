// The loop with the solver's contact: a device held at growing depths presses the proxy into a
// pinned cloth. Synthetic time (Tick(now)), so nothing depends on the machine's speed.
#include <gtest/gtest.h>

#include <iostream>
#include <numeric>

#include "fabric/client/haptic_loop.h"
#include "fake_link.h"
#include "test_scenes.h"

namespace fabric::client {
namespace {

constexpr std::int64_t kMs = 1'000'000;

struct Held {
  Eigen::Vector3d device_force = Eigen::Vector3d::Zero();  // sent, averaged
  Eigen::Vector3d cloth_force = Eigen::Vector3d::Zero();   // on the sphere, averaged
  double tactile = 0.0;
  int contacts = 0;
};

TEST(ContactLoop, PressingDeeperPushesBackHarderAndTheDeviceFeelsTheClothForce) {
  testing::FakeLink link;
  HapticOptions options;
  auto created = HapticLoop::Create(testing::SmallScene(12, 0.1), options, &link, nullptr);
  ASSERT_TRUE(created.ok()) << created.error();
  HapticLoop& loop = **created;
  ASSERT_GE(loop.sim_finger(0), 0) << "the solver has no index finger";
  std::int64_t now = 1000 * kMs;
  std::uint32_t seq = 0;
  const double r = options.finger_radius;
  // let the cloth settle under gravity with the finger far above
  for (int i = 0; i < 1500; ++i) {
    link.PushDevice(testing::DeviceAt(seq++, Eigen::Vector3d(0.035, 0.035, 0.05)));
    loop.Tick(now);
    now += kMs;
  }
  const sim::State& state = loop.mutable_state_for_test();
  // the cloth's height under the finger (nearest vertex)
  double surface = 0.0, best = 1e9;
  for (int i = 0; i < loop.model().num_vertices; ++i) {
    const double d = std::hypot(state.x[3 * i] - 0.035, state.x[3 * i + 1] - 0.035);
    if (d < best) {
      best = d;
      surface = state.x[3 * i + 2];
    }
  }
  auto hold = [&](double depth) {
    // approach over 200 ms, then hold 600 ms and average the last 200 ms
    const Eigen::Vector3d target(0.035, 0.035, surface + r - depth);
    const Eigen::Vector3d start(0.035, 0.035, surface + r + 0.005);
    Held h;
    for (int i = 0; i < 800; ++i) {
      const double a = std::min(1.0, i / 200.0);
      link.PushDevice(testing::DeviceAt(seq++, start + a * (target - start)));
      loop.Tick(now);
      now += kMs;
      if (i >= 600) {
        HostCommand c;
        EXPECT_TRUE(link.LastCommand(c));
        h.device_force += Eigen::Vector3d(c.force[0].x, c.force[0].y, c.force[0].z) / 200.0;
        const auto& finger = state.fingers[loop.sim_finger(0)];
        h.cloth_force += finger.force / 200.0;
        const auto& frame = loop.tactile()[0].force;
        h.tactile += std::accumulate(frame.begin(), frame.end(), 0.0) / 200.0;
        h.contacts = static_cast<int>(finger.contacts.size());
      }
    }
    return h;
  };
  const Held shallow = hold(0.002), middle = hold(0.004), deep = hold(0.006);
  std::cout << "cloth force at 2, 4, 6 mm: " << shallow.cloth_force.z() << ", "
            << middle.cloth_force.z() << ", " << deep.cloth_force.z() << " N; device "
            << shallow.device_force.z() << ", " << middle.device_force.z() << ", "
            << deep.device_force.z() << " N; contacts " << shallow.contacts << ", "
            << middle.contacts << ", " << deep.contacts << "\n";
  for (const Held* h : {&shallow, &middle, &deep}) {
    EXPECT_GT(h->contacts, 0);
    EXPECT_GT(h->cloth_force.z(), 0.0);  // the cloth pushes the finger up
    // held still, the coupling balances the cloth: the device feels the cloth's force
    EXPECT_NEAR(h->device_force.z(), h->cloth_force.z(), 0.05 * h->cloth_force.z() + 1e-4);
    // below saturation the tactile frame sums to the pressing force
    if (!loop.tactile()[0].saturated) {
      EXPECT_NEAR(h->tactile, h->cloth_force.z(), 1e-3 * h->cloth_force.z() + 1e-9);
    }
  }
  EXPECT_GT(middle.cloth_force.z(), shallow.cloth_force.z());
  EXPECT_GT(deep.cloth_force.z(), middle.cloth_force.z());
  EXPECT_EQ(loop.stats().rejected_steps, 0);
}

TEST(ContactLoop, APinchSqueezesWithTheCouplingForceAsGrip) {
  testing::FakeLink link;
  HapticOptions options;
  auto created = HapticLoop::Create(testing::SmallScene(12, 0.1), options, &link, nullptr);
  ASSERT_TRUE(created.ok()) << created.error();
  HapticLoop& loop = **created;
  ASSERT_GE(loop.sim_finger(1), 0) << "the solver has no thumb";
  const sim::State& state = loop.mutable_state_for_test();
  std::int64_t now = 1000 * kMs;
  const double r = options.finger_radius;
  // on a vertex (contact is per vertex: between vertices of a coarse grid a sphere can pass)
  const Eigen::Vector3d at = loop.model().rest_positions[4 * 12 + 4];
  // index from above, thumb from below, both closing to 2 mm past the cloth's plane
  int pinched = 0;
  double grip_force = 0.0;
  for (int i = 0; i < 600; ++i) {
    const double close = std::min(1.0, i / 300.0);
    const double offset = (r + 0.01) + ((r - 0.002) - (r + 0.01)) * close;
    DeviceState s =
        testing::DeviceAt(static_cast<std::uint32_t>(i), at + Eigen::Vector3d(0, 0, offset));
    s.status |= kThumbTracked;
    const Eigen::Vector3d thumb = at - Eigen::Vector3d(0, 0, offset);
    s.position[1] = {thumb.x(), thumb.y(), thumb.z()};
    link.PushDevice(s);
    loop.Tick(now);
    now += kMs;
    pinched = std::max(pinched, state.fingers[loop.sim_finger(0)].num_pinched);
    grip_force = std::max(grip_force, state.fingers[loop.sim_finger(0)].grip);
    // the fingertips never pass through each other (and the cloth between them)
    const double gap =
        state.fingers[loop.sim_finger(0)].center.z() - state.fingers[loop.sim_finger(1)].center.z();
    EXPECT_GE(gap, 2 * r - 1e-9) << i;
  }
  EXPECT_GT(pinched, 0) << "no vertex was pinched between the fingers";
  // the hand closes 4 mm past the point where the spheres meet: 2 mm of spring on each side
  EXPECT_NEAR(grip_force, options.coupling.stiffness * 0.002,
              0.1 * options.coupling.stiffness * 0.002)
      << "the coupling gave the solver no squeeze";
  // each finger is pushed back out: the index up, the thumb down
  HostCommand c;
  ASSERT_TRUE(link.LastCommand(c));
  EXPECT_GT(c.force[0].z, 0.0);
  EXPECT_LT(c.force[1].z, 0.0);
  EXPECT_EQ(loop.stats().rejected_steps, 0);
}

}  // namespace
}  // namespace fabric::client
