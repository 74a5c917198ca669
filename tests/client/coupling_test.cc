#include "fabric/client/coupling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace fabric::client {
namespace {

TEST(CouplingOptions, DefaultsArePassiveAtOneKilohertz) {
  CouplingOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error)) << error;
  EXPECT_NEAR(o.PassivityMargin(), 0.5 - (200 * 1e-3 / 2 + 0.2), 1e-12);
}

TEST(CouplingOptions, RejectsStiffnessBeyondTheColgateBound) {
  // b_device = 0.5, b = 0: passive only for k < 2 * 0.5 / T = 1000 N/m at 1 kHz
  CouplingOptions o;
  o.damping = 0.0;
  o.stiffness = 990.0;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error)) << error;
  o.stiffness = 1010.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("not passive"), std::string::npos) << error;
  EXPECT_NE(error.find("1000 N/m"), std::string::npos) << error;  // names the bound
  // the coupling's own damping counts against the margin, whatever its sign convention
  o.stiffness = 600.0;
  o.damping = 0.25;
  EXPECT_FALSE(o.IsValid(&error));  // 0.3 + 0.25 > 0.5
  // a slower loop halves the stiffness allowed
  o = CouplingOptions{};
  o.damping = 0.0;
  o.stiffness = 600.0;
  o.period = 2e-3;
  EXPECT_FALSE(o.IsValid(&error));
}

TEST(CouplingOptions, RejectsNonPhysicalValues) {
  std::string error;
  for (auto change :
       {+[](CouplingOptions& o) { o.stiffness = 0; }, +[](CouplingOptions& o) { o.damping = -0.1; },
        +[](CouplingOptions& o) { o.proxy_mass = 0; },
        +[](CouplingOptions& o) { o.device_damping = NAN; },
        +[](CouplingOptions& o) { o.period = -1; }}) {
    CouplingOptions o;
    change(o);
    EXPECT_FALSE(o.IsValid(&error));
  }
}

TEST(VirtualCoupling, ProxyFollowsAFreeDeviceWithoutForceAtRest) {
  CouplingOptions o;
  VirtualCoupling c(o);
  c.Reset(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const Eigen::Vector3d target(0.01, -0.02, 0.005);
  Eigen::Vector3d f;
  for (int i = 0; i < 2000; ++i)
    f = c.Advance(target, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 1e-3);
  EXPECT_LT((c.proxy_position() - target).norm(), 1e-6);
  EXPECT_LT(f.norm(), 1e-3);
}

TEST(VirtualCoupling, ABlockedProxyPushesTheDeviceBackWithTheSpringForce) {
  // the cloth holds the proxy: at equilibrium F_cloth balances the spring, and the device feels
  // k (x_s - x_d), which equals the cloth force
  CouplingOptions o;
  VirtualCoupling c(o);
  c.Reset(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const Eigen::Vector3d device(0.0, 0.0, -0.002);  // 2 mm into the cloth
  const Eigen::Vector3d cloth(0.0, 0.0, 0.3);      // the cloth pushes up with 0.3 N
  Eigen::Vector3d f;
  for (int i = 0; i < 5000; ++i) f = c.Advance(device, Eigen::Vector3d::Zero(), cloth, 1e-3);
  EXPECT_NEAR(f.z(), 0.3, 1e-6);
  EXPECT_NEAR(c.proxy_position().z(), device.z() + 0.3 / o.stiffness, 1e-8);
}

TEST(VirtualCoupling, ProxyEnergyDecaysForAnyTimeStep) {
  // implicit Euler: a displaced proxy on a still device comes to rest even with a step 50x
  // the period and a very stiff spring
  CouplingOptions o;
  o.stiffness = 5000.0;
  VirtualCoupling c(o);
  c.Reset(Eigen::Vector3d(0.01, 0, 0), Eigen::Vector3d::Zero());
  double last = 1e9;
  for (int i = 0; i < 200; ++i) {
    c.Advance(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.05);
    const double energy = 0.5 * o.stiffness * c.proxy_position().squaredNorm() +
                          0.5 * o.proxy_mass * c.proxy_velocity().squaredNorm();
    EXPECT_LE(energy, last * (1 + 1e-12));
    last = energy;
  }
  EXPECT_LT(last, 1e-12);
}

}  // namespace
}  // namespace fabric::client
