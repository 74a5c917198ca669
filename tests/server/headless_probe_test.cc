#include "fabric/server/headless_probe.h"

#include <gtest/gtest.h>

namespace fabric::server {
namespace {

sim::Material TestMaterial() {
  sim::Material m;
  m.density = 0.15;
  m.stretch = {7355.0, 4290.0, 47.8, 0.0};
  m.bend = sim::BendingRigidity{9.8e-6, 7.8e-6};
  m.damping = {0.008, 0.02};
  return m;
}

JobControl Unlimited() {
  return {std::make_shared<std::atomic<bool>>(false), std::chrono::steady_clock::now() + std::chrono::hours(1)};
}

TEST(HeadlessProbe, EveryProbeTouchesTheClothWithRealContactForces) {
  for (Probe p : {Probe::kPress, Probe::kStroke, Probe::kPinch}) {
    auto r = RunProbe(TestMaterial(), p, {"f", 3}, Unlimited());
    ASSERT_TRUE(r) << r.error();
    const auto& s = (*r)["summary"];
    std::cerr << ToString(p) << ": " << s.dump() << "\n";
    EXPECT_EQ((*r)["fabric"]["version"], 3);
    EXPECT_TRUE(s["contact_available"].get<bool>());
    EXPECT_EQ(s["rejected_steps"], 0) << ToString(p);
    EXPECT_GT(s["final_sag_m"].get<double>(), 0.0) << ToString(p);
    // settled on its pins with the fingers gone, the swatch hangs its weight on them
    EXPECT_NEAR(s["final_pin_support_N"].get<double>(), s["weight_N"].get<double>(), 0.05 * s["weight_N"].get<double>())
        << ToString(p);
    const auto& fingers = (*r)["fingers"];
    ASSERT_EQ(fingers.size(), p == Probe::kPinch ? 2u : 1u);
    ASSERT_FALSE(fingers[0]["force"].is_null());
    EXPECT_EQ(fingers[0]["force"].size(), fingers[0]["t"].size());
    // the cloth pushes back on a finger that presses into it
    EXPECT_GT(s["peak_force_N"].get<double>(), 0.0) << ToString(p);
    if (p == Probe::kStroke) {
      EXPECT_GT(s["mean_drag_force_N"].get<double>(), 0.0);
    }
    if (p == Probe::kPinch) {
      EXPECT_GT(s["pinched_steps"].get<double>(), 0.0);
    }
  }
}

TEST(HeadlessProbe, StifferFabricPushesBackHarder) {
  auto soft_material = TestMaterial();
  soft_material.stretch.warp /= 10;
  soft_material.stretch.weft /= 10;
  auto stiff = RunProbe(TestMaterial(), Probe::kPress, {"f", 1}, Unlimited());
  auto soft = RunProbe(soft_material, Probe::kPress, {"f", 1}, Unlimited());
  ASSERT_TRUE(stiff && soft);
  EXPECT_GT((*stiff)["summary"]["peak_normal_force_N"].get<double>(),
            (*soft)["summary"]["peak_normal_force_N"].get<double>());
}

TEST(HeadlessProbe, StiffnessChangesTheSag) {
  auto soft_material = TestMaterial();
  soft_material.stretch.warp /= 10;
  soft_material.stretch.weft /= 10;
  auto stiff = RunProbe(TestMaterial(), Probe::kPress, {"f", 1}, Unlimited());
  auto soft = RunProbe(soft_material, Probe::kPress, {"f", 1}, Unlimited());
  ASSERT_TRUE(stiff && soft);
  EXPECT_GT((*soft)["summary"]["final_sag_m"].get<double>(), (*stiff)["summary"]["final_sag_m"].get<double>());
}

TEST(HeadlessProbe, StopsWhenCancelledOrOutOfTime) {
  auto cancelled = Unlimited();
  cancelled.cancelled->store(true);
  auto r = RunProbe(TestMaterial(), Probe::kPress, {"f", 1}, cancelled);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), "cancelled");
  JobControl late{std::make_shared<std::atomic<bool>>(false), std::chrono::steady_clock::now()};
  auto t = RunProbe(TestMaterial(), Probe::kPress, {"f", 1}, late);
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().find("time limit"), std::string::npos);
  EXPECT_FALSE(ProbeFromString("poke"));
}

}  // namespace
}  // namespace fabric::server
