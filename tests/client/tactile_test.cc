#include "fabric/client/tactile.h"

#include <gtest/gtest.h>

#include <numeric>
#include <vector>

namespace fabric::client {
namespace {

// Synthetic contact data: vertices on a sphere's lower cap with normal reactions on the cloth.
struct Contacts {
  Eigen::VectorXd x, reaction;
  std::vector<int> index;
  Eigen::Vector3d total_on_finger = Eigen::Vector3d::Zero();

  void Add(const Eigen::Vector3d& point, double push_down) {
    const int i = static_cast<int>(index.size());
    x.conservativeResize(3 * (i + 1));
    reaction.conservativeResize(3 * (i + 1));
    x.segment<3>(3 * i) = point;
    reaction.segment<3>(3 * i) = Eigen::Vector3d(0, 0, -push_down);  // on the cloth: down
    total_on_finger += Eigen::Vector3d(0, 0, push_down);             // on the finger: up
    index.push_back(i);
  }
};

double Sum(const TactileFrame& f) { return std::accumulate(f.force.begin(), f.force.end(), 0.0); }

const Eigen::Vector3d kCentre(0.05, 0.05, 0.01);
const PadFrame kPadDown;  // normal -z, columns along x

TEST(Tactile, LevelsSumToTheFingerForceBelowSaturation) {
  TactileOptions o;
  Contacts c;
  c.Add(kCentre + Eigen::Vector3d(0.001, 0.0005, -0.008), 0.05);
  c.Add(kCentre + Eigen::Vector3d(-0.002, 0.001, -0.0077), 0.03);
  c.Add(kCentre + Eigen::Vector3d(0.0, -0.0015, -0.0079), 0.04);
  TactileFrame f;
  RenderTactile(o, kPadDown, kCentre, c.total_on_finger, c.index, c.x, c.reaction, f);
  EXPECT_FALSE(f.saturated);
  EXPECT_NEAR(Sum(f), 0.12, 1e-12);
  EXPECT_NEAR(f.pressing_force, 0.12, 1e-12);
  // the 8-bit levels carry the same total within half a level per actuator
  const auto levels = ToLevels(o, f);
  double level_sum = 0;
  for (auto l : levels) level_sum += l * o.max_force / 255.0;
  EXPECT_NEAR(level_sum, 0.12, kTactileCells * 0.5 * o.max_force / 255.0);
}

TEST(Tactile, SaturatesEachActuatorAtItsMaximum) {
  TactileOptions o;
  Contacts c;
  // 1 N on one point between four actuators (the array's centre column line is between
  // columns 2 and 3; half a pitch off row 2 is between rows 2 and 3)
  c.Add(kCentre + Eigen::Vector3d(0, -0.5 * o.pitch, -0.008), 1.0);
  TactileFrame f;
  RenderTactile(o, kPadDown, kCentre, c.total_on_finger, c.index, c.x, c.reaction, f);
  EXPECT_TRUE(f.saturated);
  EXPECT_NEAR(f.pressing_force, 1.0, 1e-12);
  for (double a : f.force) EXPECT_LE(a, o.max_force);
  EXPECT_NEAR(Sum(f), 4 * o.max_force, 1e-12);  // the four around the centre are full
  const auto levels = ToLevels(o, f);
  EXPECT_EQ(*std::max_element(levels.begin(), levels.end()), 255);
}

TEST(Tactile, PressureCentreFollowsTheContact) {
  TactileOptions o;
  for (const Eigen::Vector2d& at :
       {Eigen::Vector2d(0, 0), Eigen::Vector2d(0.003, -0.002), Eigen::Vector2d(-0.005, 0.004),
        Eigen::Vector2d(0.0055, 0.0049)}) {
    Contacts c;
    c.Add(kCentre + Eigen::Vector3d(at.x(), at.y(), -0.006), 0.02);
    c.Add(kCentre + Eigen::Vector3d(at.x() + 0.0005, at.y(), -0.006), 0.02);
    TactileFrame f;
    RenderTactile(o, kPadDown, kCentre, c.total_on_finger, c.index, c.x, c.reaction, f);
    const Eigen::Vector2d centre = PressureCentre(o, f);
    // pad frame: u = x, v = n x u = (-z) x x = -y
    EXPECT_NEAR(centre.x(), at.x() + 0.00025, 1e-9) << at.transpose();
    EXPECT_NEAR(centre.y(), -at.y(), 1e-9) << at.transpose();
  }
}

TEST(Tactile, ContactOutsideTheArrayIsKeptAtTheEdge) {
  TactileOptions o;
  Contacts c;
  c.Add(kCentre + Eigen::Vector3d(0.05, 0, -0.008), 0.04);  // 5 cm off: beyond the columns
  TactileFrame f;
  RenderTactile(o, kPadDown, kCentre, c.total_on_finger, c.index, c.x, c.reaction, f);
  EXPECT_NEAR(Sum(f), 0.04, 1e-12);
  EXPECT_NEAR(PressureCentre(o, f).x(), ActuatorPosition(o, 0, kTactileCols - 1).x(), 1e-12);
}

TEST(Tactile, PullingForceAndTangentialForceRenderNothing) {
  TactileOptions o;
  Contacts c;
  c.Add(kCentre + Eigen::Vector3d(0, 0, -0.008), -0.05);  // the cloth pulls the finger down
  TactileFrame f;
  RenderTactile(o, kPadDown, kCentre, c.total_on_finger, c.index, c.x, c.reaction, f);
  EXPECT_EQ(Sum(f), 0.0);
  RenderTactile(o, kPadDown, kCentre, Eigen::Vector3d(0.3, 0, 0), c.index, c.x, c.reaction, f);
  EXPECT_EQ(Sum(f), 0.0);
}

TEST(Tactile, PitchIsConfigurableAndValidated) {
  TactileOptions o;
  o.pitch = 4e-3;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error)) << error;
  EXPECT_NEAR(ActuatorPosition(o, 0, 0).x(), -2.5 * 4e-3, 1e-15);
  EXPECT_NEAR(ActuatorPosition(o, 4, 5).y(), 2.0 * 4e-3, 1e-15);
  o.pitch = 2.0e-3;  // narrower than the 2.4 mm actuators
  EXPECT_FALSE(o.IsValid(&error));
  PadFrame bad;
  bad.column_axis = Eigen::Vector3d(0, 0, 1);  // parallel to the normal
  EXPECT_FALSE(bad.IsValid(&error));
}

}  // namespace
}  // namespace fabric::client
